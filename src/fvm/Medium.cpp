#include "fvm/Medium.h"

namespace fvm {

Medium::Medium(const mesh::Grid &grid) : grid_(grid) {
  dm_ = grid.createCompatible(kMediumDof);
  DMCreateGlobalVector(dm_, &global_);
  setClearFluid();
}

Medium::~Medium() {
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

void Medium::porosityRange(double &nmin, double &nmax) const {
  VecStrideMin(global_, kN, nullptr, &nmin);
  VecStrideMax(global_, kN, nullptr, &nmax);
}

} // namespace fvm
