#include "fvm/Boundary.h"
#include <stdexcept>

namespace fvm {

namespace {
// The tangential ghost factor a y or z side kind gives (both ends of the direction).
double sideReflection(mesh::SideKind k) {
  switch (k) {
  case mesh::SideKind::Wall: return -1.0; // no slip: the velocity is 0 on the wall
  case mesh::SideKind::Slip: return 1.0;  // free slip: zero normal gradient
  case mesh::SideKind::Periodic: return 1.0; // unused: the ghosts are real cells
  }
  throw std::logic_error("fvm::Boundary: unknown side kind");
}
} // namespace

Boundary::Boundary(const mesh::Grid &grid) {
  for (int d = 0; d < 3; ++d) {
    N_[d] = grid.cells()[d];
    per_[d] = grid.periodic(d);
  }
  reflect_[0][0] = -1.0; // inlet: no tangential velocity
  reflect_[0][1] = 1.0;  // outlet: zero normal gradient
  for (int d = 1; d < 3; ++d) reflect_[d][0] = reflect_[d][1] = sideReflection(grid.side(d));
}

} // namespace fvm
