// The Picard driver of FlowSolver: assembly at the current iterate, the steady solve
// (from the Darcy state when at rest, inexact linear solves, a final tight one) and the
// implicit time step. The saddle-point solver it calls is FlowSolver.cpp.
#include "fvm/DarcyStart.h"
#include "fvm/FlowEvents.h"
#include "fvm/FlowSolver.h"
#include "fvm/Slots.h"
#include "sys/LogEvents.h"
#include "sys/PetscError.h"
#include "sys/PetscShims.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace fvm {

PetscErrorCode flowEvents(const FlowEvents **events) {
  static FlowEvents e;
  static bool registered = false; // after PetscInitialize, at the first solver
  PetscFunctionBeginUser;
  if (!registered) {
    PetscCall(sys::registerEvents("fibreperm flow", {{"FlowAssemble", &e.assemble},
                                                     {"FlowCreateMatrix", &e.create},
                                                     {"FlowSchurUpdate", &e.schur},
                                                     {"FlowDarcyStart", &e.darcy}}));
    registered = true;
  }
  *events = &e;
  PetscFunctionReturn(0);
}

PetscErrorCode FlowSolver::stampOf(Vec v, Stamp *st) {
  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetId((PetscObject)v, &st->id));
  st->state = sys::objectState((PetscObject)v);
  PetscFunctionReturn(0);
}

PetscErrorCode FlowSolver::assemble(Medium &medium, double dt) {
  Stamp ms, xs;
  const FlowEvents *events;
  PetscFunctionBeginUser;
  PetscCall(stampOf(medium.global(), &ms));
  PetscCall(stampOf(x_, &xs));
  if (dt == 0 && ms == assembledMedium_ && xs == assembledState_) PetscFunctionReturn(0); // A, b are this state's
  PetscCall(flowEvents(&events));
  medLocal_ = medium.ghosted();
  PetscCall(DMGlobalToLocal(grid_.dm(), x_, INSERT_VALUES, xLocal_));
  Vec iterate = xLocal_;
  PetscReal xmax = 1;
  if (dt == 0 && asm_.fluid().convection && asm_.fluid().density > 0) PetscCall(VecNorm(x_, NORM_INFINITY, &xmax));
  Vec plug = nullptr, plugLocal = nullptr;
  linearisedRate_ = -1;
  if (xmax == 0) { // a steady solve from rest; the plug flow lives in the DM's pool only while needed
    PetscCall(DMGetGlobalVector(grid_.dm(), &plug));
    PetscCall(DMGetLocalVector(grid_.dm(), &plugLocal));
    PetscCall(plugFlow(plug, plugLocal));
    iterate = plugLocal;
    PetscCall(oseenRateOf(plug, &linearisedRate_));
  }
  AssemblyState st{medLocal_, iterate, dt > 0 ? oldLocal_ : nullptr, dt};
  // The first call creates A_ from the pattern it records (its own log event); later
  // ones re-emit the Fixed part (all but convection and the old level) only when
  // the medium or dt changed.
  const PetscLogEvent ev = A_ ? events->assemble : events->create;
  PetscCall(PetscLogEventBegin(ev, 0, 0, 0, 0));
  asm_.assemble(A_, b_, st, !(ms == fixedMedium_) || dt != fixedDt_);
  PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
  if (plug) {
    PetscCall(DMRestoreLocalVector(grid_.dm(), &plugLocal));
    PetscCall(DMRestoreGlobalVector(grid_.dm(), &plug));
  }
  fixedMedium_ = ms;
  fixedDt_ = dt;
  assembledMedium_ = dt == 0 ? ms : Stamp{};
  assembledState_ = dt == 0 ? xs : Stamp{};
  PetscFunctionReturn(0);
}

// Linearising convection about rest drops the momentum the inlet brings in, and the
// first Picard step then only reaches the Stokes solution. Linearising about the
// inlet's plug flow, u = U_inlet(y, z) / n_face, keeps it; the solve itself still
// starts from rest.
PetscErrorCode FlowSolver::plugFlow(Vec plug, Vec plugLocal) const {
  PetscScalar ****u;
  const PetscScalar ****m;
  DM mdm;
  PetscFunctionBeginUser;
  PetscCall(VecGetDM(medLocal_, &mdm));
  PetscCall(DMDAVecGetArrayDOF(grid_.dm(), plug, &u));
  PetscCall(DMDAVecGetArrayDOFRead(mdm, medLocal_, &m));
  const mesh::Int3 s = grid_.ownedStart(), c = grid_.ownedCount();
  const PetscInt nx = grid_.cells()[0];
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) {
        const double nf = i + 1 < nx ? 0.5 * (m[k][j][i][kN] + m[k][j][i + 1][kN]) : m[k][j][i][kN];
        u[k][j][i][0] = asm_.inletVelocity(j, k, nf);
        u[k][j][i][1] = u[k][j][i][2] = u[k][j][i][3] = 0;
      }
  PetscCall(DMDAVecRestoreArrayDOFRead(mdm, medLocal_, &m));
  PetscCall(DMDAVecRestoreArrayDOF(grid_.dm(), plug, &u));
  PetscCall(DMGlobalToLocal(grid_.dm(), plug, INSERT_VALUES, plugLocal));
  PetscFunctionReturn(0);
}

void FlowSolver::prepare(Medium &medium) {
  if (update_) update_(x_, medium);
  sys::petscCheck(assemble(medium, 0.0), "fvm::FlowSolver::prepare");
  sys::petscCheck(setupKsp(0.0), "fvm::FlowSolver::prepare");
}

// A PETSc error inside the solve (its message is printed above) ends the solve with a
// reason instead of being taken for a converged or diverged iteration.
PetscErrorCode FlowSolver::linearSolve(SolveReport &rep, bool *ok) {
  PetscFunctionBeginUser;
  const PetscErrorCode ierr = KSPSolve(ksp_, b_, x_);
  if (ierr) rep.reason = "flow: the linear solve stopped with PETSc error " + std::to_string((int)ierr) +
                         " (message above)";
  *ok = ierr == 0;
  PetscFunctionReturn(0);
}

SolveReport FlowSolver::solveSteady(Medium &medium) { return step(medium, 0.0); }

SolveReport FlowSolver::step(Medium &medium, double dt) {
  SolveReport rep;
  sys::petscCheck(solve(medium, dt, rep), dt > 0 ? "fvm::FlowSolver::step" : "fvm::FlowSolver::solveSteady");
  return rep;
}

PetscErrorCode FlowSolver::startFromDarcy(Medium &medium, SolveReport &rep) {
  PetscReal xmax;
  Stamp xs, ms;
  const FlowEvents *events;
  PetscFunctionBeginUser;
  PetscCall(VecNorm(x_, NORM_INFINITY, &xmax));
  if (xmax != 0) PetscFunctionReturn(0); // only from rest: start from the medium's Darcy state instead
  PetscCall(flowEvents(&events));
  PetscCall(stampOf(x_, &xs));
  PetscCall(stampOf(medium.global(), &ms));
  const bool prepared = A_ && xs == assembledState_;
  PetscCall(PetscLogEventBegin(events->darcy, 0, 0, 0, 0));
  // The Schur block prepare() set up may hold the Darcy operator already (no
  // convection, or an Oseen term too small to keep), if built on this medium's assembly.
  const bool current = preconditionerCurrent(0.0) && ms == assembledMedium_;
  const DarcyStart::Result d = darcy_->compute(medium.ghosted(), x_, current ? schur_.get() : nullptr);
  PetscCall(PetscLogEventEnd(events->darcy, 0, 0, 0, 0));
  rep.darcyStartIterations = d.converged ? d.iterations : -1; // not converged: still at rest
  rep.darcyStartFailed = !d.converged;
  // The first solve keeps the assembly prepare() made at rest (convection linearised
  // about the inlet's plug flow) and its preconditioner, with the Darcy state as its
  // initial guess: linearising about that instead would cost an assembly for a step
  // the Picard iteration corrects anyway.
  if (prepared && d.converged) PetscCall(stampOf(x_, &assembledState_));
  PetscFunctionReturn(0);
}

PetscErrorCode FlowSolver::residual(double *res, PetscReal *bnorm) {
  PetscReal rnorm;
  PetscFunctionBeginUser;
  PetscCall(VecNorm(b_, NORM_2, bnorm));
  PetscCall(MatMult(A_, x_, r_));
  PetscCall(VecAYPX(r_, -1.0, b_));
  PetscCall(VecNorm(r_, NORM_2, &rnorm));
  *res = *bnorm > 0 ? rnorm / *bnorm : rnorm;
  PetscFunctionReturn(0);
}

// Polish with one tight linear solve on the converged operator, so mass conservation
// (div n U = q) holds to the linear tolerance, not the Picard one: ||r|| <= linear_rtol
// ||b|| (relative to the polish's own first residual the target would lie below
// round-off). The weighted continuity rows make ||b|| a fair scale for the mass defect too.
PetscErrorCode FlowSolver::polish(PetscReal bnorm, SolveReport &rep) {
  PetscInt its;
  KSPConvergedReason reason;
  bool ok = false;
  PetscFunctionBeginUser;
  PetscCall(KSPSetTolerances(ksp_, set_.linearRtol, set_.linearRtol * bnorm, PETSC_DEFAULT, set_.linearMaxIt));
  PetscCall(linearSolve(rep, &ok));
  if (!ok) PetscFunctionReturn(0);
  PetscCall(KSPGetIterationNumber(ksp_, &its));
  rep.linearIterations += (int)its;
  PetscCall(KSPGetConvergedReason(ksp_, &reason));
  if (reason < 0) { // div(n U) = q would not hold to -flow_linear_rtol: no converged summary
    rep.reason = std::string("flow: the final tight linear solve (-flow_linear_rtol) failed: ") +
                 KSPConvergedReasons[reason] + " after " + std::to_string(its) +
                 " iterations (raise -flow_linear_max_it)";
    PetscFunctionReturn(0);
  }
  rep.converged = true;
  PetscFunctionReturn(0);
}

// One Picard iteration's linear solve. Inexact Picard: each linear solve only needs to
// beat the nonlinear target, by a margin that grows as the iteration slows. Solve errors
// e accumulate in a fixed-point iteration of contraction kappa to about e/(1-kappa), so
// e <= (1-kappa) target/2, kappa from the last two residuals (the permeability scene at
// Re 100 contracts by 0.96 per step and stalled at 2e-6 against a 1e-6 target with e =
// target/10). rep.reason is set if it failed; for a linear problem rep.converged.
PetscErrorCode FlowSolver::picardStep(int it, double dt, bool linear, PetscReal bnorm, double kappa, SolveReport &rep) {
  PetscInt its;
  KSPConvergedReason reason;
  bool ok = false;
  PetscFunctionBeginUser;
  PetscCall(setupKsp(dt));
  if (!linear)
    PetscCall(KSPSetTolerances(ksp_, std::max(set_.linearRtol, set_.picardLinearRtol),
                               std::min(0.1, 0.5 * (1 - kappa)) * set_.picardRtol * bnorm, PETSC_DEFAULT,
                               set_.linearMaxIt));
  else if (dt == 0) // a linear steady solve ends at ||r|| <= rtol ||b||, also from a start close to it
    PetscCall(KSPSetTolerances(ksp_, set_.linearRtol, set_.linearRtol * bnorm, PETSC_DEFAULT, set_.linearMaxIt));
  PetscCall(linearSolve(rep, &ok));
  if (!ok) PetscFunctionReturn(0);
  PetscCall(KSPGetConvergedReason(ksp_, &reason));
  PetscCall(KSPGetIterationNumber(ksp_, &its));
  rep.lastLinearIterations = (int)its;
  lastIts_ = (int)its;
  if (itsAtRebuild_ < 0) itsAtRebuild_ = (int)its;
  rep.linearIterations += (int)its;
  rep.picardIterations = it + 1;
  if (reason < 0) {
    rep.reason = std::string("flow linear solve failed: ") + KSPConvergedReasons[reason] + " after " +
                 std::to_string(its) + " iterations (see -flow_ksp_monitor)";
    PetscFunctionReturn(0);
  }
  if (linear) {
    PetscReal fn;
    PetscCall(KSPGetResidualNorm(ksp_, &fn));
    rep.residual = bnorm > 0 ? fn / bnorm : fn;
    rep.converged = true;
    if (monitor_) monitor_(it + 1, rep.residual, rep.lastLinearIterations);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode FlowSolver::solve(Medium &medium, double dt, SolveReport &rep) {
  PetscFunctionBeginUser;
  if (dt > 0) {
    if (!oldLocal_) PetscCall(DMCreateLocalVector(grid_.dm(), &oldLocal_));
    PetscCall(DMGlobalToLocal(grid_.dm(), x_, INSERT_VALUES, oldLocal_));
  }
  const bool linear = !(asm_.fluid().convection && asm_.fluid().density > 0) && !update_;
  if (dt == 0 && set_.darcyStart) PetscCall(startFromDarcy(medium, rep));
  double prevRes = -1;
  for (int it = 0;; ++it) {
    if (update_) update_(x_, medium);
    PetscCall(assemble(medium, dt));
    double res;
    PetscReal bnorm;
    PetscCall(residual(&res, &bnorm));
    rep.residual = res;
    if (monitor_) monitor_(it, res, rep.lastLinearIterations);
    if (!std::isfinite(res)) {
      rep.reason = "flow residual is not finite (NaN/Inf) at Picard iteration " + std::to_string(it);
      PetscFunctionReturn(0);
    }
    if (it > 0 && res < set_.picardRtol) {
      PetscCall(polish(bnorm, rep));
      PetscFunctionReturn(0);
    }
    if (it >= set_.picardMaxIt) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "flow: the Picard iteration did not reach -flow_picard_rtol %g in -flow_picard_max_it %d "
                    "iterations (residual %.3g)",
                    set_.picardRtol, set_.picardMaxIt, res);
      rep.reason = buf;
      PetscFunctionReturn(0);
    }
    const double kappa = prevRes > 0 ? std::min(0.99, res / prevRes) : 0.0;
    prevRes = res;
    PetscCall(picardStep(it, dt, linear, bnorm, kappa, rep));
    if (!rep.reason.empty() || rep.converged) PetscFunctionReturn(0);
  }
}

} // namespace fvm
