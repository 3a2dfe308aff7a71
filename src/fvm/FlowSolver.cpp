#include "fvm/FlowSolver.h"
#include "fvm/DarcyStart.h"
#include "fvm/FlowPreconditioners.h"
#include "fvm/SchurUpperJacobi.h"
#include "fvm/Slots.h"
#include "sys/PetscShims.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace fvm {
namespace {
struct Events {
  PetscLogEvent assemble, create, schur, darcy;
  Events() {
    PetscClassId id;
    PetscClassIdRegister("fibreperm flow", &id);
    PetscLogEventRegister("FlowAssemble", id, &assemble);
    PetscLogEventRegister("FlowCreateMatrix", id, &create);
    PetscLogEventRegister("FlowSchurUpdate", id, &schur);
    PetscLogEventRegister("FlowDarcyStart", id, &darcy);
  }
};
const Events &events() {
  static Events e; // registered once, after PetscInitialize
  return e;
}
// The value of a string option, or fallback if it is not set.
std::string optionString(const char *name, const char *fallback) {
  char v[64];
  std::snprintf(v, sizeof v, "%s", fallback);
  PetscOptionsGetString(nullptr, nullptr, name, v, sizeof v, nullptr);
  return v;
}
} // namespace

void OptionDefaults::set(const char *name, const char *value) {
  PetscBool has = PETSC_FALSE;
  PetscOptionsHasName(nullptr, nullptr, name, &has);
  if (has) return;
  PetscOptionsSetValue(nullptr, name, value);
  inserted_.push_back(name);
}

void OptionDefaults::clear() {
  for (const std::string &name : inserted_) PetscOptionsClearValue(nullptr, name.c_str());
  inserted_.clear();
}

// 3D-tuned BoomerAMG (HMIS coarsening, ext+i interpolation, aggressive first
// level): hypre's defaults are tuned for 2D and cost more per cycle in 3D. The
// pressure (Laplacian-like) block also gets Chebyshev smoothing, cheaper per cycle at
// the same iteration counts (docs/fluid.md, "Solver choices").
void OptionDefaults::setHypre(const std::string &prefix, const std::string &defaultType) {
  const char *kv[][2] = {{"strong_threshold", "0.5"}, {"coarsen_type", "HMIS"}, {"interp_type", "ext+i"},
                         {"P_max", "4"}, {"agg_nl", "1"}};
  char type[64];
  std::snprintf(type, sizeof type, "%s", defaultType.c_str());
  PetscOptionsGetString(nullptr, nullptr, (prefix + "pc_type").c_str(), type, sizeof type, nullptr);
  if (std::string(type) != "hypre") return; // never leave unused options behind
  for (auto &e : kv) set((prefix + "pc_hypre_boomeramg_" + e[0]).c_str(), e[1]);
  if (prefix == "-pressure_") set("-pressure_pc_hypre_boomeramg_relax_type_all", "Chebyshev");
}

FlowSolver::FlowSolver(const mesh::Grid &grid, const FluidProperties &fluid, const FlowBoundary &bc,
                       const SolverSettings &settings)
    : grid_(grid), asm_(grid, fluid, bc), set_(settings) {
  registerFlowPreconditioners();
  DMCreateGlobalVector(grid_.dm(), &x_);
  VecDuplicate(x_, &b_);
  VecDuplicate(x_, &r_);
  DMCreateLocalVector(grid_.dm(), &xLocal_); // oldLocal_: at the first time step
  VecSet(x_, 0.0);
  if (settings.brinkmanSchur) schur_ = std::make_unique<BrinkmanSchur>(grid, fluid, settings.pfmgContrast);
  configureKsp();
  if (settings.darcyStart)
    darcy_ = std::make_unique<DarcyStart>(grid, asm_, settings.pfmgContrast,
                                          std::max(settings.linearRtol, settings.picardRtol), settings.linearMaxIt);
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

void FlowSolver::configureKsp() {
  // With the default inner solves (preonly: one AMG cycle, Jacobi, one Schur
  // application) the preconditioner is a fixed linear operator, so right-preconditioned
  // GMRES suffices and stores half of FGMRES's vectors. An inner Krylov method makes it
  // vary: FGMRES.
  const bool variable = optionString("-velocity_ksp_type", "preonly") != "preonly" ||
                        optionString("-pressure_ksp_type", "preonly") != "preonly";
  // Defaults only for the methods that read them: a user's -flow_ksp_type bcgs or
  // -flow_pc_type lu must not leave them behind as unused options.
  defaults_.set("-flow_ksp_type", variable ? "fgmres" : "gmres");
  const std::string kspType = optionString("-flow_ksp_type", "gmres");
  if (kspType != "preonly") defaults_.set("-flow_ksp_pc_side", "right");
  if (kspType == "gmres" || kspType == "fgmres") defaults_.set("-flow_ksp_gmres_restart", "200");
  defaults_.set("-flow_pc_type", "fieldsplit");
  outerPc_ = optionString("-flow_pc_type", "fieldsplit");
  if (outerPc_ == "fieldsplit") {
    defaults_.set("-flow_pc_fieldsplit_type", "schur");
    defaults_.set("-flow_pc_fieldsplit_schur_fact_type", "upper");
    defaults_.set("-flow_pc_fieldsplit_schur_precondition", "selfp");
    defaults_.set("-velocity_ksp_type", "preonly"); // its PC is chosen at the first set-up
  }
  if (!schur_) { // with the Brinkman Schur PC, -pressure_ steers its inner solve (defaults set there)
    defaults_.set("-pressure_ksp_type", "preonly");
    defaults_.set("-pressure_pc_type", "hypre");
    defaults_.setHypre("-pressure_");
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
  // (-flow_ksp_diagonal_scale is refused by the app: the continuity rows' diagonal is 0.
  // The assembler relies on A and b coming back from a solve unchanged.)
  // Relative tolerances measure the reduction of the current residual, so a
  // Picard step that starts close to the answer does not over-solve.
  KSPConvergedDefaultSetUIRNorm(ksp_);
  // Picard and time steps start from the last state (a direct solve, preonly, needs none)
  PetscBool preonly;
  PetscObjectTypeCompare((PetscObject)ksp_, KSPPREONLY, &preonly);
  if (!preonly) KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE);
}

// max over c of |u_c| / len[c] (1/s)
double FlowSolver::velocityOverLength(Vec state, const double len[3]) const {
  double rate = 0;
  for (int c = 0; c < 3; ++c) {
    PetscReal m;
    VecStrideNorm(state, c, NORM_INFINITY, &m);
    rate = std::max(rate, m / len[c]);
  }
  return rate;
}

double FlowSolver::convectiveRate(Vec state) const {
  const double h[3] = {grid_.h(0), grid_.h(1), grid_.h(2)};
  return velocityOverLength(state ? state : x_, h);
}
double FlowSolver::convectiveRate() const { return convectiveRate(x_); }

double FlowSolver::oseenRate(Vec state) const {
  double len[3];
  for (int c = 0; c < 3; ++c) len[c] = std::sqrt(grid_.spec().length[c] * grid_.h(c)) / M_PI;
  return velocityOverLength(state, len);
}

double FlowSolver::cflStep(double dtMax) const {
  const double rate = convectiveRate();
  return rate > 0 ? std::min(dtMax, set_.cfl / rate) : dtMax;
}

// Read straight from the AIJ arrays where A is AIJ: MatGetRow merges an MPIAIJ row's
// two blocks and copies it.
double FlowSolver::velocityOffDiagonalRatio() const {
  struct Csr {
    Mat m = nullptr;
    const PetscInt *ia = nullptr, *ja = nullptr;
    const PetscScalar *aa = nullptr;
  } block[2];
  const PetscInt *garray = nullptr; // global column of each off-diagonal-block column
  PetscBool mpi, seq;
  PetscObjectBaseTypeCompare((PetscObject)A_, MATMPIAIJ, &mpi);
  PetscObjectBaseTypeCompare((PetscObject)A_, MATSEQAIJ, &seq);
  if (mpi) MatMPIAIJGetSeqAIJ(A_, &block[0].m, &block[1].m, &garray);
  else if (seq) block[0].m = A_;
  for (auto &b : block)
    if (b.m) {
      PetscInt n;
      PetscBool done;
      MatGetRowIJ(b.m, 0, PETSC_FALSE, PETSC_FALSE, &n, &b.ia, &b.ja, &done);
      MatSeqAIJGetArrayRead(b.m, &b.aa);
    }
  PetscInt rstart;
  MatGetOwnershipRange(A_, &rstart, nullptr);
  auto velocity = [](PetscInt col) { return !isPressure(col); };
  const PetscInt *rows;
  PetscInt n;
  ISGetLocalSize(asm_.velocityRows(), &n);
  ISGetIndices(asm_.velocityRows(), &rows);
  double worst = 0;
  for (PetscInt r = 0; r < n; ++r) {
    double diag = 0, off = 0;
    auto add = [&](PetscInt col, PetscScalar v) {
      if (velocity(col)) (col == rows[r] ? diag : off) += std::fabs(v);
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
      MatGetRow(A_, rows[r], &nc, &cols, &vals);
      for (PetscInt e = 0; e < nc; ++e) add(cols[e], vals[e]);
      MatRestoreRow(A_, rows[r], &nc, &cols, &vals);
    }
    worst = std::max(worst, diag > 0 ? off / diag : 1e300);
  }
  ISRestoreIndices(asm_.velocityRows(), &rows);
  for (auto &b : block)
    if (b.m) {
      PetscInt nr;
      PetscBool done;
      MatSeqAIJRestoreArrayRead(b.m, &b.aa);
      MatRestoreRowIJ(b.m, 0, PETSC_FALSE, PETSC_FALSE, &nr, &b.ia, &b.ja, &done);
    }
  double all = worst;
  MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE, MPI_MAX, grid_.decomposition().comm());
  return all;
}

// Where the exchange term dominates every velocity row, point Jacobi is a spectrally
// equivalent velocity
// preconditioner at a fraction of AMG's set-up and cycle cost; anywhere clear fluid
// or a wall layer makes the viscous part matter, AMG is needed.
// Chosen per solver, not written to the options database, so a second solver in the
// same process measures its own matrix.
void FlowSolver::chooseVelocityPreconditioner() {
  if (outerPc_ != "fieldsplit") { // -flow_pc_type acts on the whole saddle point
    velocityPc_ = "none";
    velocityRatio_ = -1;
    return;
  }
  char type[64] = "";
  PetscBool given = PETSC_FALSE;
  PetscOptionsGetString(nullptr, nullptr, "-velocity_pc_type", type, sizeof type, &given);
  if (given) {
    velocityPc_ = type;
    velocityRatio_ = -1;
  } else {
    velocityRatio_ = velocityOffDiagonalRatio();
    velocityPc_ = set_.jacobiDominance > 0 && velocityRatio_ < set_.jacobiDominance ? "jacobi" : "hypre";
  }
  defaults_.setHypre("-velocity_", velocityPc_);
}

// The field split's own application, written out (SchurUpperJacobi), applies when it
// would do exactly that: Brinkman Schur block, Schur upper factorisation, velocity block
// preonly + point Jacobi, and no other -velocity_ option for its sub-solver to read.
bool FlowSolver::directSchurApplies() const {
  if (!set_.directSchur || !schur_ || velocityPc_ != "jacobi") return false;
  if (outerPc_ != "fieldsplit" || optionString("-flow_pc_fieldsplit_type", "") != "schur" ||
      optionString("-flow_pc_fieldsplit_schur_fact_type", "") != "upper" ||
      optionString("-velocity_ksp_type", "") != "preonly")
    return false;
  char *all = nullptr;
  PetscOptionsGetAll(nullptr, &all);
  bool other = false;
  for (const char *p = all; (p = std::strstr(p, "-velocity_")); p += 10)
    if (std::strncmp(p, "-velocity_pc_type", 17) && std::strncmp(p, "-velocity_ksp_type", 18)) other = true;
  PetscFree(all);
  return !other;
}

bool FlowSolver::preconditionerCurrent(double dt) const {
  if (!kspReady_ || !A_ || dt != setupDt_) return false;
  return sys::objectState((PetscObject)A_) == setupMatrix_;
}

void FlowSolver::setupKsp(double dt) {
  if (preconditionerCurrent(dt)) return; // nothing changed since the last set-up
  const PetscObjectState as = sys::objectState((PetscObject)A_);
  // Built for this dt and not used yet (prepare, then a steady solve from the Darcy start).
  const bool unused = kspReady_ && lastIts_ < 0 && dt == setupDt_;
  setupMatrix_ = as;
  setupDt_ = dt;
  KSPSetOperators(ksp_, A_, A_);
  // Keep the preconditioner across Picard iterations and time steps while it
  // still works (operators change little); rebuild when iterations grow.
  const bool reuse =
      kspReady_ && set_.reusePreconditioner && (unused || (lastIts_ >= 0 && lastIts_ <= 2 * itsAtRebuild_ + 5));
  KSPSetReusePreconditioner(ksp_, reuse ? PETSC_TRUE : PETSC_FALSE);
  if (reuse) return;
  itsAtRebuild_ = -1;
  ++rebuilds_;
  if (!kspReady_) chooseVelocityPreconditioner();
  if (schur_ && outerPc_ == "fieldsplit") {
    PetscLogEventBegin(events().schur, 0, 0, 0, 0);
    // PFMG for L only with the Jacobi velocity block (exchange-dominated flow), where it
    // pays (BrinkmanSchur::chooseInnerPreconditioner).
    if (!kspReady_) schur_->allowStructured(velocityPc_ == "jacobi");
    const bool conv = asm_.fluid().convection && asm_.fluid().density > 0;
    // The Oseen term of the state the operator was linearised about (the plug flow
    // when a steady solve starts from rest: x = 0 would drop it and leave the
    // preconditioner without convection, which costs iterations).
    const double rate = linearisedRate_ >= 0 ? linearisedRate_ : oseenRate(x_);
    schur_->setConvectionRate(conv ? set_.schurConvectionWeight * rate : 0.0);
    schur_->update(medLocal_, dt);
    PetscLogEventEnd(events().schur, 0, 0, 0, 0);
  }
  if (kspReady_) return;
  PC pc;
  KSPGetPC(ksp_, &pc);
  if (schur_) PCFieldSplitSetSchurPre(pc, PC_FIELDSPLIT_SCHUR_PRE_USER, schur_->operatorL());
  if (directSchurApplies()) {
    shell_ = std::make_unique<SchurUpperJacobi>(A_, *schur_);
    shell_->attach(pc);
    KSPSetUp(ksp_);
    kspReady_ = true;
    defaults_.clear(); // every solver object has read its options
    return;
  }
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
      PC vpc;
      KSPGetPC(sub[0], &vpc);
      PCSetType(vpc, velocityPc_.c_str()); // -velocity_pc_type, if given, is applied next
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
  defaults_.clear(); // every solver object has read its options
}

FlowSolver::Stamp FlowSolver::stampOf(Vec v) {
  Stamp st;
  PetscObjectGetId((PetscObject)v, &st.id);
  st.state = sys::objectState((PetscObject)v);
  return st;
}

void FlowSolver::assemble(Medium &medium, double dt) {
  const Stamp ms = stampOf(medium.global()), xs = stampOf(x_);
  if (dt == 0 && ms == assembledMedium_ && xs == assembledState_) return; // A and b are still those of this state
  medLocal_ = medium.ghosted();
  DMGlobalToLocal(grid_.dm(), x_, INSERT_VALUES, xLocal_);
  Vec iterate = xLocal_;
  PetscReal xmax = 1;
  if (dt == 0 && asm_.fluid().convection && asm_.fluid().density > 0) VecNorm(x_, NORM_INFINITY, &xmax);
  Vec plug = nullptr, plugLocal = nullptr;
  if (xmax == 0) { // a steady solve from rest; the plug flow lives in the DM's pool only while needed
    DMGetGlobalVector(grid_.dm(), &plug);
    DMGetLocalVector(grid_.dm(), &plugLocal);
    plugFlow(plug, plugLocal);
    iterate = plugLocal;
  }
  linearisedRate_ = plug ? oseenRate(plug) : -1;
  AssemblyState st{medLocal_, iterate, dt > 0 ? oldLocal_ : nullptr, dt};
  // The first call creates A_ from the pattern it records (its own log event); later
  // ones re-emit the Fixed part (all but convection and the old level) only when
  // the medium or dt changed.
  const PetscLogEvent ev = A_ ? events().assemble : events().create;
  PetscLogEventBegin(ev, 0, 0, 0, 0);
  asm_.assemble(A_, b_, st, !(ms == fixedMedium_) || dt != fixedDt_);
  PetscLogEventEnd(ev, 0, 0, 0, 0);
  if (plug) {
    DMRestoreLocalVector(grid_.dm(), &plugLocal);
    DMRestoreGlobalVector(grid_.dm(), &plug);
  }
  fixedMedium_ = ms;
  fixedDt_ = dt;
  assembledMedium_ = dt == 0 ? ms : Stamp{};
  assembledState_ = dt == 0 ? xs : Stamp{};
}

// Linearising convection about rest drops the momentum the inlet brings in, and the
// first Picard step then only reaches the Stokes solution. Linearising about the
// inlet's plug flow, u = U_inlet(y, z) / n_face,
// keeps it; the solve itself still starts from rest.
void FlowSolver::plugFlow(Vec plug, Vec plugLocal) const {
  PetscScalar ****u;
  const PetscScalar ****m;
  DM mdm;
  VecGetDM(medLocal_, &mdm);
  DMDAVecGetArrayDOF(grid_.dm(), plug, &u);
  DMDAVecGetArrayDOFRead(mdm, medLocal_, &m);
  const mesh::Int3 s = grid_.ownedStart(), c = grid_.ownedCount();
  const PetscInt nx = grid_.cells()[0];
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) {
        const double nf = i + 1 < nx ? 0.5 * (m[k][j][i][kN] + m[k][j][i + 1][kN]) : m[k][j][i][kN];
        u[k][j][i][0] = asm_.inletVelocity(j, k, nf);
        u[k][j][i][1] = u[k][j][i][2] = u[k][j][i][3] = 0;
      }
  DMDAVecRestoreArrayDOFRead(mdm, medLocal_, &m);
  DMDAVecRestoreArrayDOF(grid_.dm(), plug, &u);
  DMGlobalToLocal(grid_.dm(), plug, INSERT_VALUES, plugLocal);
}

void FlowSolver::prepare(Medium &medium) {
  if (update_) update_(x_, medium);
  assemble(medium, 0.0);
  setupKsp(0.0);
}

// A PETSc error inside the solve (its message is printed above) ends the solve with a
// reason instead of being taken for a converged or diverged iteration.
bool FlowSolver::linearSolve(SolveReport &rep) {
  const PetscErrorCode ierr = KSPSolve(ksp_, b_, x_);
  if (ierr) rep.reason = "flow: the linear solve stopped with PETSc error " + std::to_string((int)ierr) +
                         " (message above)";
  return ierr == 0;
}

SolveReport FlowSolver::solveSteady(Medium &medium) { return solve(medium, 0.0); }
SolveReport FlowSolver::step(Medium &medium, double dt) { return solve(medium, dt); }

SolveReport FlowSolver::solve(Medium &medium, double dt) {
  SolveReport rep;
  if (dt > 0) {
    if (!oldLocal_) DMCreateLocalVector(grid_.dm(), &oldLocal_);
    DMGlobalToLocal(grid_.dm(), x_, INSERT_VALUES, oldLocal_);
  }
  const bool linear = !(asm_.fluid().convection && asm_.fluid().density > 0) && !update_;
  if (dt == 0 && set_.darcyStart) {
    PetscReal xmax;
    VecNorm(x_, NORM_INFINITY, &xmax);
    if (xmax == 0) { // from rest: start from the medium's Darcy state instead
      const bool prepared = A_ && stampOf(x_) == assembledState_;
      PetscLogEventBegin(events().darcy, 0, 0, 0, 0);
      // The Schur block prepare() set up may hold the Darcy operator already (no
      // convection, or an Oseen term too small to keep), if built on this medium's assembly.
      const bool current = preconditionerCurrent(0.0) && stampOf(medium.global()) == assembledMedium_;
      const DarcyStart::Result d = darcy_->compute(medium.ghosted(), x_, current ? schur_.get() : nullptr);
      PetscLogEventEnd(events().darcy, 0, 0, 0, 0);
      rep.darcyStartIterations = d.converged ? d.iterations : -1; // not converged: still at rest
      rep.darcyStartFailed = !d.converged;
      // The first solve keeps the assembly prepare() made at rest (convection linearised
      // about the inlet's plug flow) and its preconditioner, with the Darcy state as its
      // initial guess: linearising about that instead would cost an assembly for a step
      // the Picard iteration corrects anyway.
      if (prepared && d.converged) assembledState_ = stampOf(x_);
    }
  }
  double prevRes = -1;
  for (int it = 0;; ++it) {
    if (update_) update_(x_, medium);
    assemble(medium, dt);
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
      // conservation (div n U = q) holds to the linear tolerance, not the Picard one:
      // ||r|| <= linear_rtol ||b|| (relative to the polish's own first residual the
      // target would lie below round-off). The weighted continuity rows make ||b|| a
      // fair scale for the mass defect too.
      KSPSetTolerances(ksp_, set_.linearRtol, set_.linearRtol * bnorm, PETSC_DEFAULT, set_.linearMaxIt);
      if (!linearSolve(rep)) return rep;
      PetscInt its;
      KSPGetIterationNumber(ksp_, &its);
      rep.linearIterations += (int)its;
      KSPConvergedReason polish;
      KSPGetConvergedReason(ksp_, &polish);
      if (polish < 0) { // div(n U) = q would not hold to -flow_linear_rtol: no converged summary
        rep.reason = std::string("flow: the final tight linear solve (-flow_linear_rtol) failed: ") +
                     KSPConvergedReasons[polish] + " after " + std::to_string(its) +
                     " iterations (raise -flow_linear_max_it)";
        return rep;
      }
      rep.converged = true;
      return rep;
    }
    if (it >= set_.picardMaxIt) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "flow: the Picard iteration did not reach -flow_picard_rtol %g in -flow_picard_max_it %d "
                    "iterations (residual %.3g)",
                    set_.picardRtol, set_.picardMaxIt, res);
      rep.reason = buf;
      return rep;
    }
    setupKsp(dt);
    // Inexact Picard: each linear solve only needs to beat the nonlinear target, by a
    // margin that grows as the iteration slows. Solve errors e accumulate in a fixed-point
    // iteration of contraction kappa to about e/(1-kappa), so e <= (1-kappa) target/2,
    // kappa from the last two residuals (the permeability scene at Re 100 contracts by
    // 0.96 per step and stalled at 2e-6 against a 1e-6 target with e = target/10).
    const double kappa = prevRes > 0 ? std::min(0.99, res / prevRes) : 0.0;
    prevRes = res;
    if (!linear)
      KSPSetTolerances(ksp_, std::max(set_.linearRtol, set_.picardLinearRtol),
                       std::min(0.1, 0.5 * (1 - kappa)) * set_.picardRtol * bnorm, PETSC_DEFAULT, set_.linearMaxIt);
    else if (dt == 0) // a linear steady solve ends at ||r|| <= rtol ||b||, also from a start close to it
      KSPSetTolerances(ksp_, set_.linearRtol, set_.linearRtol * bnorm, PETSC_DEFAULT, set_.linearMaxIt);
    if (!linearSolve(rep)) return rep;
    KSPConvergedReason reason;
    KSPGetConvergedReason(ksp_, &reason);
    PetscInt its;
    KSPGetIterationNumber(ksp_, &its);
    rep.lastLinearIterations = (int)its;
    lastIts_ = (int)its;
    if (itsAtRebuild_ < 0) itsAtRebuild_ = (int)its;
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
