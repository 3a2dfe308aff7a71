// Momentum exchange: the momentum given to the fluid equals minus that given to
// the particles (round-off, on 1-3 ranks), for an isotropic closure and for the
// fibre-array closure split about particle axes (its axial part explicit); a
// uniform fixed bed exchanges N c (U_p - u) (beta = N c at rest)
// and so gives the closed-form permeability K = mu n^2 / (N c); the interpolation
// reproduces linear fields (u, grad p) and the Laplacian of a quadratic one.
#include "CoupleTest.h"
#include "couple/Coupler.h"
#include "couple/closures/DiFelice.h"
#include "couple/ExchangeDeposition.h"
#include "couple/FluidForces.h"
#include "couple/SphereBox.h"
#include "couple/Interpolation.h"
#include "couple/VoidFraction.h"
#include "dem/Particles.h"
#include <algorithm>
#include <functional>
#include <vector>

using namespace testing_couple;

struct CellVecs {
  DM dm3, dm1;
  Vec u, p;
  explicit CellVecs(const mesh::Grid &g) {
    dm3 = g.createCompatible(3);
    dm1 = g.createCompatible(1);
    DMCreateGlobalVector(dm3, &u);
    DMCreateGlobalVector(dm1, &p);
  }
  ~CellVecs() {
    VecDestroy(&u);
    VecDestroy(&p);
    DMDestroy(&dm3);
    DMDestroy(&dm1);
  }
  // Fill from functions of the cell centre.
  void fill(const mesh::Grid &g, std::function<void(const double *, double *)> fu, std::function<double(const double *)> fp) {
    PetscScalar ****a, ***b;
    DMDAVecGetArrayDOF(dm3, u, &a);
    DMDAVecGetArray(dm1, p, &b);
    auto s = g.ownedStart(), c = g.ownedCount();
    for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
      for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
        for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) {
          const double x[3] = {g.centre(0, i), g.centre(1, j), g.centre(2, k)};
          fu(x, a[k][j][i]);
          b[k][j][i] = fp(x);
        }
    DMDAVecRestoreArrayDOF(dm3, u, &a);
    DMDAVecRestoreArray(dm1, p, &b);
  }
};

static double allSum(double v) {
  double g;
  MPI_Allreduce(&v, &g, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  return g;
}
static double allMax(double v) {
  double g;
  MPI_Allreduce(&v, &g, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  return g;
}

// Random particles (the same list on every rank, each rank keeping those it owns)
// in a non-uniform flow; every force on. The fluid's exchange source integrated
// over the cells, sum_b V_b (betaUp_b - beta_b u_b + f_b), against the particles'
// exchanged force sum_i (c_i (Uf_i - Up_i) - Ffluid_i).
static void momentumBalance(Checker &ck, const char *closure) {
  mesh::GridSpec spec;
  spec.cells = {12, 6, 5};
  spec.length = {12e-3, 6e-3, 5e-3};
  spec.sideY = mesh::SideKind::Periodic;
  spec.sideZ = mesh::SideKind::Wall;
  mesh::Grid grid(PETSC_COMM_WORLD, spec, 1);
  fvm::Medium medium(grid);
  const double h = 1e-3;
  Rng rng(99);
  dem::Particles P;
  std::vector<dem::V3> axes;
  const mesh::Box box = grid.decomposition().ownedBox();
  for (int t = 0; t < 300; ++t) {
    dem::ParticleInit pi;
    pi.gid = t;
    pi.x = {rng.uniform(0, 12 * h), rng.uniform(0, 6 * h), rng.uniform(0, 5 * h)};
    pi.v = {rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)};
    pi.radius = rng.uniform(0.1, 0.35) * h;
    pi.density = 1300;
    pi.segment = rng.uniform(1.0, 2.0) * pi.radius;
    pi.volume = 0.25 * M_PI * 4 * pi.radius * pi.radius * pi.segment;
    dem::V3 t3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    if (t % 3 == 0) t3 = dem::V3{}; // some without an axis
    else t3 *= 1.0 / dem::norm(t3);
    const double xx[3] = {pi.x.x, pi.x.y, pi.x.z};
    if (box.contains(xx)) {
      P.addLocal(pi);
      axes.push_back(t3);
    }
  }
  const couple::ParticleView view = couple::viewOf(P, &axes);
  couple::VoidFraction vf(grid, {});
  const auto vrep = vf.compute(view, medium);
  CellVecs cv(grid);
  cv.fill(grid,
          [](const double *x, double *u) {
            u[0] = 0.01 + 0.003 * std::sin(900 * x[1]) * std::cos(700 * x[2]);
            u[1] = 0.002 * std::cos(500 * x[0]);
            u[2] = 0.001 * std::sin(800 * x[0] + 300 * x[1]);
          },
          [](const double *x) { return 50.0 * (12e-3 - x[0]) + 3 * std::sin(1000 * x[1]); });
  couple::Interpolation ip(grid, 1e-3);
  ip.update(cv.u, cv.p, &medium);
  const int n = P.nlocal;
  std::vector<couple::FluidSample> smp(n);
  ip.sampleFootprint(vf.footprints(), smp.data());
  couple::FluidForceParams fpar;
  fpar.pressureGradient = fpar.buoyancy = fpar.viscous = true;
  fpar.viscousReactionToFluid = true; // exercise the explicit path too
  fpar.gravity[2] = -9.81;
  couple::DragClosureParams cp;
  cp.diameter = 0.4 * h;
  couple::FluidForces ff(fpar, couple::makeDragClosure(closure, cp), cp.diameter);
  couple::ParticleForces pf;
  ff.compute(view, smp.data(), pf);
  couple::ExchangeDeposition ex(grid);
  const double *up = n ? &P.v[0].x : nullptr;
  const auto rep = ex.deposit(vf.footprints(), pf.coefficient.data(), up, pf.fluidExplicit.data(), medium);

  // Fluid side: integrate the source with the cell-centred fluid velocity.
  double fluid[3] = {0, 0, 0}, particle[3] = {0, 0, 0}, scale = 0;
  {
    const PetscScalar *u;
    VecGetArrayRead(cv.u, &u);
    PetscInt q = 0;
    medium.forEachCell([&](double, double, double, PetscScalar *v) {
      for (int d = 0; d < 3; ++d)
        fluid[d] += grid.cellVolume() * (v[fvm::kBetaUp + d] - v[fvm::kBeta] * u[3 * q + d] + v[fvm::kForce + d]);
      ++q;
    });
    VecRestoreArrayRead(cv.u, &u);
  }
  // Particle side: the forces whose reaction goes to the fluid (the drag, and with
  // viscousReactionToFluid the viscous force).
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      const double f = pf.drag[3 * i + d] + pf.viscous[3 * i + d];
      particle[d] += f;
      scale += std::fabs(f);
    }
  double worst = 0;
  scale = allSum(scale);
  for (int d = 0; d < 3; ++d) worst = std::max(worst, std::fabs(allSum(fluid[d]) + allSum(particle[d])) / scale);
  say("  [%s] %ld particles, solid volume ratio %.15f, sum |F_exchanged| = %.6g N\n", closure, (long)allSum(n),
      vrep.solidVolume / vrep.particleVolume, scale);
  char what[160];
  std::snprintf(what, sizeof what, "[%s] momentum to the fluid + momentum to the particles, / sum |F|", closure);
  ck.below(what, worst, 1e-12);
  double sc = 0;
  for (int i = 0; i < n; ++i) sc += pf.coefficient[i];
  std::snprintf(what, sizeof what, "[%s] sum_b V_b beta_b vs sum_i c_i (relative)", closure);
  ck.below(what, std::fabs(rep.beta / allSum(sc) - 1), 1e-12);
  double vol = 0;
  for (int i = 0; i < n; ++i) vol += P.vol[i];
  std::snprintf(what, sizeof what, "[%s] solid deposited vs the particles' volumes", closure);
  ck.below(what, std::fabs(vrep.solidVolume / allSum(vol) - 1), 1e-12);
}

// Uniform fixed bed: one sphere per cell on a lattice shifted off the cell
// centres (so every sphere straddles 8 cells), y and z periodic, at rest in a
// uniform interstitial flow U. Away from the x ends every cell holds exactly one
// sphere's volume, n = 1 - V/V_cell, and beta must be N c with N = 1/V_cell.
static void uniformBed(Checker &ck) {
  mesh::GridSpec spec;
  spec.cells = {10, 4, 4};
  const double h = 2e-4;
  spec.length = {10 * h, 4 * h, 4 * h};
  spec.sideY = spec.sideZ = mesh::SideKind::Periodic;
  mesh::Grid grid(PETSC_COMM_WORLD, spec, 1);
  const double rho = 1000, mu = 1e-3, d = 1.5e-4, r = d / 2;
  for (double U : {0.0, 0.01, 0.2}) {
    fvm::Medium medium(grid);
    std::vector<double> x, rad, vp;
    const mesh::Box box = grid.decomposition().ownedBox();
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 10; ++i) {
          const double c[3] = {(i + 0.5 + 0.23) * h, (j + 0.5 - 0.31) * h, (k + 0.5 + 0.17) * h};
          double cw[3] = {c[0], c[1], c[2]};
          grid.decomposition().wrap(cw);
          if (!box.contains(cw)) continue;
          x.insert(x.end(), cw, cw + 3);
          rad.push_back(r);
          vp.insert(vp.end(), {0, 0, 0});
        }
    const int n = (int)rad.size();
    couple::VoidFraction vf(grid, {});
    vf.compute(x.data(), rad.data(), n, medium);
    CellVecs cv(grid);
    cv.fill(grid, [U](const double *, double *u) { u[0] = U; u[1] = u[2] = 0; }, [](const double *) { return 0.0; });
    couple::Interpolation ip(grid, mu);
    ip.update(cv.u, cv.p, &medium);
    std::vector<couple::FluidSample> smp(n);
    ip.sampleFootprint(vf.footprints(), smp.data());
    couple::FluidForceParams fpar;
    fpar.density = rho;
    fpar.viscosity = mu;
    couple::DragClosureParams cp{d, rho, mu};
    couple::ParticleForces pf;
    couple::ParticleView view;
    view.n = n;
    view.x = x.data();
    view.r = rad.data();
    view.v = vp.data();
    couple::FluidForces(fpar, couple::makeDragClosure("difelice", cp), d).compute(view, smp.data(), pf);
    couple::ExchangeDeposition ex(grid);
    ex.deposit(vf.footprints(), pf.coefficient.data(), vp.data(), pf.fluidExplicit.data(), medium);

    // The fluid takes the drag's derivative implicitly and the rest explicitly: together
    // beta (U_p - u) + f = -N c u, c the particle's drag coefficient.
    const double vc = grid.cellVolume(), nb = 1 - couple::sphereVolume(r) / vc, N = 1 / vc;
    const double c = couple::DiFelice::coefficient(d, nb, U, rho, mu);
    double errBeta = 0, errN = 0, K = 0, Kclosed = 0;
    medium.forEachCell([&](double xc, double, double, PetscScalar *v) {
      if (xc < 2 * h || xc > 8 * h) return; // the x ends hold folded volume
      errN = std::max(errN, std::fabs(v[fvm::kN] - nb));
      const double drag = U > 0 ? (v[fvm::kBeta] * U - v[fvm::kForce]) / (N * c * U) : v[fvm::kBeta] / (N * c);
      errBeta = std::max(errBeta, std::fabs(drag - 1));
      K = mu * v[fvm::kN] * v[fvm::kN] / v[fvm::kBeta];
    });
    errBeta = allMax(errBeta);
    errN = allMax(errN);
    char what[160];
    std::snprintf(what, sizeof what, "bed U=%g: interior |n - (1 - N V_p)|", U);
    ck.below(what, errN, 1e-12);
    std::snprintf(what, sizeof what, "bed U=%g: interior exchange = N c U_slip (|ratio - 1|)", U);
    ck.below(what, errBeta, 1e-12);
    if (U == 0) {
      // Stokes limit of Di Felice: c = 2.88 pi mu d n^-2.7, so K = n^4.7 / (2.88 pi N d).
      Kclosed = std::pow(nb, 4.7) / (2.88 * M_PI * N * d);
      K = allMax(K);
      say("  bed n = %.6f, K = mu n^2/beta = %.6e m^2, closed form %.6e m^2, K/d^2 = %.5f\n", nb, K, Kclosed,
          K / (d * d));
      ck.below("Stokes bed: |K / (n^4.7/(2.88 pi N d)) - 1|", std::fabs(K / Kclosed - 1), 1e-12);
    }
  }
}

// Interpolation: linear u and p are reproduced (u exactly, grad p exactly) at
// interior points, and mu Laplacian(u) of a quadratic u is exact.
static void interpolation(Checker &ck) {
  mesh::GridSpec spec;
  spec.cells = {8, 6, 6};
  spec.length = {8.0, 6.0, 6.0};
  spec.sideY = mesh::SideKind::Wall;
  spec.sideZ = mesh::SideKind::Slip;
  mesh::Grid grid(PETSC_COMM_WORLD, spec, 1);
  CellVecs cv(grid);
  const double mu = 0.7;
  cv.fill(grid,
          [](const double *x, double *u) {
            u[0] = 1 + 2 * x[0] - x[1] + 0.5 * x[2];
            u[1] = 0.3 * x[0] * x[0] + x[1];
            u[2] = -x[2] + 0.2 * x[1] * x[1];
          },
          [](const double *x) { return 3 - 0.5 * x[0] + 0.25 * x[1] - x[2]; });
  couple::Interpolation ip(grid, mu);
  ip.update(cv.u, cv.p, nullptr);
  Rng rng(5);
  const mesh::Box box = grid.decomposition().ownedBox();
  double eu = 0, eg = 0, et = 0;
  for (int t = 0; t < 400; ++t) {
    double x[3] = {rng.uniform(1.5, 6.5), rng.uniform(1.5, 4.5), rng.uniform(1.5, 4.5)};
    if (!box.contains(x)) continue;
    couple::FluidSample s;
    ip.sample(x, 1, &s);
    eu = std::max(eu, std::fabs(s.u[0] - (1 + 2 * x[0] - x[1] + 0.5 * x[2])));
    eg = std::max({eg, std::fabs(s.gradP[0] + 0.5), std::fabs(s.gradP[1] - 0.25), std::fabs(s.gradP[2] + 1)});
    et = std::max({et, std::fabs(s.divTau[0]), std::fabs(s.divTau[1] - mu * 0.6), std::fabs(s.divTau[2] - mu * 0.4)});
  }
  ck.below("interpolation: linear u reproduced (interior)", allMax(eu), 1e-12);
  ck.below("interpolation: grad p of linear p (interior)", allMax(eg), 1e-12);
  ck.below("interpolation: mu Laplacian(u) of quadratic u (interior, 1 cell from sides)", allMax(et), 1e-11);
}

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  int rc = 0;
  {
    Checker ck;
    momentumBalance(ck, "difelice");
    momentumBalance(ck, "fibre_array");
    uniformBed(ck);
    interpolation(ck);
    rc = ck.finish();
  }
  PetscFinalize();
  return rc;
}
