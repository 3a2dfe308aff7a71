// The Darcy start (fvm::DarcyStart), where a steady solve from rest begins.
//  (1) A uniform porous box between slip walls: the Darcy state is the closed form,
//      u = U/n on every x-face, v = w = 0, and the pressure linear with gradient
//      U (beta + eps)/n^2 (Darcy's beta U/n^2 and L's regularisation eps = mu/Lx^2),
//      to the pressure solve's tolerance.
//  (2) A heterogeneous medium (walls in y, periodic z; porous block in clear fluid):
//      the Darcy velocities satisfy the assembler's continuity rows (maxDivergence, an
//      independent evaluation) and carry the inlet's flow through every x-plane, to
//      1e-8 of U/h. That floor is round-off: in clear fluid L's coefficient is 1/eps,
//      so the terms of L p are about 1e6 times U/h here and both |L p - s| and
//      div(n u) sit at a few 1e-9 U/h however tight the pressure solve.
//  (3) The same medium with convection: the steady solve from the Darcy start ends
//      where the solve from rest ends (every unknown to 1e-8 of its scale).
//  (4) A layered medium (porosity and drag varying along x only, slip sides): the
//      x-plane-averaged start of the pressure solve is its answer, so CG takes no
//      iteration (at rtol 1e-10), and the Darcy velocities carry the inlet's flow
//      through every x-plane. The uniform box (1) takes none either; without the plane
//      guess (-darcy_ksp_initial_guess_nonzero 0) it took 21.
#include "FlowCase.h"
#include "fvm/DarcyStart.h"

using namespace testing_fp;

static void uniformBox(Checker &ck) {
  const double Lx = 0.004, W = 0.0016, U = 0.01, mu = 1e-3, n = 0.6, K = 1e-10;
  const SlipChannel ch({40, 16, 16}, {Lx, W, W}, U);
  FlowCase c(ch.g, {1000.0, mu, true}, ch.bc);
  const double beta = mu * n * n / K, eps = mu / (Lx * Lx);
  c.medium->forEachCell([&](double, double, double, PetscScalar *v) {
    v[fvm::kN] = v[fvm::kNOld] = n;
    v[fvm::kBeta] = beta;
  });
  fvm::DarcyStart start(*c.grid, c.solver->assembler(), 10, 1e-12, 500);
  Vec x = c.solver->state();
  const auto d = start.compute(c.medium->ghosted(), x);
  say("uniform box: %d CG iterations\n", d.iterations);
  ck.check(d.converged, "uniform box: Darcy pressure solve converged (%g its, %g)", d.iterations, 0);
  // velocities
  double uErr = 0, cross = 0;
  {
    const PetscScalar *xv;
    PetscInt nloc;
    VecGetLocalSize(x, &nloc);
    VecGetArrayRead(x, &xv);
    for (PetscInt r = 0; r < nloc; r += 4) {
      uErr = std::max(uErr, std::fabs(xv[r] - U / n) / (U / n));
      cross = std::max(cross, std::max(std::fabs(xv[r + 1]), std::fabs(xv[r + 2])) / (U / n));
    }
    VecRestoreArrayRead(x, &xv);
    double loc[2] = {uErr, cross}, all[2];
    MPI_Allreduce(loc, all, 2, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
    uErr = all[0], cross = all[1];
  }
  ck.below("uniform box: |u - U/n| / (U/n) on every x-face", uErr, 1e-10);
  ck.below("uniform box: |v|, |w| / (U/n)", cross, 1e-10);
  // pressure: plane means against p(x) = G (Lx - x), G = U (beta + eps) / n^2
  const double G = U * (beta + eps) / (n * n), h = c.grid->h(0);
  auto pm = fvm::planeMeanPressure(*c.grid, x);
  double pErr = 0;
  for (size_t i = 0; i < pm.size(); ++i) pErr = std::max(pErr, std::fabs(pm[i] - G * (Lx - (i + 0.5) * h)) / (G * Lx));
  ck.below("uniform box: pressure against the regularised closed form, relative to G Lx", pErr, 1e-9);
  const double dpDarcy = mu * U * Lx / K, dp = pm.front() + 0.5 * h * G; // inlet-face pressure
  say("uniform box: inlet pressure %.10g, Darcy mu U L / K = %.10g (relative %.3g; eps/beta = %.3g)\n", dp, dpDarcy,
      (dp - dpDarcy) / dpDarcy, eps / beta);
  ck.below("uniform box: inlet pressure against Darcy, relative, within 1.01 eps/beta", std::fabs(dp - dpDarcy) / dpDarcy,
           1.01 * eps / beta);
}

struct Hetero {
  mesh::GridSpec g;
  fvm::FlowBoundary bc;
  double U = 0.01;
  Hetero() {
    g.cells = {32, 12, 6};
    g.length = {0.008, 0.003, 0.0015};
    g.sideY = mesh::SideKind::Wall;
    g.sideZ = mesh::SideKind::Periodic;
    const double u = U;
    bc.inletSuperficial = [u](double, double) { return u; };
  }
  void fill(fvm::Medium &m) const {
    m.forEachCell([](double x, double y, double z, PetscScalar *v) {
      // a porous block with porosity and drag varying in every direction, clear fluid around it
      if (x > 0.002 && x < 0.006) {
        v[fvm::kN] = v[fvm::kNOld] = 0.5 + 0.3 * std::sin(1e3 * (x + 2 * y)) * std::cos(2e3 * z);
        v[fvm::kBeta] = 2e5 * (1.5 + std::sin(3e3 * y) * std::sin(1e3 * x));
      }
    });
  }
};

static void heterogeneous(Checker &ck) {
  Hetero h;
  FlowCase c(h.g, {1000.0, 1e-3, true}, h.bc);
  h.fill(*c.medium);
  fvm::DarcyStart start(*c.grid, c.solver->assembler(), 10, 1e-12, 500);
  Vec x = c.solver->state();
  const auto d = start.compute(c.medium->ghosted(), x);
  say("heterogeneous: %d CG iterations\n", d.iterations);
  ck.check(d.converged, "heterogeneous: Darcy pressure solve converged (%g its, %g)", d.iterations, 0);
  const double div = fvm::maxDivergence(c.solver->assembler(), *c.grid, *c.medium, x), scale = h.U / c.grid->h(0);
  ck.below("heterogeneous: max |div(nU)| / (U/h) of the Darcy state", div / scale, 1e-8);
  const double area = h.g.length[1] * h.g.length[2];
  double worst = 0;
  for (double q : fvm::planeFlux(c.solver->assembler(), *c.grid, *c.medium, x))
    worst = std::max(worst, std::fabs(q - h.U * area) / (h.U * area));
  ck.below("heterogeneous: flux through every x-plane, relative", worst, 1e-8);
}

static void sameAnswer(Checker &ck) {
  Hetero h;
  Vec end[2];
  int its[2];
  for (int s = 0; s < 2; ++s) {
    fvm::SolverSettings set;
    set.linearRtol = 1e-11;
    set.picardRtol = 1e-10;
    set.darcyStart = s == 1;
    FlowCase c(h.g, {1000.0, 1e-3, true}, h.bc, set);
    h.fill(*c.medium);
    auto rep = c.solver->solveSteady(*c.medium);
    ck.check(rep.converged, s ? "Darcy start: steady solve converged (%g, %g)" : "rest: steady solve converged (%g, %g)",
             rep.residual, 0);
    if (s == 1) ck.check(rep.darcyStartIterations > 0, "the solve started from the Darcy state (%g its, %g)",
                         rep.darcyStartIterations, 0);
    its[s] = rep.linearIterations;
    VecDuplicate(c.solver->state(), &end[s]);
    VecCopy(c.solver->state(), end[s]);
  }
  say("convective, heterogeneous: %d linear iterations from rest, %d from the Darcy start\n", its[0], its[1]);
  // per unknown kind, the largest difference over the largest magnitude
  const char *names[2] = {"velocity", "pressure"};
  for (int k = 0; k < 2; ++k) {
    double diff = 0, scale = 0;
    const PetscScalar *a, *b;
    PetscInt nloc;
    VecGetLocalSize(end[0], &nloc);
    VecGetArrayRead(end[0], &a);
    VecGetArrayRead(end[1], &b);
    for (PetscInt r = 0; r < nloc; ++r)
      if ((r % 4 == 3) == (k == 1)) {
        diff = std::max(diff, std::fabs(a[r] - b[r]));
        scale = std::max(scale, std::fabs(a[r]));
      }
    VecRestoreArrayRead(end[1], &b);
    VecRestoreArrayRead(end[0], &a);
    double loc[2] = {diff, scale}, all[2];
    MPI_Allreduce(loc, all, 2, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
    char what[128];
    std::snprintf(what, sizeof what, "Darcy start against rest: %s, max difference / max magnitude", names[k]);
    ck.below(what, all[0] / all[1], 1e-8);
  }
  VecDestroy(&end[0]);
  VecDestroy(&end[1]);
}

static void layered(Checker &ck) {
  const double Lx = 0.006, W = 0.0015, U = 0.01, mu = 1e-3;
  const SlipChannel ch({48, 12, 10}, {Lx, W, W}, U);
  FlowCase c(ch.g, {1000.0, mu, true}, ch.bc);
  c.medium->forEachCell([&](double x, double, double, PetscScalar *v) {
    const double X = x / Lx;
    v[fvm::kN] = v[fvm::kNOld] = 0.55 + 0.35 * std::sin(7 * X) * std::sin(3 * X + 0.4);
    v[fvm::kBeta] = X > 0.3 && X < 0.7 ? 4e6 * (1.2 + std::cos(11 * X)) : 2e4 * (1 + X);
  });
  fvm::DarcyStart start(*c.grid, c.solver->assembler(), 10, 1e-10, 500);
  Vec x = c.solver->state();
  const auto d = start.compute(c.medium->ghosted(), x);
  say("layered: %d CG iterations\n", d.iterations);
  ck.check(d.converged, "layered: Darcy pressure solve converged (%g its, %g)", d.iterations, 0);
  ck.equal("layered: CG iterations after the x-plane-averaged start", d.iterations, 0);
  const double area = W * W;
  double worst = 0;
  for (double q : fvm::planeFlux(c.solver->assembler(), *c.grid, *c.medium, x))
    worst = std::max(worst, std::fabs(q - U * area) / (U * area));
  ck.below("layered: flux through every x-plane, relative", worst, 1e-9);
}

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  Checker ck;
  uniformBox(ck);
  heterogeneous(ck);
  sameAnswer(ck);
  layered(ck);
  const int rc = ck.finish();
  PetscFinalize();
  return rc;
}
