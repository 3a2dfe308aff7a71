#pragma once
// Which fluid cells a particle touches and with what share of its volume
// (sigma_i,beta / V_p of seed eq. 5). The same footprint weights the void
// fraction, the exchange deposition and the conservative sampling of the fluid,
// so the momentum given to the fluid is exactly minus that given to the particles.
//
// Boundaries: a periodic direction keeps the unwrapped index (the DMDA's ghost
// cells -1 and N are the periodic images). At a non-periodic side (x always: inlet
// and outlet; y/z when slip or wall) the part of the sphere outside the domain is
// FOLDED into the boundary cell (index clamped), so no volume is lost.
#include "mesh/Grid.h"
#include <string>
#include <vector>

namespace couple {

enum class VoidFractionMethod {
  Exact,   // sigma = exact sphere-box intersection volume
  Centre,  // the whole sphere in the cell of its centre (any cell size)
  Divided, // CFDEM-style: 64 equal sub-volumes, each in the cell of its point
};
VoidFractionMethod parseVoidFractionMethod(const std::string &s); // throws std::invalid_argument
const char *voidFractionMethodName(VoidFractionMethod m);

struct CellShare {
  PetscInt i, j, k; // global cell index (periodic: possibly -1 or N; walls: folded)
  double w;         // fraction of the particle volume in that cell (sums to 1 per particle)
};

// Footprints of n particles in compressed rows: particle p owns cells[offset[p]..offset[p+1]).
struct Footprints {
  std::vector<int> offset{0};
  std::vector<CellShare> cells;
  std::vector<double> volume; // particle volumes, 4/3 pi r^3
  int count() const { return (int)offset.size() - 1; }
};

class FootprintBuilder {
public:
  FootprintBuilder(const mesh::Grid &grid, VoidFractionMethod method);
  // x: 3n positions (x0,y0,z0,x1,...), r: n radii.
  void build(const double *x, const double *r, int n, Footprints &out) const;
  // Collective: std::invalid_argument on every rank (naming -da_grid_*) when the
  // largest radius on any rank exceeds a cell size and the method reaches beyond
  // the centre cell (the ghost layer is one cell wide).
  void checkRadius(MPI_Comm comm, const double *r, int n) const;
  VoidFractionMethod method() const { return method_; }

private:
  PetscInt fold(int d, PetscInt i) const; // clamp at non-periodic sides
  PetscInt cellOf(int d, double x) const; // unclamped cell index of coordinate x
  const mesh::Grid &grid_;
  VoidFractionMethod method_;
  std::vector<std::array<double, 3>> divided_; // unit-sphere points of the divided method
};

} // namespace couple
