#pragma once
// Cell indexing on the grid DMDA's ghosted (local) layout, with the clamping the
// operator uses at non-periodic sides. Shared by the assembler's stencil and the flow
// diagnostics, so both read neighbours the same way.
#include "mesh/Grid.h"
#include "sys/PetscError.h"
#include <algorithm>

namespace mesh {

struct GhostedCells {
  PetscInt N[3];         // cells per direction
  PetscInt gs[3], gm[3]; // ghosted corner and extent of this rank's local layout
  bool per[3];           // periodic direction (Grid::periodic is out of line: asked once)

  explicit GhostedCells(const Grid &g) {
    for (int d = 0; d < 3; ++d) {
      N[d] = g.cells()[d];
      per[d] = g.periodic(d);
    }
    sys::petscCheck(DMDAGetGhostCorners(g.dm(), &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]), "DMDAGetGhostCorners");
  }
  // Local (ghosted) index of cell (i, j, k), which may be a ghost.
  PetscInt cellLocal(PetscInt i, PetscInt j, PetscInt k) const {
    return ((k - gs[2]) * gm[1] + (j - gs[1])) * gm[0] + (i - gs[0]);
  }
  PetscInt cellLocal(const PetscInt c[3]) const { return cellLocal(c[0], c[1], c[2]); }
  // The cell to read for c: wrap is done by the ghosted layout, clamp at non-periodic sides.
  void clampCell(PetscInt c[3]) const {
    for (int d = 0; d < 3; ++d)
      if (!per[d]) c[d] = std::min(std::max(c[d], (PetscInt)0), N[d] - 1);
  }
};

} // namespace mesh
