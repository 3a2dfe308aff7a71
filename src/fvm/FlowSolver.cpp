#include "fvm/FlowSolver.h"
#include "fvm/DarcyStart.h"
#include "fvm/FlowEvents.h"
#include "fvm/FlowPreconditioners.h"
#include "fvm/HypreDefaults.h"
#include "fvm/SchurUpperJacobi.h"
#include "fvm/Slots.h"
#include "sys/PetscError.h"
#include "sys/PetscShims.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace fvm {

namespace {
// The value of a string option, or fallback if it is not set.
PetscErrorCode optionString(const char *name, const char *fallback, std::string *value) {
  char v[64];
  PetscFunctionBeginUser;
  std::snprintf(v, sizeof v, "%s", fallback);
  PetscCall(PetscOptionsGetString(nullptr, nullptr, name, v, sizeof v, nullptr));
  *value = v;
  PetscFunctionReturn(0);
}

PetscErrorCode given(const char *name, bool *yes) {
  PetscBool has = PETSC_FALSE;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, name, &has));
  *yes = has;
  PetscFunctionReturn(0);
}

// Whether an option under -velocity_ is left that nothing has read yet (options the
// velocity sub-solver of the field split would read).
PetscErrorCode unreadVelocityOption(bool *any) {
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  *any = false;
  for (PetscInt i = 0; i < n; ++i) {
    const char *name = names[i][0] == '-' ? names[i] + 1 : names[i];
    if (!std::strncmp(name, "velocity_", 9)) *any = true;
  }
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  PetscFunctionReturn(0);
}
} // namespace

FlowSolver::FlowSolver(const mesh::Grid &grid, const FluidProperties &fluid, const FlowBoundary &bc,
                       const SolverSettings &settings)
    : grid_(grid), asm_(grid, fluid, bc), set_(settings) {
  sys::petscCheck(create(), "fvm::FlowSolver");
}

PetscErrorCode FlowSolver::create() {
  PetscFunctionBeginUser;
  PetscCall(registerFlowPreconditioners());
  PetscCall(DMCreateGlobalVector(grid_.dm(), &x_));
  PetscCall(VecDuplicate(x_, &b_));
  PetscCall(VecDuplicate(x_, &r_));
  PetscCall(DMCreateLocalVector(grid_.dm(), &xLocal_)); // oldLocal_: at the first time step
  PetscCall(VecSet(x_, 0.0));
  if (set_.brinkmanSchur) schur_ = std::make_unique<BrinkmanSchur>(grid_, asm_.fluid(), set_.pfmgContrast);
  PetscCall(configureKsp());
  if (set_.darcyStart)
    darcy_ = std::make_unique<DarcyStart>(grid_, asm_, set_.pfmgContrast, std::max(set_.linearRtol, set_.picardRtol),
                                          set_.linearMaxIt);
  PetscFunctionReturn(0);
}

FlowSolver::~FlowSolver() {
  KSPDestroy(&ksp_);
  MatDestroy(&A_);
  VecDestroy(&x_);
  VecDestroy(&b_);
  VecDestroy(&r_);
  VecDestroy(&xLocal_);
  VecDestroy(&oldLocal_);
}

// With the default inner solves (preonly: one AMG cycle, Jacobi, one Schur application)
// the preconditioner is a fixed linear operator, so right-preconditioned GMRES (restart
// 200) suffices and stores half of FGMRES's vectors; an inner Krylov method makes it
// vary: FGMRES. The field split is Schur, upper factorisation, selfp (the Brinkman
// block replaces selfp's matrix at the first set-up). Set before KSPSetFromOptions, so
// the user's -flow_ options override them.
PetscErrorCode FlowSolver::setOuterDefaults() {
  std::string vt, pt;
  PC pc;
  PetscFunctionBeginUser;
  PetscCall(optionString("-velocity_ksp_type", KSPPREONLY, &vt));
  PetscCall(optionString("-pressure_ksp_type", KSPPREONLY, &pt));
  PetscCall(KSPSetType(ksp_, vt != KSPPREONLY || pt != KSPPREONLY ? KSPFGMRES : KSPGMRES));
  PetscCall(KSPGMRESSetRestart(ksp_, 200));
  PetscCall(KSPSetPCSide(ksp_, PC_RIGHT));
  PetscCall(KSPGetPC(ksp_, &pc));
  PetscCall(PCSetType(pc, PCFIELDSPLIT));
  PetscCall(PCFieldSplitSetType(pc, PC_COMPOSITE_SCHUR));
  PetscCall(PCFieldSplitSetSchurFactType(pc, PC_FIELDSPLIT_SCHUR_FACT_UPPER));
  PetscCall(PCFieldSplitSetSchurPre(pc, PC_FIELDSPLIT_SCHUR_PRE_SELFP, nullptr));
  PetscFunctionReturn(0);
}

PetscErrorCode FlowSolver::configureKsp() {
  PC pc;
  PetscFunctionBeginUser;
  PetscCall(KSPCreate(grid_.decomposition().comm(), &ksp_));
  PetscCall(KSPSetOptionsPrefix(ksp_, "flow_"));
  PetscCall(KSPSetTolerances(ksp_, set_.linearRtol, 1e-50, PETSC_DEFAULT, set_.linearMaxIt));
  PetscCall(setOuterDefaults());
  PetscCall(KSPGetPC(ksp_, &pc));
  PetscCall(PCFieldSplitSetIS(pc, "velocity", asm_.velocityRows()));
  PetscCall(PCFieldSplitSetIS(pc, "pressure", asm_.pressureRows()));
  PetscCall(KSPSetFromOptions(ksp_));
  // A -flow_ksp_type other than the default resets the method's own settings: the
  // restart and the side again, unless given (a direct solve, preonly, keeps PETSc's side).
  KSPType type;
  bool restart = false, side = false;
  PetscCall(KSPGetType(ksp_, &type));
  PetscCall(given("-flow_ksp_gmres_restart", &restart));
  PetscCall(given("-flow_ksp_pc_side", &side));
  const std::string t = type;
  if (!restart && (t == KSPGMRES || t == KSPFGMRES)) PetscCall(KSPGMRESSetRestart(ksp_, 200));
  if (!side && t == KSPPREONLY) PetscCall(KSPSetPCSide(ksp_, PC_SIDE_DEFAULT));
  PCType pcType;
  PetscCall(PCGetType(pc, &pcType));
  outerPc_ = pcType;
  // (-flow_ksp_diagonal_scale is refused by the app: the continuity rows' diagonal is 0.
  // The assembler relies on A and b coming back from a solve unchanged.)
  // Relative tolerances measure the reduction of the current residual, so a
  // Picard step that starts close to the answer does not over-solve.
  PetscCall(KSPConvergedDefaultSetUIRNorm(ksp_));
  // Picard and time steps start from the last state (a direct solve, preonly, needs none)
  if (t != KSPPREONLY) PetscCall(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE));
  PetscFunctionReturn(0);
}

PetscErrorCode FlowSolver::velocityOverLength(Vec state, const double len[3], double *rate) const {
  PetscFunctionBeginUser;
  *rate = 0;
  for (int c = 0; c < 3; ++c) {
    PetscReal m;
    PetscCall(VecStrideNorm(state, c, NORM_INFINITY, &m));
    *rate = std::max(*rate, m / len[c]);
  }
  PetscFunctionReturn(0);
}

double FlowSolver::convectiveRate(Vec state) const {
  const double h[3] = {grid_.h(0), grid_.h(1), grid_.h(2)};
  double rate;
  sys::petscCheck(velocityOverLength(state ? state : x_, h, &rate), "fvm::FlowSolver::convectiveRate");
  return rate;
}
double FlowSolver::convectiveRate() const { return convectiveRate(x_); }

PetscErrorCode FlowSolver::oseenRateOf(Vec state, double *rate) const {
  double len[3];
  PetscFunctionBeginUser;
  for (int c = 0; c < 3; ++c) len[c] = std::sqrt(grid_.spec().length[c] * grid_.h(c)) / M_PI;
  PetscCall(velocityOverLength(state, len, rate));
  PetscFunctionReturn(0);
}

double FlowSolver::oseenRate(Vec state) const {
  double rate;
  sys::petscCheck(oseenRateOf(state, &rate), "fvm::FlowSolver::oseenRate");
  return rate;
}

double FlowSolver::cflStep(double dtMax) const {
  const double rate = convectiveRate();
  return rate > 0 ? std::min(dtMax, set_.cfl / rate) : dtMax;
}

// Read straight from the AIJ arrays where A is AIJ: MatGetRow merges an MPIAIJ row's
// two blocks and copies it.
PetscErrorCode FlowSolver::velocityOffDiagonalRatio(double *ratio) const {
  struct Csr {
    Mat m = nullptr;
    const PetscInt *ia = nullptr, *ja = nullptr;
    const PetscScalar *aa = nullptr;
  } block[2];
  const PetscInt *garray = nullptr; // global column of each off-diagonal-block column
  PetscBool mpi, seq, done;
  PetscInt rstart, n, nr;
  const PetscInt *rows;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectBaseTypeCompare((PetscObject)A_, MATMPIAIJ, &mpi));
  PetscCall(PetscObjectBaseTypeCompare((PetscObject)A_, MATSEQAIJ, &seq));
  if (mpi) PetscCall(MatMPIAIJGetSeqAIJ(A_, &block[0].m, &block[1].m, &garray));
  else if (seq) block[0].m = A_;
  for (auto &b : block)
    if (b.m) {
      PetscCall(MatGetRowIJ(b.m, 0, PETSC_FALSE, PETSC_FALSE, &nr, &b.ia, &b.ja, &done));
      PetscCall(MatSeqAIJGetArrayRead(b.m, &b.aa));
    }
  PetscCall(MatGetOwnershipRange(A_, &rstart, nullptr));
  PetscCall(ISGetLocalSize(asm_.velocityRows(), &n));
  PetscCall(ISGetIndices(asm_.velocityRows(), &rows));
  double worst = 0;
  for (PetscInt r = 0; r < n; ++r) {
    double diag = 0, off = 0;
    auto add = [&](PetscInt col, PetscScalar v) {
      if (!isPressure(col)) (col == rows[r] ? diag : off) += std::fabs(v);
    };
    if (block[0].m) {
      const PetscInt lr = rows[r] - rstart; // the diagonal block's columns start at rstart too
      for (PetscInt e = block[0].ia[lr]; e < block[0].ia[lr + 1]; ++e) add(block[0].ja[e] + rstart, block[0].aa[e]);
      if (block[1].m)
        for (PetscInt e = block[1].ia[lr]; e < block[1].ia[lr + 1]; ++e) add(garray[block[1].ja[e]], block[1].aa[e]);
    } else {
      PetscInt nc;
      const PetscInt *cols;
      const PetscScalar *vals;
      PetscCall(MatGetRow(A_, rows[r], &nc, &cols, &vals));
      for (PetscInt e = 0; e < nc; ++e) add(cols[e], vals[e]);
      PetscCall(MatRestoreRow(A_, rows[r], &nc, &cols, &vals));
    }
    worst = std::max(worst, diag > 0 ? off / diag : 1e300);
  }
  PetscCall(ISRestoreIndices(asm_.velocityRows(), &rows));
  for (auto &b : block)
    if (b.m) {
      PetscCall(MatSeqAIJRestoreArrayRead(b.m, &b.aa));
      PetscCall(MatRestoreRowIJ(b.m, 0, PETSC_FALSE, PETSC_FALSE, &nr, &b.ia, &b.ja, &done));
    }
  *ratio = worst;
  PetscCallMPI(MPI_Allreduce(&worst, ratio, 1, MPI_DOUBLE, MPI_MAX, grid_.decomposition().comm()));
  PetscFunctionReturn(0);
}

// Where the exchange term dominates every velocity row, point Jacobi is a spectrally
// equivalent velocity preconditioner at a fraction of AMG's set-up and cycle cost;
// anywhere clear fluid or a wall layer makes the viscous part matter, AMG is needed.
// Chosen per solver, not written to the options database, so a second solver in the
// same process measures its own matrix.
PetscErrorCode FlowSolver::chooseVelocityPreconditioner() {
  PetscFunctionBeginUser;
  velocityRatio_ = -1;
  if (outerPc_ != PCFIELDSPLIT) { // -flow_pc_type acts on the whole saddle point
    velocityPc_ = "none";
    PetscFunctionReturn(0);
  }
  char type[64] = "";
  PetscBool userType = PETSC_FALSE;
  PetscCall(PetscOptionsGetString(nullptr, nullptr, "-velocity_pc_type", type, sizeof type, &userType));
  if (userType) velocityPc_ = type;
  else {
    PetscCall(velocityOffDiagonalRatio(&velocityRatio_));
    velocityPc_ = set_.jacobiDominance > 0 && velocityRatio_ < set_.jacobiDominance ? PCJACOBI : PCHYPRE;
  }
  PetscFunctionReturn(0);
}

// The field split's own application, written out (SchurUpperJacobi), applies when it
// would do exactly that: Brinkman Schur block, Schur upper factorisation, velocity block
// preonly + point Jacobi, and no other -velocity_ option for its sub-solver to read.
PetscErrorCode FlowSolver::directSchurApplies(bool *applies) const {
  std::string split, fact, vksp;
  PetscFunctionBeginUser;
  *applies = false;
  if (!set_.directSchur || !schur_ || velocityPc_ != PCJACOBI || outerPc_ != PCFIELDSPLIT) PetscFunctionReturn(0);
  PetscCall(optionString("-flow_pc_fieldsplit_type", "schur", &split)); // the defaults of setOuterDefaults
  PetscCall(optionString("-flow_pc_fieldsplit_schur_fact_type", "upper", &fact));
  PetscCall(optionString("-velocity_ksp_type", KSPPREONLY, &vksp));
  if (split != "schur" || fact != "upper" || vksp != KSPPREONLY) PetscFunctionReturn(0);
  bool other = false;
  PetscCall(unreadVelocityOption(&other)); // -velocity_pc_type and -velocity_ksp_type are read by now
  *applies = !other;
  PetscFunctionReturn(0);
}

bool FlowSolver::preconditionerCurrent(double dt) const {
  if (!kspReady_ || !A_ || dt != setupDt_) return false;
  return sys::objectState((PetscObject)A_) == setupMatrix_;
}

PetscErrorCode FlowSolver::setupKsp(double dt) {
  PetscFunctionBeginUser;
  if (preconditionerCurrent(dt)) PetscFunctionReturn(0); // nothing changed since the last set-up
  // Built for this dt and not used yet (prepare, then a steady solve from the Darcy start).
  const bool unused = kspReady_ && lastIts_ < 0 && dt == setupDt_;
  setupMatrix_ = sys::objectState((PetscObject)A_);
  setupDt_ = dt;
  PetscCall(KSPSetOperators(ksp_, A_, A_));
  // Keep the preconditioner across Picard iterations and time steps while it
  // still works (operators change little); rebuild when iterations grow.
  const bool reuse =
      kspReady_ && set_.reusePreconditioner && (unused || (lastIts_ >= 0 && lastIts_ <= 2 * itsAtRebuild_ + 5));
  PetscCall(KSPSetReusePreconditioner(ksp_, reuse ? PETSC_TRUE : PETSC_FALSE));
  if (reuse) PetscFunctionReturn(0);
  itsAtRebuild_ = -1;
  ++rebuilds_;
  if (!kspReady_) PetscCall(chooseVelocityPreconditioner());
  if (schur_ && outerPc_ == PCFIELDSPLIT) PetscCall(updateSchur(dt));
  if (!kspReady_) PetscCall(firstSetUp());
  PetscFunctionReturn(0);
}

PetscErrorCode FlowSolver::updateSchur(double dt) {
  const FlowEvents *ev;
  PetscFunctionBeginUser;
  PetscCall(flowEvents(&ev));
  PetscCall(PetscLogEventBegin(ev->schur, 0, 0, 0, 0));
  // PFMG for L only with the Jacobi velocity block (exchange-dominated flow), where it
  // pays (BrinkmanSchur::chooseInnerPreconditioner).
  if (!kspReady_) schur_->allowStructured(velocityPc_ == PCJACOBI);
  const bool conv = asm_.fluid().convection && asm_.fluid().density > 0;
  // The Oseen term of the state the operator was linearised about (the plug flow
  // when a steady solve starts from rest: x = 0 would drop it and leave the
  // preconditioner without convection, which costs iterations).
  double rate = linearisedRate_;
  if (rate < 0) PetscCall(oseenRateOf(x_, &rate));
  schur_->setConvectionRate(conv ? set_.schurConvectionWeight * rate : 0.0);
  schur_->update(medLocal_, dt);
  PetscCall(PetscLogEventEnd(ev->schur, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode FlowSolver::firstSetUp() {
  PC pc;
  bool direct = false;
  PetscFunctionBeginUser;
  PetscCall(KSPGetPC(ksp_, &pc));
  if (schur_) PetscCall(PCFieldSplitSetSchurPre(pc, PC_FIELDSPLIT_SCHUR_PRE_USER, schur_->operatorL()));
  PetscCall(directSchurApplies(&direct));
  if (direct) {
    shell_ = std::make_unique<SchurUpperJacobi>(A_, *schur_);
    PetscCall(shell_->attach(pc));
    PetscCall(KSPSetUp(ksp_));
  } else {
    PetscCall(KSPSetUp(ksp_));
    PetscCall(configureSubSolvers(pc));
  }
  kspReady_ = true;
  PetscFunctionReturn(0);
}

// The field split's two sub-solvers under the prefixes -velocity_ and -pressure_ (or
// -schur_ for the Brinkman block, whose inner solve has -pressure_), with the defaults
// in code and hypre's tuned settings for that one KSPSetFromOptions (HypreDefaults).
PetscErrorCode FlowSolver::configureSubSolvers(PC pc) {
  PetscBool isfs;
  PetscInt n;
  KSP *sub;
  PC vpc, spc;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCFIELDSPLIT, &isfs));
  if (!isfs) PetscFunctionReturn(0);
  PetscCall(PCFieldSplitGetSubKSP(pc, &n, &sub));
  if (n == 2) {
    PetscCall(KSPSetOptionsPrefix(sub[0], "velocity_"));
    PetscCall(KSPSetOptionsPrefix(sub[1], schur_ ? "schur_" : "pressure_"));
    PetscCall(KSPSetType(sub[0], KSPPREONLY));
    PetscCall(KSPGetPC(sub[0], &vpc));
    PetscCall(PCSetType(vpc, velocityPc_.c_str())); // -velocity_pc_type, if given, is applied next
    {
      const HypreDefaults defaults("-velocity_", velocityPc_);
      PetscCall(KSPSetFromOptions(sub[0]));
    }
    PetscCall(KSPGetPC(sub[1], &spc));
    if (schur_) {
      PetscCall(KSPSetFromOptions(sub[1]));
      PetscCall(KSPSetType(sub[1], KSPPREONLY));
      PetscCall(schur_->attach(spc));
    } else {
      std::string ppc;
      PetscCall(KSPSetType(sub[1], KSPPREONLY));
      PetscCall(PCSetType(spc, PCHYPRE));
      PetscCall(optionString("-pressure_pc_type", PCHYPRE, &ppc));
      const HypreDefaults defaults("-pressure_", ppc);
      PetscCall(KSPSetFromOptions(sub[1]));
    }
  }
  PetscCall(PetscFree(sub));
  PetscFunctionReturn(0);
}

} // namespace fvm
