// The solver's preconditioner choices, each against an independent value:
//  * velocity block: the largest off-diagonal/diagonal ratio of the velocity rows,
//    measured on the assembled matrix, equals the analytic 6a/(beta + 6a) (a = mu/h^2)
//    of a Darcy box without convection, so point Jacobi is chosen; in clear fluid the
//    viscous rows give exactly 1, so AMG is;
//  * the direct Schur application (SchurUpperJacobi) is the field split's operator:
//    the same Picard and linear iteration counts and the same solution as
//    PCFIELDSPLIT to round-off, on a convective Darcy box like bench C;
//  * Schur block inner solve: hypre PFMG where L's coefficient is uniform (contrast
//    exactly 1, slip sides) and the velocity block Jacobi, BoomerAMG where a porous
//    slab puts jumps in it or the velocity block is AMG (clear fluid), and
//    BoomerAMG by request (-flow_schur_pfmg_contrast 0) gives the same solution as PFMG;
//  * the Oseen reaction in L: its largest share of a face coefficient equals the
//    analytic r/(r + beta + eps), r = rho n |u| pi/sqrt(Lx hx), and it is kept from
//    1 % (the box at U: 1.55 %) and left out below (at U/5: 0.31 %);
//  * a solver's defaults (-flow_*, -velocity_*, -pressure_*: GMRES restart, field
//    split, BoomerAMG settings) are out of the options database once it is set up,
//    so the next solver in the process sees only what the user gave (none here);
//  * the PC types: the direct application is the outer PC schurupperjacobi, the field
//    split's Schur block the PC brinkmanschur, and either type chosen without the
//    solver's operator is a PETSc error, not a crash.
#include "FlowCase.h"
#include "fvm/FlowPreconditioners.h"
#include <cstring>

using namespace testing_fp;

namespace {
const double kMu = 1e-3, kRho = 1000, kK = 1.12e-10, kU = 0.01;

mesh::GridSpec box() { // bench C's cell size (50 um) on a 20 x 8 x 8 grid, slip sides
  mesh::GridSpec g;
  g.cells = {20, 8, 8};
  g.length = {1e-3, 4e-4, 4e-4};
  g.sideY = g.sideZ = mesh::SideKind::Slip;
  return g;
}

struct Outcome {
  fvm::SolveReport rep;
  std::string pc;
  double ratio;
  bool direct;
  std::string pressurePc;
  double contrast;
  std::vector<std::vector<double>> x;
  int leftovers; // -flow_/-velocity_/-pressure_ options in the database after the solve
  double oseenShare;
  bool oseenKept;
  std::string outerPcType, schurPcType; // schurPcType: the field split's Schur block PC ("" without one)
};

void pcTypes(KSP ksp, Outcome &o) {
  PC pc;
  PCType t;
  KSPGetPC(ksp, &pc);
  PCGetType(pc, &t);
  o.outerPcType = t;
  if (o.outerPcType != PCFIELDSPLIT) return;
  PetscInt n;
  KSP *sub;
  PCFieldSplitGetSubKSP(pc, &n, &sub);
  PC spc;
  KSPGetPC(sub[n - 1], &spc);
  PCGetType(spc, &t);
  o.schurPcType = t;
  PetscFree(sub);
}

// A PC of the type, given an operator of the right size but not the solver's: its
// set-up and application must fail with a PETSc error code.
int failsWithoutOperator(const char *type) {
  fvm::registerFlowPreconditioners();
  Mat A;
  Vec x, y;
  MatCreateConstantDiagonal(PETSC_COMM_WORLD, 4, 4, PETSC_DETERMINE, PETSC_DETERMINE, 1.0, &A);
  MatCreateVecs(A, &x, &y);
  VecSet(x, 1.0);
  PC pc;
  PCCreate(PETSC_COMM_WORLD, &pc);
  PCSetOperators(pc, A, A);
  PCSetType(pc, type);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = PCApply(pc, x, y);
  PetscPopErrorHandler();
  PCDestroy(&pc);
  VecDestroy(&x);
  VecDestroy(&y);
  MatDestroy(&A);
  return ierr != 0;
}

int solverOptionsInDatabase() {
  char *all = nullptr;
  PetscOptionsGetAll(nullptr, &all);
  int n = 0;
  for (const char *p = all; (p = std::strchr(p, '-')); ++p)
    if (!std::strncmp(p, "-flow_", 6) || !std::strncmp(p, "-velocity_", 10) || !std::strncmp(p, "-pressure_", 10)) {
      say("  left in the options database: %.60s\n", p);
      ++n;
    }
  PetscFree(all);
  return n;
}

// porous: Darcy resistance everywhere; slab: 100 times that in the middle third of x.
Outcome solve(bool porous, bool convection, bool direct, double pfmgContrast = 10, bool slab = false, double U = kU) {
  fvm::FlowBoundary bc;
  bc.inletSuperficial = [U](double, double) { return U; };
  fvm::SolverSettings s;
  s.picardRtol = 1e-10;
  s.linearRtol = 1e-10;
  s.directSchur = direct;
  s.pfmgContrast = pfmgContrast;
  FlowCase fc(box(), {kRho, kMu, convection}, bc, s);
  fc.medium->setClearFluid();
  if (porous)
    fc.medium->forEachCell([slab](double x, double, double, PetscScalar *v) {
      v[fvm::kBeta] = kMu / kK * (slab && x > 1e-3 / 3 && x < 2e-3 / 3 ? 100 : 1);
    });
  Outcome o;
  o.rep = fc.solver->solveSteady(*fc.medium);
  o.pc = fc.solver->velocityPreconditioner();
  o.ratio = fc.solver->velocityOffDiagonal();
  o.direct = fc.solver->directSchur();
  o.pressurePc = fc.solver->brinkmanSchur()->innerPreconditioner();
  o.contrast = fc.solver->brinkmanSchur()->coefficientContrast();
  o.leftovers = solverOptionsInDatabase();
  o.oseenShare = fc.solver->brinkmanSchur()->oseenShare();
  o.oseenKept = fc.solver->brinkmanSchur()->oseenKept();
  pcTypes(fc.solver->ksp(), o);
  for (int c = 0; c < 4; ++c) o.x.push_back(fvm::gatherNatural(fc.grid->dm(), fc.solver->state(), c));
  return o;
}
// Largest difference of u and of p between two solutions, relative to the second's
// largest value (v and w vanish in the slip box, so they are not compared).
double uAndPDifference(const Outcome &a, const Outcome &b) {
  double worst = 0;
  for (int c : {0, 3}) {
    double scale = 0, diff = 0;
    for (size_t i = 0; i < a.x[c].size(); ++i) {
      scale = std::max(scale, std::fabs(b.x[c][i]));
      diff = std::max(diff, std::fabs(a.x[c][i] - b.x[c][i]));
    }
    worst = std::max(worst, diff / scale);
  }
  return worst;
}
} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  Checker ck;
  {
    const double a = kMu / (5e-5 * 5e-5), want = 6 * a / (kMu / kK + 6 * a);
    Outcome o = solve(true, false, true);
    say("Darcy box, no convection: velocity block %s, ratio %.12g (analytic %.12g), direct %d\n", o.pc.c_str(),
        o.ratio, want, (int)o.direct);
    ck.below("Darcy box: |measured ratio / (6a/(beta+6a)) - 1|", std::fabs(o.ratio / want - 1), 1e-12);
    ck.equal("Darcy box: point Jacobi chosen (1 = yes)", o.pc == "jacobi", 1);
    ck.equal("Darcy box: Schur upper factorisation applied directly (1 = yes)", o.direct, 1);
    ck.equal("Darcy box: the outer PC is of type schurupperjacobi (1 = yes)", o.outerPcType == fvm::PCSCHURUPPERJACOBI, 1);
    ck.equal("Darcy box: converged (1 = yes)", o.rep.converged, 1);
    ck.equal("Darcy box: solver defaults left in the options database", o.leftovers, 0);
    say("Darcy box: Schur inner solve %s, coefficient contrast %.15g\n", o.pressurePc.c_str(), o.contrast);
    ck.below("Darcy box: |L's coefficient contrast - 1| (uniform medium)", std::fabs(o.contrast - 1), 1e-12);
    ck.equal("Darcy box: PFMG chosen for the Schur inner solve (1 = yes)", o.pressurePc == "pfmg", 1);
  }
  {
    // A cell next to the slab has a face at beta (weight 1/beta) and one at the mean
    // (beta + 100 beta)/2: contrast 50.5 (eps = mu/Lx^2 shifts it by 1e-4).
    Outcome o = solve(true, false, true, 10, true);
    say("Darcy slab (100x the resistance) in a Darcy box: velocity block %s, Schur inner solve %s, "
        "coefficient contrast %.6g\n", o.pc.c_str(), o.pressurePc.c_str(), o.contrast);
    ck.equal("slab: point Jacobi velocity block (1 = yes)", o.pc == "jacobi", 1);
    ck.below("slab: |L's coefficient contrast / 50.5 - 1|", std::fabs(o.contrast / 50.5 - 1), 1e-3);
    ck.equal("slab: BoomerAMG chosen for the Schur inner solve (1 = yes)", o.pressurePc == "hypre", 1);
    ck.equal("slab: converged (1 = yes)", o.rep.converged, 1);
  }
  {
    Outcome o = solve(false, false, true);
    say("clear fluid, no convection: velocity block %s, ratio %.12g, direct %d\n", o.pc.c_str(), o.ratio,
        (int)o.direct);
    ck.below("clear fluid: |ratio - 1| (viscous rows: off-diagonal sum = diagonal)", std::fabs(o.ratio - 1), 1e-12);
    ck.equal("clear fluid: AMG chosen (1 = yes)", o.pc == "hypre", 1);
    ck.equal("clear fluid: field split used (1 = yes)", !o.direct, 1);
    ck.equal("clear fluid: the Schur block's PC is of type brinkmanschur (1 = yes)",
             o.outerPcType == PCFIELDSPLIT && o.schurPcType == fvm::PCBRINKMANSCHUR, 1);
    ck.equal("clear fluid: solver defaults left in the options database", o.leftovers, 0);
    // contrast 1 too, but with an AMG velocity block L keeps BoomerAMG
    ck.below("clear fluid: |L's coefficient contrast - 1|", std::fabs(o.contrast - 1), 1e-12);
    ck.equal("clear fluid: BoomerAMG for the Schur inner solve (1 = yes)", o.pressurePc == "hypre", 1);
  }
  {
    Outcome d = solve(true, true, true), f = solve(true, true, false);
    say("convective Darcy box: direct %d Picard %d linear %d; field split %d Picard %d linear %d\n", (int)d.direct,
        d.rep.picardIterations, d.rep.linearIterations, (int)f.direct, f.rep.picardIterations,
        f.rep.linearIterations);
    ck.equal("convective box: direct application used (1 = yes)", d.direct && !f.direct, 1);
    ck.equal("convective box: both converged (1 = yes)", d.rep.converged && f.rep.converged, 1);
    ck.equal("convective box: Picard iterations, direct vs field split", d.rep.picardIterations,
             f.rep.picardIterations);
    ck.equal("convective box: linear iterations, direct vs field split", d.rep.linearIterations,
             f.rep.linearIterations);
    const double worst = uAndPDifference(d, f);
    ck.below("convective box: max relative difference of u and p, direct vs field split", worst, 1e-10);
    // the same box with BoomerAMG for the Schur inner solve: another preconditioner, the same answer
    Outcome b = solve(true, true, true, 0.0);
    say("convective Darcy box: %s Picard %d linear %d; %s Picard %d linear %d\n", d.pressurePc.c_str(),
        d.rep.picardIterations, d.rep.linearIterations, b.pressurePc.c_str(), b.rep.picardIterations,
        b.rep.linearIterations);
    ck.equal("convective box: PFMG by default, BoomerAMG with contrast limit 0 (1 = yes)",
             d.pressurePc == "pfmg" && b.pressurePc == "hypre", 1);
    ck.equal("convective box: BoomerAMG run converged (1 = yes)", b.rep.converged, 1);
    ck.below("convective box: max relative difference of u and p, PFMG vs BoomerAMG", uAndPDifference(d, b), 1e-9);
  }
  for (double U : {kU, kU / 5}) {
    // n = 1; the plug flow u = U on every x-face gives the largest Oseen rate (x direction)
    const double r = kRho * U * M_PI / std::sqrt(1e-3 * 5e-5), want = r / (r + kMu / kK + kMu / (1e-3 * 1e-3));
    Outcome o = solve(true, true, true, 10, false, U);
    say("convective Darcy box at U = %g: Oseen share of L's face coefficients %.10g (analytic %.10g), %s\n", U,
        o.oseenShare, want, o.oseenKept ? "kept" : "left out");
    ck.below("convective box: |Oseen share / analytic - 1|", std::fabs(o.oseenShare / want - 1), 1e-8);
    ck.equal("convective box: Oseen term kept from 1 % (1 = yes)", o.oseenKept, want >= 0.01);
    ck.equal("convective box: converged (1 = yes)", o.rep.converged, 1);
  }
  ck.equal("brinkmanschur without the solver's operator: PETSc error (1 = yes)",
           failsWithoutOperator(fvm::PCBRINKMANSCHUR), 1);
  ck.equal("schurupperjacobi without the solver's operator: PETSc error (1 = yes)",
           failsWithoutOperator(fvm::PCSCHURUPPERJACOBI), 1);
  int rc = ck.finish();
  PetscFinalize();
  return rc;
}
