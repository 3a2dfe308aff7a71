#pragma once
// The porous medium and momentum exchange seen by the fluid, per cell:
//   n       porosity (fluid volume fraction), in (0, 1]
//   beta    semi-implicit exchange coefficient (kg m^-3 s^-1): source beta (Up - Uf)
//   betaUp  beta times the particle velocity (its explicit half)
//   f       explicit force per volume (N m^-3)
//   q       mass source in div(n U) = q (-dn/dt for moving particles; manufactured solutions)
//   nOld    porosity at the previous time level (transient d(n U)/dt)
// The coupling fills these; a scene without particles may prescribe them.
#include "mesh/Grid.h"
#include "sys/PetscError.h"

namespace fvm {

enum MediumField { kN = 0, kBeta = 1, kBetaUp = 2, kForce = 5, kMassSource = 8, kNOld = 9, kMediumDof = 10 };

class Medium {
public:
  explicit Medium(const mesh::Grid &grid);
  ~Medium();
  Medium(const Medium &) = delete;
  Medium &operator=(const Medium &) = delete;

  DM dm() const { return dm_; }
  Vec global() const { return global_; }
  // The medium with the grid's ghost layer (stencils read neighbours), one copy for the
  // solver and the diagnostics: refreshed from global() only when that changed since
  // the last call on any rank (its PETSc object state). Collective.
  Vec ghosted() const;
  // Clear fluid: n = 1, no exchange, no sources.
  void setClearFluid();
  // Apply fn(x, y, z, values[kMediumDof]) at every owned cell centre.
  template <class Fn> void forEachCell(Fn fn);
  // Minimum and maximum porosity over all cells (collective).
  void porosityRange(double &nmin, double &nmax) const;

private:
  const mesh::Grid &grid_;
  DM dm_ = nullptr;
  Vec global_ = nullptr;
  mutable Vec ghosted_ = nullptr;
  mutable PetscObjectState ghostedFrom_ = -1; // global_'s state at the last refresh
};

template <class Fn> void Medium::forEachCell(Fn fn) {
  PetscScalar ****a;
  sys::petscCheck(DMDAVecGetArrayDOF(dm_, global_, &a), "DMDAVecGetArrayDOF");
  auto s = grid_.ownedStart();
  auto c = grid_.ownedCount();
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i)
        fn(grid_.centre(0, i), grid_.centre(1, j), grid_.centre(2, k), a[k][j][i]);
  sys::petscCheck(DMDAVecRestoreArrayDOF(dm_, global_, &a), "DMDAVecRestoreArrayDOF");
}

} // namespace fvm
