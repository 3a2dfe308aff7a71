#pragma once
// Block upper-triangular preconditioner for the saddle point [A B^T; C 0] when the
// velocity block is point Jacobi:
//   y_p = S^-1 r_p   (the Brinkman Schur preconditioner),
//   y_u = D^-1 (r_u - B^T y_p)   (D: the velocity diagonal of the matrix).
// It is the operator PCFIELDSPLIT applies (Schur, upper factorisation, velocity block
// preonly + Jacobi) without extracting the sub-matrices: B^T y_p is the velocity part
// of the full matrix times [0; y_p] (bench C: 0.2 s of MatCreateSubMatrices and about
// 110 MB of copies per preconditioner set-up, for one extra MatMult per application).
#include "fvm/BrinkmanSchur.h"
#include <petscksp.h>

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
  Mat A_;
  BrinkmanSchur &schur_;
  Vec invDiag_ = nullptr, t_ = nullptr; // full saddle-point layout
  Vec rp_ = nullptr, yp_ = nullptr;                   // pressure unknowns (one per cell)
};

} // namespace fvm
