#pragma once
// Block upper-triangular preconditioner for the saddle point [A B^T; C 0] when the
// velocity block is point Jacobi:
//   y_p = S^-1 r_p   (the Brinkman Schur preconditioner),
//   y_u = D^-1 (r_u - B^T y_p)   (D: the velocity diagonal of the matrix).
// It is the operator PCFIELDSPLIT applies (Schur, upper factorisation, velocity block
// preonly + Jacobi) without extracting the sub-matrices (bench C: 0.2 s of
// MatCreateSubMatrices and about 110 MB of copies per preconditioner set-up). B^T y_p
// is the velocity part of the full matrix times [0; y_p]: on one rank read straight
// from the pressure entries of the velocity rows, fused with the Jacobi step (one pass
// instead of a MatMult and four vector sweeps); on several, a MatMult.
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
  // Turn pc (the outer KSP's) into this preconditioner.
  void attach(PC pc);

private:
  static PetscErrorCode setUp(PC pc);
  static PetscErrorCode apply(PC pc, Vec r, Vec y);
  PetscErrorCode applyVelocityFused(Vec r, Vec y); // one rank: y_u from r, y_p, A's pressure entries
  // One rank: for velocity row i, its pressure entries are pEntry_[pStart_[i] .. pStart_[i+1])
  // (offsets into A's value array), in column order.
  bool seq_ = false;
  std::vector<PetscInt> pStart_, pEntry_, pCell_;
  Mat A_;
  BrinkmanSchur &schur_;
  Vec invDiag_ = nullptr, t_ = nullptr; // full saddle-point layout
  Vec rp_ = nullptr, yp_ = nullptr;                   // pressure unknowns (one per cell)
};

} // namespace fvm
