#pragma once
// Porosity n = 1 - (solid volume in the cell)/V_cell from the owned particles'
// footprints (seed eq. 5 weights), deposited on a dof=1 DMDA compatible with the
// fluid grid and written into fvm::Medium. A porosity floor keeps n > 0 where
// particles overlap (bonded chains of touching spheres overlap nothing, but a
// coarse centre method can stack several spheres into one cell); hits are counted.
#include "couple/Footprint.h"
#include "couple/GhostDeposit.h"
#include "fvm/Medium.h"

namespace dem {
class Particles;
}

namespace couple {

struct VoidFractionParams {
  VoidFractionMethod method = VoidFractionMethod::Exact; // -couple_voidfraction
  double porosityFloor = 0.05;                           // n is never below this
};

// What happens to Medium's kNOld and kMassSource when n is written.
enum class PorosityUpdate {
  Steady,    // nOld = n, q = 0 (fixed bed, steady solve)
  Transient, // nOld = the previous kN, q = -(n - nOld)/dt (continuity with moving particles)
};

struct VoidFractionReport {
  long floorHits = 0;         // cells whose n was raised to the floor (global)
  double minPorosity = 1;     // before the floor (global)
  double solidVolume = 0;     // sum over cells of (1-n_raw) V_cell (global)
  double particleVolume = 0;  // sum of 4/3 pi r^3 over owned particles (global)
};

class VoidFraction {
public:
  VoidFraction(const mesh::Grid &grid, const VoidFractionParams &params);

  // Collective. x: 3n positions, r: n radii of the particles owned by this rank.
  VoidFractionReport compute(const double *x, const double *r, int n, fvm::Medium &medium,
                             PorosityUpdate update = PorosityUpdate::Steady, double dt = 0);
  VoidFractionReport compute(const dem::Particles &P, fvm::Medium &medium, PorosityUpdate update = PorosityUpdate::Steady,
                             double dt = 0);

  // Footprints of the last compute (owned particles, in their order): the
  // weights the exchange deposition and the conservative sampling reuse.
  const Footprints &footprints() const { return fp_; }
  // Raw solid fraction (before the floor) of the last compute, global dof=1 Vec.
  Vec solidFraction() const { return dep_.global(); }
  DM dm() const { return dep_.dm(); }
  const VoidFractionParams &params() const { return params_; }

private:
  const mesh::Grid &grid_;
  VoidFractionParams params_;
  FootprintBuilder builder_;
  GhostDeposit dep_;
  Footprints fp_;
};

} // namespace couple
