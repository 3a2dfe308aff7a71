#pragma once
// Schur-complement preconditioner for the porous (Brinkman) saddle point,
// after Cahouet & Chabard: with A = beta' - div(n mu grad) (beta' = beta + rho n/dt),
//   S^-1 ~ -( mu/n I + L^-1 ),   L = -div( n^2/(beta' + eps) grad ).
// The first term is exact in the Stokes limit, the second in the Darcy limit;
// eps = mu/Lx^2 keeps L regular in clear fluid, where it contributes little.
// The continuity rows carry continuityScale s (FlowProblem.h), so the Schur complement
// is diag(s) S and the preconditioner applies S^-1 to r / s.
// L is a 7-point cell-centred operator on a dof=1 DMDA, so it can be solved by
// algebraic (hypre, gamg) or geometric multigrid: options prefix -pressure_.
#include "fvm/Medium.h"
#include "fvm/StaggeredAssembler.h"
#include <petscksp.h>
#include <string>

namespace fvm {

class BrinkmanSchur {
public:
  // pfmgContrast: the inner PC is hypre PFMG (structured multigrid) when no side is
  // periodic, L's largest ratio of two face coefficients of a cell is below this (0:
  // never) and allowStructured, else BoomerAMG; -pressure_pc_type, if given, wins.
  // Chosen at the first update.
  BrinkmanSchur(const mesh::Grid &grid, const FluidProperties &fluid, double pfmgContrast = 10);
  ~BrinkmanSchur();
  BrinkmanSchur(const BrinkmanSchur &) = delete;
  BrinkmanSchur &operator=(const BrinkmanSchur &) = delete;
  // Rebuild L and the Stokes diagonal from the medium (dt = 0: steady).
  void update(Vec mediumLocal, double dt);
  // Oseen rate |u| k of the current iterate (1/s, FlowSolver::oseenRate), 0 without convection.
  void setConvectionRate(double r) { convRate_ = r; }
  // Whether the automatic choice may take PFMG (before the first update; the caller
  // allows it where the velocity block is point Jacobi).
  void allowStructured(bool yes) { structuredAllowed_ = yes; }
  // Make pc (the Schur block's) of type brinkmanschur applying this (FlowPreconditioners.h).
  PetscErrorCode attach(PC pc);
  // z = S^-1 r for r, z on the pressure unknowns (one per cell).
  PetscErrorCode applyInverse(Vec r, Vec z);
  Mat operatorL() const { return L_; }
  // L (and the inner preconditioner set up on it) is the Darcy operator: last updated
  // steady and without the Oseen term (no convection, or a share below kOseenNegligible).
  bool holdsDarcyOperator() const { return L_ && builtRate_ == 0 && builtDt_ == 0; }
  // L's coefficient n_f^2 / (n_f^2 (r1 + r2)/2 + rho n_f/dt + rho n_f |u| k + eps) on the
  // face between cells of porosity n1, n2 and series resistance r = beta/n^2
  // (n_f = (n1 + n2)/2; dt = 0: steady): the face's superficial velocity per
  // pressure gradient in the Darcy limit.
  double mobility(double n1, double n2, double r1, double r2, double dt) const;
  // The inner PC type chosen at the first update ("" before it), and the coefficient
  // contrast measured for the choice.
  const std::string &innerPreconditioner() const { return innerPc_; }
  double coefficientContrast() const { return contrast_; }
  // At the last update: the Oseen reaction's largest share of one of L's face
  // coefficients (0 without convection), and whether L kept it (only at
  // kOseenNegligible and above).
  double oseenShare() const { return oseenShare_; }
  bool oseenKept() const { return builtRate_ > 0; }
  static constexpr double kOseenNegligible = 0.01;
  KSP inner() const { return inner_; }

private:
  PetscErrorCode create(); // vectors and the inner KSP
  void release();          // destroys every PETSc object
  PetscErrorCode buildHierarchy(PC pc);
  void chooseInnerPreconditioner(double contrast);
  PetscErrorCode createInner(); // L's storage and the inner solve for innerPc_
  bool anyPeriodic() const;
  const mesh::Grid &grid_;
  FluidProperties fluid_;
  DM dm1_ = nullptr, dmStar_ = nullptr; // dmStar_: dm1_'s star-stencil twin for the structured L
  Mat L_ = nullptr;
  Vec diag_ = nullptr, tmp_ = nullptr, scale_ = nullptr, unscaled_ = nullptr; // scale_: continuityScale per cell
  KSP inner_ = nullptr;
  double convRate_ = 0;
  double eps_; // mu / Lx^2: keeps L regular in clear fluid
  double builtRate_ = -1, builtDt_ = -1; // the Oseen rate L holds and dt, at the last update
  double oseenShare_ = 0;
  double measureOseenShare(const double *por, const double *res, double dt) const;
  double pfmgContrast_ = 10, contrast_ = -1;
  bool structuredAllowed_ = true;
  std::string innerPc_;
  bool filled_ = false; // L's storage exists (created at the first update)
};

} // namespace fvm
