#include "couple/GhostDeposit.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace couple {

GhostDeposit::GhostDeposit(const mesh::Grid &grid, PetscInt dof, PetscInt stencilWidth) : dof_(dof) {
  dm_ = grid.createCompatible(dof, std::max<PetscInt>(1, stencilWidth));
  DMDAStencilType st;
  PetscInt sw;
  sys::petscCheck(DMDAGetInfo(dm_, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &sw, nullptr,
                              nullptr, nullptr, &st),
                  "DMDAGetInfo");
  if (st != DMDA_STENCIL_BOX || sw < 1) throw std::logic_error("deposition needs a BOX stencil of width >= 1");
  sys::petscCheck(DMCreateLocalVector(dm_, &local_), "DMCreateLocalVector");
  sys::petscCheck(DMCreateGlobalVector(dm_, &global_), "DMCreateGlobalVector");
  PetscInt m[3];
  sys::petscCheck(DMDAGetGhostCorners(dm_, &gs_[0], &gs_[1], &gs_[2], &m[0], &m[1], &m[2]), "DMDAGetGhostCorners");
  for (int d = 0; d < 3; ++d) ge_[d] = gs_[d] + m[d];
}

GhostDeposit::~GhostDeposit() {
  if (a_) DMDAVecRestoreArrayDOF(dm_, local_, &a_);
  VecDestroy(&local_);
  VecDestroy(&global_);
  DMDestroy(&dm_);
}

void GhostDeposit::begin() {
  sys::petscCheck(VecSet(local_, 0.0), "VecSet");
  outside_ = 0;
  scratch_.assign(dof_, 0.0);
  sys::petscCheck(DMDAVecGetArrayDOF(dm_, local_, &a_), "DMDAVecGetArrayDOF");
}

PetscScalar *GhostDeposit::at(PetscInt i, PetscInt j, PetscInt k) {
  const PetscInt c[3] = {i, j, k};
  for (int d = 0; d < 3; ++d)
    if (c[d] < gs_[d] || c[d] >= ge_[d]) {
      ++outside_;
      return scratch_.data();
    }
  return a_[k][j][i];
}

void GhostDeposit::finish() {
  sys::petscCheck(DMDAVecRestoreArrayDOF(dm_, local_, &a_), "DMDAVecRestoreArrayDOF");
  a_ = nullptr;
  sys::petscCheck(VecSet(global_, 0.0), "VecSet");
  sys::petscCheck(DMLocalToGlobal(dm_, local_, ADD_VALUES, global_), "DMLocalToGlobal");
  long total = 0;
  sys::petscCheck(MPI_Allreduce(&outside_, &total, 1, MPI_LONG, MPI_SUM, PetscObjectComm((PetscObject)dm_)),
                  "MPI_Allreduce");
  if (total) {
    std::ostringstream s;
    s << total << " particle-cell contribution(s) fell outside the owning rank's ghost layer: particles must be "
      << "on their owner rank (migrate before coupling) and reach no further than the ghost layer";
    throw std::runtime_error(s.str());
  }
}

} // namespace couple
