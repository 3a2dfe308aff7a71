#include "fvm/Medium.h"
#include "sys/PetscShims.h"
#include "sys/PetscError.h"

namespace fvm {

Medium::Medium(const mesh::Grid &grid) : grid_(grid) {
  dm_ = grid.createCompatible(kMediumDof);
  sys::petscCheck(DMCreateGlobalVector(dm_, &global_), "DMCreateGlobalVector");
  setClearFluid();
}

Medium::~Medium() {
  VecDestroy(&ghosted_);
  VecDestroy(&global_);
  DMDestroy(&dm_);
}

void Medium::setClearFluid() {
  forEachCell([](double, double, double, PetscScalar *v) {
    for (int c = 0; c < kMediumDof; ++c) v[c] = 0.0;
    v[kN] = 1.0;
    v[kNOld] = 1.0;
  });
}

Vec Medium::ghosted() const {
  const PetscObjectState st = sys::objectState((PetscObject)global_);
  // A Vec's state is per process (a write on one rank bumps only its own), and the
  // refresh is collective: every rank refreshes if any one's part changed.
  int mine = !ghosted_ || st != ghostedFrom_ ? 1 : 0, any = mine;
  sys::petscCheck(MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, PetscObjectComm((PetscObject)global_)),
                  "MPI_Allreduce");
  if (!any) return ghosted_;
  if (!ghosted_) sys::petscCheck(DMCreateLocalVector(dm_, &ghosted_), "DMCreateLocalVector");
  sys::petscCheck(DMGlobalToLocal(dm_, global_, INSERT_VALUES, ghosted_), "DMGlobalToLocal");
  ghostedFrom_ = st;
  return ghosted_;
}

void Medium::porosityRange(double &nmin, double &nmax) const {
  sys::petscCheck(VecStrideMin(global_, kN, nullptr, &nmin), "VecStrideMin");
  sys::petscCheck(VecStrideMax(global_, kN, nullptr, &nmax), "VecStrideMax");
}

} // namespace fvm
