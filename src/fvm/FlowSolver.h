#pragma once
// Solves the staggered volume-averaged Navier-Stokes system, steady (Picard on
// convection and any velocity-dependent exchange, no time marching) or one
// implicit time step at a time. Linear systems: right-preconditioned GMRES (FGMRES
// if an inner solve is a Krylov method) on the saddle point,
// preconditioned by a Schur-complement field split: velocity block point Jacobi
// where every row is exchange-dominated, else hypre BoomerAMG; Schur block the
// Brinkman (Cahouet-Chabard) operator with one hypre cycle by default.
//
// Options prefixes: -flow_ (outer KSP), -velocity_ (velocity block), -pressure_
// (Schur complement block), e.g. -pressure_ksp_monitor, -flow_ksp_rtol. The Schur
// block and the direct block preconditioner are the PC types brinkmanschur and
// schurupperjacobi (FlowPreconditioners.h). Solver defaults are set in code before
// each SetFromOptions, so a user's option overrides them.
//
// The saddle-point solver (KSP, preconditioner choices and set-up) is FlowSolver.cpp;
// the Picard driver, the assembly it calls and the steady and time-step solves are
// FlowPicard.cpp. PETSc errors become sys::PetscFailure at the public functions.
#include "fvm/BrinkmanSchur.h"
#include "fvm/Medium.h"
#include "fvm/StaggeredAssembler.h"
#include <functional>
#include <memory>
#include <string>
#include <petscksp.h>

namespace fvm {

struct SolverSettings {
  double linearRtol = 1e-8;   // outer KSP relative tolerance
  int linearMaxIt = 500;      // outer KSP iteration cap
  double picardRtol = 1e-8;   // nonlinear residual target (relative to the right-hand side)
  int picardMaxIt = 50;       // Picard iteration cap
  double picardLinearRtol = 1e-3; // inexact Picard: reduction asked of each linear solve
  double cfl = 0.5;           // transient: time step = cfl * min(h/|u|)
  bool brinkmanSchur = true;  // Cahouet-Chabard Schur preconditioner (false: PETSc's selfp)
  double schurConvectionWeight = 1.0; // Oseen term rho n |u|/h added to beta' in the Schur preconditioner
  bool reusePreconditioner = true; // keep it across Picard iterations / steps while iterations stay low
  // Velocity block: point Jacobi instead of AMG when every velocity row's off-diagonal
  // sum is below this fraction of its diagonal (Darcy-dominated everywhere); 0: always AMG.
  // -velocity_pc_type, if given, wins.
  double jacobiDominance = 0.5;
  // Brinkman Schur block: hypre PFMG (structured multigrid) instead of BoomerAMG for its
  // inner solve where the velocity block is point Jacobi, no side is periodic and the
  // coefficient contrast of L is below this (BrinkmanSchur); 0: always BoomerAMG.
  // -pressure_pc_type, if given, wins.
  double pfmgContrast = 10;
  // With a point-Jacobi velocity block, apply the Schur upper factorisation directly
  // (SchurUpperJacobi: no sub-matrices) instead of through PCFIELDSPLIT.
  bool directSchur = true;
  // A steady solve from rest starts from the medium's Darcy state (DarcyStart) instead of
  // from rest.
  bool darcyStart = true;
};

struct SolveReport {
  bool converged = false;
  int picardIterations = 0;
  int linearIterations = 0;    // summed over Picard iterations
  int lastLinearIterations = 0;
  double residual = 0;         // final relative nonlinear residual
  int darcyStartIterations = -1; // pressure-solve iterations of the Darcy start; -1: none
  bool darcyStartFailed = false;  // its pressure solve did not converge: the solve started from rest
  std::string reason;          // why it stopped if not converged
};

class FlowSolver {
public:
  FlowSolver(const mesh::Grid &grid, const FluidProperties &fluid, const FlowBoundary &bc,
             const SolverSettings &settings);
  ~FlowSolver();
  FlowSolver(const FlowSolver &) = delete;
  FlowSolver &operator=(const FlowSolver &) = delete;

  // Called before each Picard iteration with the current state, so a
  // velocity-dependent exchange (drag closures) can update the medium.
  using MediumUpdate = std::function<void(Vec state, Medium &medium)>;
  void setMediumUpdate(MediumUpdate fn) { update_ = std::move(fn); }
  // Optional per-Picard-iteration monitor (iteration, residual, linear its).
  using Monitor = std::function<void(int, double, int)>;
  void setMonitor(Monitor fn) { monitor_ = std::move(fn); }

  // Assemble once and set up the solvers, so every solver option is read
  // (and a misspelt one caught) before the real work starts.
  void prepare(Medium &medium);
  SolveReport solveSteady(Medium &medium);
  // One backward-Euler step of size dt from the current state.
  SolveReport step(Medium &medium, double dt);
  // Largest stable/accurate step for the current state: cfl * min h/|u|, capped by dtMax.
  double cflStep(double dtMax) const;
  // max over faces of |u|/h (1/s).
  double convectiveRate() const;
  double convectiveRate(Vec state) const;
  // The Oseen rate the Brinkman Schur block adds as a reaction (1/s): max over c of
  // |u_c| pi / sqrt(L_c h_c). The convection symbol rho |u| |k| lies between the
  // lowest (pi/L) and highest (pi/h) resolved wavenumbers; a reaction matches it at
  // their geometric mean, which balances both ends of the spectrum (|u|/h alone
  // over-weights it by sqrt(N)/pi).
  double oseenRate(Vec state) const;

  Vec state() const { return x_; } // [u v w p] on the staggered DMDA
  const mesh::Grid &grid() const { return grid_; }
  const StaggeredAssembler &assembler() const { return asm_; }
  KSP ksp() const { return ksp_; }
  int preconditionerBuilds() const { return rebuilds_; }
  // The velocity block's PC type chosen at set-up ("none" when -flow_pc_type is not
  // the field split), and the off-diagonal ratio measured for the choice (-1 if
  // -velocity_pc_type was given or there is no velocity block).
  const std::string &velocityPreconditioner() const { return velocityPc_; }
  double velocityOffDiagonal() const { return velocityRatio_; }
  // True when the block preconditioner is applied directly (SchurUpperJacobi).
  bool directSchur() const { return shell_ != nullptr; }
  // The Brinkman Schur block's inner solver (null with -flow_schur selfp).
  const BrinkmanSchur *brinkmanSchur() const { return schur_.get(); }

private:
  // Saddle-point solver (FlowSolver.cpp).
  PetscErrorCode create(); // vectors, the outer KSP, the Darcy start
  PetscErrorCode configureKsp();
  PetscErrorCode setOuterDefaults(); // the outer KSP's defaults, in code; the user's options win
  PetscErrorCode setupKsp(double dt);
  PetscErrorCode updateSchur(double dt); // the Brinkman Schur block at a preconditioner rebuild
  PetscErrorCode firstSetUp();           // the PCs and sub-solvers, at the first set-up
  PetscErrorCode configureSubSolvers(PC pc);
  // The preconditioner was set up on A as it is now, for this dt.
  bool preconditionerCurrent(double dt) const;
  // max over owned velocity rows of sum_j!=i |a_ij| / |a_ii| (collective).
  PetscErrorCode velocityOffDiagonalRatio(double *ratio) const;
  PetscErrorCode chooseVelocityPreconditioner();
  PetscErrorCode directSchurApplies(bool *applies) const;
  PetscErrorCode velocityOverLength(Vec state, const double len[3], double *rate) const; // max_c |u_c| / len[c]
  PetscErrorCode oseenRateOf(Vec state, double *rate) const;
  // Picard driver (FlowPicard.cpp).
  PetscErrorCode solve(Medium &medium, double dt, SolveReport &rep);
  PetscErrorCode startFromDarcy(Medium &medium, SolveReport &rep); // a steady solve from rest
  PetscErrorCode residual(double *res, PetscReal *bnorm);          // ||b - A x|| / ||b|| at the assembly
  PetscErrorCode polish(PetscReal bnorm, SolveReport &rep);        // the converged steady solve's last solve
  PetscErrorCode picardStep(int it, double dt, bool linear, PetscReal bnorm, double kappa, SolveReport &rep);
  PetscErrorCode linearSolve(SolveReport &rep, bool *ok); // KSPSolve(b_ -> x_); *ok false (and rep.reason) on its error
  // Assemble A and b at the current state unless neither the medium nor the iterate
  // changed since the last steady assembly (PETSc object states tell).
  PetscErrorCode assemble(Medium &medium, double dt);
  // The inlet's plug flow (u = U_inlet / n on every x-face) into plug and, ghosted,
  // plugLocal: the state a steady solve from rest linearises convection about.
  PetscErrorCode plugFlow(Vec plug, Vec plugLocal) const;
  const mesh::Grid &grid_;
  StaggeredAssembler asm_;
  SolverSettings set_;
  Mat A_ = nullptr;
  Vec x_ = nullptr, b_ = nullptr, r_ = nullptr;
  Vec xLocal_ = nullptr, oldLocal_ = nullptr;
  Vec medLocal_ = nullptr; // the medium's ghosted copy at the last assembly (Medium::ghosted; not ours)
  // Oseen rate (oseenRate) of what the last assembly linearised about:
  // the plug flow's, or -1 for x_ itself (evaluated when needed).
  double linearisedRate_ = -1;
  KSP ksp_ = nullptr;
  std::unique_ptr<BrinkmanSchur> schur_;
  std::unique_ptr<class SchurUpperJacobi> shell_;
  std::unique_ptr<class DarcyStart> darcy_; // with -flow_start darcy
  bool kspReady_ = false;
  int lastIts_ = -1, itsAtRebuild_ = -1, rebuilds_ = 0;
  std::string outerPc_; // -flow_pc_type (fieldsplit by default)
  std::string velocityPc_;
  double velocityRatio_ = -1;
  PetscObjectState setupMatrix_ = -1; // A's state at the last preconditioner set-up
  double setupDt_ = -1;
  // Which object in which state: a Vec that changed, or another Vec, shows.
  struct Stamp {
    PetscObjectId id = 0;
    PetscObjectState state = -1;
    bool operator==(const Stamp &o) const { return id == o.id && state == o.state; }
  };
  static PetscErrorCode stampOf(Vec v, Stamp *st);
  Stamp assembledMedium_, assembledState_; // at the last steady assembly
  Stamp fixedMedium_;                      // medium and dt of the assembler's stored Fixed part
  double fixedDt_ = -1;
  MediumUpdate update_;
  Monitor monitor_;
};

} // namespace fvm
