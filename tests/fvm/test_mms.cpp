// Manufactured solution with variable porosity and exchange coefficient on the
// full boundary set (inlet, outlet, periodic y and z), convection on.
// Sources for momentum and mass are derived from the exact fields by 4th-order
// central differences (truncation ~1e-10, far below the discretisation error).
// Asserts observed order >= 1.8 for velocity and pressure on 8^3, 16^3, 32^3.
#include "FlowCase.h"
#include <array>

using namespace testing_fp;

namespace {
const double PI = 3.14159265358979323846;
const double rho = 1.0, mu = 0.1;

struct Exact {
  static double n(const double *x) { return 0.7 + 0.15 * std::cos(PI * x[0]) * std::sin(2 * PI * x[1]); }
  static double beta(const double *x) { return 5.0 * (1 + 0.5 * std::sin(2 * PI * x[2])); }
  static double u(int c, const double *x) {
    const double s2 = std::pow(std::sin(PI * x[0] / 2), 2);
    if (c == 0) return 1 + 0.3 * std::cos(PI * x[0]) * std::cos(2 * PI * x[1]);
    if (c == 1) return 0.2 * s2 * std::sin(2 * PI * x[2]);
    return 0.2 * s2 * std::cos(2 * PI * x[1]);
  }
  static double p(const double *x) { return std::cos(PI * x[0] / 2) * (1 + 0.5 * std::sin(2 * PI * x[2])); }
};

// d/dx_d of f at x, 4th-order central difference.
template <class F> double D(F f, const double *x, int d, double h = 1e-3) {
  double a[3] = {x[0], x[1], x[2]};
  auto at = [&](double s) {
    a[d] = x[d] + s * h;
    return f(a);
  };
  return (-at(2) + 8 * at(1) - 8 * at(-1) + at(-2)) / (12 * h);
}

double momentumSource(int c, const double *x) {
  double s = 0;
  for (int d = 0; d < 3; ++d) {
    s += rho * D([&](const double *y) { return Exact::n(y) * Exact::u(c, y) * Exact::u(d, y); }, x, d);
    s -= D([&](const double *y) { return mu * Exact::n(y) * D([&](const double *z) { return Exact::u(c, z); }, y, d); },
           x, d);
  }
  s += Exact::n(x) * D(Exact::p, x, c);
  s += Exact::beta(x) * Exact::u(c, x);
  return s;
}

double massSource(const double *x) {
  double s = 0;
  for (int d = 0; d < 3; ++d) s += D([&](const double *y) { return Exact::n(y) * Exact::u(d, y); }, x, d);
  return s;
}

std::array<double, 2> run(int N) {
  mesh::GridSpec g;
  g.cells = {N, N, N};
  g.length = {1, 1, 1};
  g.sideY = g.sideZ = mesh::SideKind::Periodic;
  fvm::FlowBoundary bc;
  bc.inletSuperficial = [](double y, double z) {
    const double x[3] = {0, y, z};
    return Exact::n(x) * Exact::u(0, x);
  };
  fvm::SolverSettings s;
  s.linearRtol = 1e-11;
  s.picardRtol = 1e-10;
  FlowCase fc(g, {rho, mu, true}, bc, s);
  fc.medium->forEachCell([](double x, double y, double z, PetscScalar *v) {
    const double p[3] = {x, y, z};
    v[fvm::kN] = v[fvm::kNOld] = Exact::n(p);
    v[fvm::kBeta] = Exact::beta(p);
    for (int c = 0; c < 3; ++c) v[fvm::kForce + c] = momentumSource(c, p);
    v[fvm::kMassSource] = massSource(p);
  });
  auto rep = fc.solver->solveSteady(*fc.medium);
  const mesh::Grid &gr = *fc.grid;
  const PetscScalar ****st;
  DMDAVecGetArrayDOFRead(gr.dm(), fc.solver->state(), &st);
  double eu = 0, nu = 0, ep = 0, np = 0;
  auto o = gr.ownedStart(), c = gr.ownedCount();
  for (PetscInt k = o[2]; k < o[2] + c[2]; ++k)
    for (PetscInt j = o[1]; j < o[1] + c[1]; ++j)
      for (PetscInt i = o[0]; i < o[0] + c[0]; ++i) {
        const double ctr[3] = {gr.centre(0, i), gr.centre(1, j), gr.centre(2, k)};
        for (int d = 0; d < 3; ++d) {
          double f[3] = {ctr[0], ctr[1], ctr[2]};
          f[d] += 0.5 * gr.h(d); // the +d face
          const double ex = Exact::u(d, f);
          eu += std::pow(st[k][j][i][d] - ex, 2);
          nu += ex * ex;
        }
        const double pe = Exact::p(ctr);
        ep += std::pow(st[k][j][i][3] - pe, 2);
        np += pe * pe;
      }
  DMDAVecRestoreArrayDOFRead(gr.dm(), fc.solver->state(), &st);
  double loc[4] = {eu, nu, ep, np}, glob[4];
  MPI_Allreduce(loc, glob, 4, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  std::array<double, 2> e = {std::sqrt(glob[0] / glob[1]), std::sqrt(glob[2] / glob[3])};
  say("N=%2d  picard=%d linear=%d converged=%d  velocity L2 rel %.4e  pressure L2 rel %.4e\n", N,
      rep.picardIterations, rep.linearIterations, (int)rep.converged, e[0], e[1]);
  return e;
}
} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  Checker ck;
  auto e8 = run(8), e16 = run(16), e32 = run(32);
  ck.above("velocity order 8->16", order(e8[0], e16[0]), 1.8);
  ck.above("velocity order 16->32", order(e16[0], e32[0]), 1.8);
  ck.above("pressure order 8->16", order(e8[1], e16[1]), 1.8);
  ck.above("pressure order 16->32", order(e16[1], e32[1]), 1.8);
  int rc = ck.finish();
  PetscFinalize();
  return rc;
}
