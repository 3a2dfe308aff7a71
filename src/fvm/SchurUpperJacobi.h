#pragma once
// Block upper-triangular preconditioner for the saddle point [A B^T; C 0] when the
// velocity block is point Jacobi:
//   y_p = S^-1 r_p   (the Brinkman Schur preconditioner),
//   y_u = D^-1 (r_u - B^T y_p)   (D: the velocity diagonal of the matrix).
// It is the operator PCFIELDSPLIT applies (Schur, upper factorisation, velocity block
// preonly + Jacobi) without extracting the sub-matrices (MatCreateSubMatrices and its
// copies at every preconditioner set-up). B^T y_p
// is the velocity part of the full matrix times [0; y_p], read straight from the
// pressure entries of the velocity rows (on several ranks with the ghost pressures
// gathered first) and fused with the Jacobi step: one pass instead of a MatMult and
// four vector sweeps.
#include "fvm/BrinkmanSchur.h"
#include <petscksp.h>
#include <vector>

namespace fvm {

class SchurUpperJacobi {
public:
  SchurUpperJacobi(Mat A, BrinkmanSchur &schur);
  ~SchurUpperJacobi();
  SchurUpperJacobi(const SchurUpperJacobi &) = delete;
  SchurUpperJacobi &operator=(const SchurUpperJacobi &) = delete;
  // Make pc (the outer KSP's) of type schurupperjacobi applying this (FlowPreconditioners.h).
  PetscErrorCode attach(PC pc);
  // The PC type's set-up (A's velocity diagonal and pressure entries) and application.
  PetscErrorCode setUp();
  PetscErrorCode apply(Vec r, Vec y);
  const BrinkmanSchur &schur() const { return schur_; }

private:
  void release(); // destroys the work vectors and the scatter
  PetscErrorCode findPressureEntries();
  PetscErrorCode applyVelocity(Vec r, Vec y); // y_u from r, y_p and A's pressure entries; y_p
  // Per block of A (0: owned columns, 1: off-rank columns), the pressure entries of local
  // row i at [start[i], start[i+1]): coef[] their values at set-up (B^T is part of the
  // Fixed operator, so Picard steps do not change it; the field split also keeps its
  // sub-matrices from set-up) and cell[] the pressure each multiplies (owned: local
  // cell; off-rank: slot in ghostP_). Packed, so an application reads 12 bytes per
  // entry instead of walking A's whole value array.
  struct Entries {
    std::vector<PetscInt> start, cell;
    std::vector<PetscScalar> coef;
  } entries_[2];
  Mat A_;
  BrinkmanSchur &schur_;
  Vec invDiag_ = nullptr;           // full saddle-point layout
  Vec rp_ = nullptr, yp_ = nullptr; // pressure unknowns (one per cell)
  Vec ghostP_ = nullptr;            // off-rank pressures the owned velocity rows read
  VecScatter toGhost_ = nullptr;
};

} // namespace fvm
