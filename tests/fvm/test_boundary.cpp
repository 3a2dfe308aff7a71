// fvm::Boundary, the one place the sides' semantics live, on a wall-y / slip-z grid
// and a periodic-y / wall-z one: the known normal faces (inlet at x = 0, zero on
// wall-normal faces, clamped beyond the outlet, stored inside and across periodic
// wraps), the tangential ghost factors (inlet and wall -1, outlet and slip +1), the
// mirror signs couple's sampling uses (the normal component always flips), and what
// each cell face is to the pressure operator (open, closed, the outlet's pressure).
#include "fvm/Boundary.h"
#include "../common/Checker.h"

using testing_common::Checker;

namespace {
using Normal = fvm::Boundary::Normal;
using Face = fvm::Boundary::Face;

void check(Checker &ck, const char *what, bool ok) { ck.check(ok, what, ok, 1); }

// A 1 mm-cell grid with these cell counts and y, z side kinds.
mesh::Grid grid(const mesh::Int3 &cells, mesh::SideKind y, mesh::SideKind z) {
  mesh::GridSpec g;
  g.cells = cells;
  for (int d = 0; d < 3; ++d) g.length[d] = 1e-3 * cells[d];
  g.sideY = y;
  g.sideZ = z;
  return mesh::Grid(PETSC_COMM_WORLD, g, 4);
}

void wallSlip(Checker &ck) {
  const fvm::Boundary b(grid({6, 5, 4}, mesh::SideKind::Wall, mesh::SideKind::Slip));
  PetscInt f = 0;
  check(ck, "x face 0 is the inlet (%g, %g)", b.normalFace(0, f) == Normal::Inlet);
  f = 6;
  check(ck, "x face N is the stored outlet face (%g, %g)", b.normalFace(0, f) == Normal::Stored && f == 6);
  f = 7;
  check(ck, "beyond the outlet clamps to it (%g, %g)", b.normalFace(0, f) == Normal::Stored && f == 6);
  f = 0;
  check(ck, "wall y face 0 is known zero (%g, %g)", b.normalFace(1, f) == Normal::Zero);
  f = 5;
  check(ck, "wall y face N is known zero (%g, %g)", b.normalFace(1, f) == Normal::Zero);
  f = 4;
  check(ck, "slip z face N is known zero (%g, %g)", b.normalFace(2, f) == Normal::Zero);
  f = 2;
  check(ck, "an inner y face is stored (%g, %g)", b.normalFace(1, f) == Normal::Stored);
  check(ck, "inlet: tangential ghost -1 (%g, %g)", b.tangentialReflection(0, false) == -1.0);
  check(ck, "outlet: tangential ghost +1 (%g, %g)", b.tangentialReflection(0, true) == 1.0);
  check(ck, "wall: tangential ghost -1 at both ends (%g, %g)",
        b.tangentialReflection(1, false) == -1.0 && b.tangentialReflection(1, true) == -1.0);
  check(ck, "slip: tangential ghost +1 at both ends (%g, %g)",
        b.tangentialReflection(2, false) == 1.0 && b.tangentialReflection(2, true) == 1.0);
  check(ck, "wall mirror flips every component (%g, %g)",
        b.mirrorSign(1, 0) == -1.0 && b.mirrorSign(1, 1) == -1.0 && b.mirrorSign(1, 2) == -1.0);
  check(ck, "slip mirror flips only the normal component (%g, %g)",
        b.mirrorSign(2, 0) == 1.0 && b.mirrorSign(2, 1) == 1.0 && b.mirrorSign(2, 2) == -1.0);
  check(ck, "the outlet face is at the given pressure (%g, %g)", b.pressureFace(0, 1, 5) == Face::Pressure);
  check(ck, "the inlet face is closed (%g, %g)", b.pressureFace(0, -1, 0) == Face::Closed);
  check(ck, "wall and slip faces are closed (%g, %g)",
        b.pressureFace(1, -1, 0) == Face::Closed && b.pressureFace(1, 1, 4) == Face::Closed &&
            b.pressureFace(2, 1, 3) == Face::Closed);
  check(ck, "inner faces are open (%g, %g)",
        b.pressureFace(0, 1, 4) == Face::Open && b.pressureFace(1, -1, 1) == Face::Open &&
            b.pressureFace(2, 1, 2) == Face::Open);
}

void periodicWall(Checker &ck) {
  const fvm::Boundary b(grid({4, 6, 5}, mesh::SideKind::Periodic, mesh::SideKind::Wall));
  PetscInt f = 0;
  check(ck, "periodic y face 0 is stored (the wrap) (%g, %g)", b.normalFace(1, f) == Normal::Stored && f == 0);
  f = 6;
  check(ck, "periodic y face N is stored (%g, %g)", b.normalFace(1, f) == Normal::Stored);
  check(ck, "periodic y faces are open at both ends (%g, %g)",
        b.pressureFace(1, -1, 0) == Face::Open && b.pressureFace(1, 1, 5) == Face::Open);
  check(ck, "periodic y is periodic, wall z is not (%g, %g)", b.periodic(1) && !b.periodic(2));
  check(ck, "wall z: tangential ghost -1 (%g, %g)", b.tangentialReflection(2, true) == -1.0);
}
} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  Checker ck;
  wallSlip(ck);
  periodicWall(ck);
  const int rc = ck.finish();
  PetscFinalize();
  return rc;
}
