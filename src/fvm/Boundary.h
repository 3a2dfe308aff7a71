#pragma once
// The flow domain's sides in one place: what a velocity ghost beyond a side reflects
// to, which normal faces are known, and what a side is to the pressure (Darcy/Schur)
// operator. x = 0 is the inlet (superficial normal velocity given, tangential 0),
// x = Lx the outlet (pressure given, zero normal gradient of velocity); the y and z
// sides are the grid's mesh::SideKind. The values (inlet profile, outlet pressure)
// are the FlowBoundary's; this says only where and how they enter. Used by the
// assembler, the Schur and Darcy operators, the flow diagnostics and couple's sampling.
#include "mesh/Grid.h"

namespace fvm {

class Boundary {
public:
  explicit Boundary(const mesh::Grid &grid);

  // A normal face f (0..N[c]) of velocity component c: stored, the inlet's known
  // value, or known 0 (wall-normal faces of slip and wall sides).
  enum class Normal { Stored, Inlet, Zero };
  // Beyond the outlet f is clamped to the outlet face (zero normal gradient).
  Normal normalFace(int c, PetscInt &f) const {
    if (c == 0) {
      if (f <= 0) return Normal::Inlet;
      if (f > N_[0]) f = N_[0];
      return Normal::Stored;
    }
    if (!per_[c] && (f <= 0 || f >= N_[c])) return Normal::Zero;
    return Normal::Stored;
  }
  // Factor of a tangential velocity's ghost cell beyond the low (hi false) or high side
  // of direction d: -1 where the velocity vanishes on the side (inlet, wall), +1 where
  // its normal gradient does (outlet, slip). Periodic directions have real ghosts.
  double tangentialReflection(int d, bool hi) const { return reflect_[d][hi]; }
  // Sign of cell-centred velocity component comp mirrored across a y or z side (d 1, 2),
  // so the mirrored pair interpolates to the side's value: the normal component always
  // flips, a tangential one as tangentialReflection says.
  double mirrorSign(int d, int comp) const { return comp == d ? -1.0 : reflect_[d][0]; }

  // The face of a cell on `side` (-1 low, +1 high) of direction d, cell index idx
  // along d, as the pressure operator sees it: between two cells, closed (the normal
  // velocity is known: inlet, walls, slip) or at the outlet pressure, given h/2 away.
  enum class Face { Open, Closed, Pressure };
  Face pressureFace(int d, int side, PetscInt idx) const {
    if (per_[d] || (side < 0 ? idx > 0 : idx + 1 < N_[d])) return Face::Open;
    return d == 0 && side > 0 ? Face::Pressure : Face::Closed;
  }

  bool periodic(int d) const { return per_[d]; }

private:
  PetscInt N_[3];
  bool per_[3];
  double reflect_[3][2];
};

} // namespace fvm
