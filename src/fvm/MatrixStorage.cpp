#include "fvm/MatrixStorage.h"
#include "sys/PetscError.h"

namespace fvm {

void MatrixStorage::reset(PetscInt nloc, PetscInt cstart, PetscInt cend, bool split, PetscInt reservePerRow) {
  nloc_ = nloc, cstart_ = cstart, cend_ = cend, split_ = split;
  rowStart_.assign(split ? 0 : nloc + 1, 0);
  for (int p = 0; p < 2; ++p) {
    i_[p].clear();
    j_[p].clear();
    a_[p].clear();
  }
  // The off-rank block is a few per cent of the values and grows as needed: each
  // reserve touches the 2 MiB huge page its block starts in.
  j_[0].reserve((size_t)nloc * reservePerRow);
  a_[0].reserve((size_t)nloc * reservePerRow);
  if (split)
    for (int p = 0; p < 2; ++p) i_[p].assign(nloc + 1, 0);
}

void MatrixStorage::append(PetscInt off, const std::vector<PetscInt> &cols, const std::vector<PetscScalar> &vals) {
  const PetscInt np = (PetscInt)cols.size();
  if (!split_) {
    rowStart_[off + 1] = rowStart_[off] + np;
    j_[0].insert(j_[0].end(), cols.begin(), cols.end());
    a_[0].insert(a_[0].end(), vals.begin(), vals.end());
    return;
  }
  for (PetscInt t = 0; t < np; ++t) {
    const bool diag = cols[t] >= cstart_ && cols[t] < cend_;
    j_[!diag].push_back(diag ? cols[t] - cstart_ : cols[t]);
    a_[!diag].push_back(vals[t]);
  }
  for (int p = 0; p < 2; ++p) i_[p][off + 1] = (PetscInt)j_[p].size();
}

Mat MatrixStorage::create(MPI_Comm comm) {
  Mat A = nullptr;
  if (!split_)
    sys::petscCheck(MatCreateSeqAIJWithArrays(comm, nloc_, nloc_, rowStart_.data(), j_[0].data(), a_[0].data(), &A),
                    "MatCreateSeqAIJWithArrays");
  else
    sys::petscCheck(MatCreateMPIAIJWithSplitArrays(comm, nloc_, nloc_, PETSC_DETERMINE, PETSC_DETERMINE, i_[0].data(),
                                                   j_[0].data(), a_[0].data(), i_[1].data(), j_[1].data(), a_[1].data(),
                                                   &A),
                    "MatCreateMPIAIJWithSplitArrays");
  sys::petscCheck(MatSetOption(A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
  return A;
}

PetscInt MatrixStorage::rowLength(PetscInt off) const {
  if (!split_) return rowStart_[off + 1] - rowStart_[off];
  return i_[0][off + 1] - i_[0][off] + i_[1][off + 1] - i_[1][off];
}

} // namespace fvm
