#include "fvm/FlowSolver.h"
#include <algorithm>
#include <cmath>

namespace fvm {
namespace {
// Set an option default unless the user already gave it (users always win).
void setDefault(const char *name, const char *value) {
  PetscBool has = PETSC_FALSE;
  PetscOptionsHasName(nullptr, nullptr, name, &has);
  if (!has) PetscOptionsSetValue(nullptr, name, value);
}
} // namespace

FlowSolver::FlowSolver(const mesh::Grid &grid, const FluidProperties &fluid, const FlowBoundary &bc,
                       const SolverSettings &settings)
    : grid_(grid), asm_(grid, fluid, bc), set_(settings) {
  A_ = asm_.createMatrix();
  DMCreateGlobalVector(grid_.dm(), &x_);
  VecDuplicate(x_, &b_);
  VecDuplicate(x_, &r_);
  DMCreateLocalVector(grid_.dm(), &xLocal_);
  DMCreateLocalVector(grid_.dm(), &oldLocal_);
  VecSet(x_, 0.0);
  if (settings.brinkmanSchur) schur_ = std::make_unique<BrinkmanSchur>(grid, fluid);
  configureKsp();
}

FlowSolver::~FlowSolver() {
  KSPDestroy(&ksp_);
  MatDestroy(&A_);
  VecDestroy(&x_);
  VecDestroy(&b_);
  VecDestroy(&r_);
  VecDestroy(&xLocal_);
  VecDestroy(&oldLocal_);
  VecDestroy(&medLocal_);
}

void FlowSolver::configureKsp() {
  setDefault("-flow_ksp_type", "fgmres");
  setDefault("-flow_ksp_gmres_restart", "200");
  setDefault("-flow_pc_type", "fieldsplit");
  setDefault("-flow_pc_fieldsplit_type", "schur");
  setDefault("-flow_pc_fieldsplit_schur_fact_type", "full");
  setDefault("-flow_pc_fieldsplit_schur_precondition", "selfp");
  setDefault("-velocity_ksp_type", "preonly");
  setDefault("-velocity_pc_type", "hypre");
  if (!schur_) { // with the Brinkman Schur PC, -pressure_ steers its inner solve (defaults set there)
    setDefault("-pressure_ksp_type", "preonly");
    setDefault("-pressure_pc_type", "hypre");
  }
  KSPCreate(grid_.decomposition().comm(), &ksp_);
  KSPSetOptionsPrefix(ksp_, "flow_");
  KSPSetTolerances(ksp_, set_.linearRtol, 1e-50, PETSC_DEFAULT, set_.linearMaxIt);
  PC pc;
  KSPGetPC(ksp_, &pc);
  PCSetType(pc, PCFIELDSPLIT);
  PCFieldSplitSetIS(pc, "velocity", asm_.velocityRows());
  PCFieldSplitSetIS(pc, "pressure", asm_.pressureRows());
  KSPSetFromOptions(ksp_);
  // Relative tolerances measure the reduction of the current residual, so a
  // Picard step that starts close to the answer does not over-solve.
  KSPConvergedDefaultSetUIRNorm(ksp_);
  KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE); // Picard and time steps start from the last state
}

double FlowSolver::cflStep(double dtMax) const {
  double rate = 0;
  for (int c = 0; c < 3; ++c) {
    PetscReal m;
    VecStrideNorm(x_, c, NORM_INFINITY, &m);
    rate = std::max(rate, m / grid_.h(c));
  }
  return rate > 0 ? std::min(dtMax, set_.cfl / rate) : dtMax;
}

void FlowSolver::setupKsp(double dt) {
  KSPSetOperators(ksp_, A_, A_);
  if (schur_) schur_->update(medLocal_, dt);
  if (kspReady_) return;
  PC pc;
  KSPGetPC(ksp_, &pc);
  if (schur_) PCFieldSplitSetSchurPre(pc, PC_FIELDSPLIT_SCHUR_PRE_USER, schur_->operatorL());
  KSPSetUp(ksp_);
  PCType t;
  PCGetType(pc, &t);
  PetscBool isfs;
  PetscStrcmp(t, PCFIELDSPLIT, &isfs);
  if (isfs) {
    PetscInt n;
    KSP *sub;
    PCFieldSplitGetSubKSP(pc, &n, &sub);
    if (n == 2) {
      KSPSetOptionsPrefix(sub[0], "velocity_");
      KSPSetOptionsPrefix(sub[1], schur_ ? "schur_" : "pressure_");
      KSPSetFromOptions(sub[0]);
      KSPSetFromOptions(sub[1]);
      if (schur_) {
        PC spc;
        KSPSetType(sub[1], KSPPREONLY);
        KSPGetPC(sub[1], &spc);
        schur_->attach(spc);
      }
    }
    PetscFree(sub);
  }
  kspReady_ = true;
}

void FlowSolver::prepare(Medium &medium) {
  if (!medLocal_) DMCreateLocalVector(medium.dm(), &medLocal_);
  if (update_) update_(x_, medium);
  DMGlobalToLocal(medium.dm(), medium.global(), INSERT_VALUES, medLocal_);
  DMGlobalToLocal(grid_.dm(), x_, INSERT_VALUES, xLocal_);
  AssemblyState st{medLocal_, xLocal_, nullptr, 0.0};
  asm_.assemble(A_, b_, st);
  setupKsp(0.0);
}

SolveReport FlowSolver::solveSteady(Medium &medium) { return solve(medium, 0.0); }
SolveReport FlowSolver::step(Medium &medium, double dt) { return solve(medium, dt); }

SolveReport FlowSolver::solve(Medium &medium, double dt) {
  SolveReport rep;
  if (!medLocal_) DMCreateLocalVector(medium.dm(), &medLocal_);
  if (dt > 0) DMGlobalToLocal(grid_.dm(), x_, INSERT_VALUES, oldLocal_);
  const bool linear = !(asm_.fluid().convection && asm_.fluid().density > 0) && !update_;
  for (int it = 0;; ++it) {
    if (update_) update_(x_, medium);
    DMGlobalToLocal(medium.dm(), medium.global(), INSERT_VALUES, medLocal_);
    DMGlobalToLocal(grid_.dm(), x_, INSERT_VALUES, xLocal_);
    AssemblyState st{medLocal_, xLocal_, dt > 0 ? oldLocal_ : nullptr, dt};
    asm_.assemble(A_, b_, st);
    PetscReal bnorm, rnorm;
    VecNorm(b_, NORM_2, &bnorm);
    MatMult(A_, x_, r_);
    VecAYPX(r_, -1.0, b_);
    VecNorm(r_, NORM_2, &rnorm);
    const double res = bnorm > 0 ? rnorm / bnorm : rnorm;
    rep.residual = res;
    if (monitor_) monitor_(it, res, rep.lastLinearIterations);
    if (!std::isfinite(res)) {
      rep.reason = "flow residual is not finite (NaN/Inf) at Picard iteration " + std::to_string(it);
      return rep;
    }
    if (it > 0 && res < set_.picardRtol) {
      // Polish with one tight linear solve on the converged operator, so mass
      // conservation (div n U = q) holds to the linear tolerance, not the Picard one.
      KSPSetTolerances(ksp_, set_.linearRtol, 1e-50, PETSC_DEFAULT, set_.linearMaxIt);
      KSPSolve(ksp_, b_, x_);
      PetscInt its;
      KSPGetIterationNumber(ksp_, &its);
      rep.linearIterations += (int)its;
      rep.converged = true;
      return rep;
    }
    if (it >= set_.picardMaxIt) {
      rep.reason = "Picard iteration did not reach -flow_picard_rtol " + std::to_string(set_.picardRtol) +
                   " in " + std::to_string(set_.picardMaxIt) + " iterations (residual " + std::to_string(res) + ")";
      return rep;
    }
    setupKsp(dt);
    // Inexact Picard: each linear solve only needs to beat the nonlinear target.
    if (!linear) KSPSetTolerances(ksp_, std::max(set_.linearRtol, 1e-3), 0.1 * set_.picardRtol * bnorm, PETSC_DEFAULT,
                                  set_.linearMaxIt);
    KSPSolve(ksp_, b_, x_);
    KSPConvergedReason reason;
    KSPGetConvergedReason(ksp_, &reason);
    PetscInt its;
    KSPGetIterationNumber(ksp_, &its);
    rep.lastLinearIterations = (int)its;
    rep.linearIterations += (int)its;
    rep.picardIterations = it + 1;
    if (reason < 0) {
      rep.reason = std::string("flow linear solve failed: ") + KSPConvergedReasons[reason] + " after " +
                   std::to_string(its) + " iterations (see -flow_ksp_monitor)";
      return rep;
    }
    if (linear) {
      PetscReal fn;
      KSPGetResidualNorm(ksp_, &fn);
      rep.residual = bnorm > 0 ? fn / bnorm : fn;
      rep.converged = true;
      if (monitor_) monitor_(it + 1, rep.residual, rep.lastLinearIterations);
      return rep;
    }
  }
}

} // namespace fvm
