#pragma once
// The fluid matrix's own arrays, filled row by row in owned order at the first
// assembly and handed to PETSc without a copy: one rank, a CSR matrix
// (MatCreateSeqAIJWithArrays); several, the diagonal block with local columns and the
// rest with global ones (MatCreateMPIAIJWithSplitArrays). The arrays must outlive the
// matrix; later assemblies write rows whole in the recorded column order.
#include "sys/LargePages.h"
#include <petscmat.h>
#include <vector>

namespace fvm {

class MatrixStorage {
public:
  // Before the first row: nloc owned rows, owned columns [cstart, cend), split on
  // several ranks. The diagonal block is reserved for `reservePerRow` columns a row, so
  // it grows without copies.
  void reset(PetscInt nloc, PetscInt cstart, PetscInt cend, bool split, PetscInt reservePerRow);
  // Row off (the next owned row): its sorted, distinct global columns and their values.
  void append(PetscInt off, const std::vector<PetscInt> &cols, const std::vector<PetscScalar> &vals);
  // The matrix on these arrays.
  Mat create(MPI_Comm comm);
  // How many values row off stores.
  PetscInt rowLength(PetscInt off) const;

private:
  PetscInt nloc_ = 0, cstart_ = 0, cend_ = 0;
  bool split_ = false;
  // One rank: row r is [rowStart_[r], rowStart_[r+1]) of j_[0], a_[0]; several: the
  // blocks' row starts i_[0] (diagonal) and i_[1] (the rest).
  sys::LargePageVector<PetscInt> rowStart_, i_[2], j_[2];
  sys::LargePageVector<PetscScalar> a_[2];
};

} // namespace fvm
