#pragma once
// Fluid quantities at particle centres, from the cell-centred fields of the
// staggered state (fvm::CellFields: interstitial velocity, pressure):
//   u       trilinear between cell centres
//   grad p  central differences at cell centres (one-sided at non-periodic
//           sides; at the outlet the face value p = 0 is used), then trilinear
//   div tau mu Laplacian(u) at cell centres (7-point), then trilinear
//   n       porosity, trilinear
// Two ghost exchanges per update(); after it, sampling is local (no communication).
//
// Sides: periodic directions use the DMDA's periodic ghosts. At a non-periodic
// side the missing neighbour is the boundary cell mirrored: velocity components
// change sign at a no-slip wall (all) and at a slip wall (the normal one), so the
// interpolant is zero on the wall; every other case (inlet, outlet, pressure,
// porosity) keeps the boundary cell's value over the last half cell.
//
// sampleFootprint() is the adjoint of the deposition: u_p = sum_beta w_beta u_beta
// with the void-fraction weights. A drag evaluated with it gives a momentum exchange
// whose fluid and particle sides cancel exactly, cell by cell; the pressure-gradient
// force sampled so sums to the -(1 - n) grad p that Model A's fluid leaves to the
// particles.
#include "couple/Footprint.h"
#include "fvm/Boundary.h"
#include "fvm/Medium.h"

namespace couple {

struct FluidSample {
  double u[3], gradP[3], divTau[3], n;
};

class Interpolation {
public:
  // reach: ghost cells the footprints reach (VoidFraction::reach).
  Interpolation(const mesh::Grid &grid, double viscosity, int reach = 1);
  ~Interpolation();
  Interpolation(const Interpolation &) = delete;
  Interpolation &operator=(const Interpolation &) = delete;

  // Collective. cellVelocity: global dof=3 Vec, cellPressure: global dof=1 Vec,
  // both on DMDAs compatible with the grid (fvm::CellFields). medium: porosity
  // (kN); null means n = 1.
  void update(Vec cellVelocity, Vec cellPressure, const fvm::Medium *medium);

  // Local: samples at n points (3n coordinates; owned particles, centres within
  // this rank's cells or one cell beyond).
  void sample(const double *x, int n, FluidSample *out) const;
  // Local: every field footprint-weighted, one sample per particle.
  void sampleFootprint(const Footprints &fp, FluidSample *out) const;

private:
  enum { kU = 0, kGradP = 3, kDivTau = 6, kPor = 9, kDof = 10 };
  double value(PetscInt i, PetscInt j, PetscInt k, int comp) const; // with boundary mirroring
  static void unpack(const double *acc /*kDof*/, FluidSample &out);
  const mesh::Grid &grid_;
  const fvm::Boundary bnd_; // the sides' mirror signs
  double mu_;
  DM dmRaw_ = nullptr, dmF_ = nullptr;
  Vec rawG_ = nullptr, rawL_ = nullptr, fG_ = nullptr, fL_ = nullptr;
  PetscScalar ****f_ = nullptr; // ghosted derived fields, open between update()s
};

} // namespace couple
