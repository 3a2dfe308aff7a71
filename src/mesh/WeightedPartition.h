#pragma once
// Weighted DMDA ownership ranges: a decomposition that balances cell work and
// particle work per rank, for bundles that fill only part of the box.
//
// The DMDA is a tensor product (the ranges along x are the same for every y, z
// rank), so a rank's block is (x range) x (y range) x (z range). The weight of
// a slab of cells i along direction d is
//     W_d(i) = cellCost * (cells in the slab) + particleCost * (particles in the slab)
// and each direction is cut into procs[d] contiguous pieces that minimise the
// largest piece sum (exact min-max contiguous split). For work that varies
// along one direction only (a bundle centred in x and filling y and z) this
// balances the blocks exactly up to cell granularity. No physics: particles are
// points; each rank passes the particles it contributes (each particle once,
// on one rank) and the counts are summed over the communicator as integers,
// so every rank computes identical ranges.
#include "mesh/Grid.h"
#include <vector>

namespace mesh {

struct PartitionCost {
  double cell = 1.0;     // work of one fluid cell (the unit)
  double particle = 1.0; // work of one particle, in cells
  int minCells = 1;      // fewest cells a rank may own per direction
  double minWidth = 0;   // m: narrowest rank box along a direction split over ranks (e.g. the DEM halo)
};

// Splits w into `parts` contiguous pieces, each of at least minCount entries,
// minimising the largest piece sum. Returns the piece sizes (sum = w.size()).
// Throws std::invalid_argument if w.size() < parts * minCount.
std::vector<PetscInt> splitContiguous(const std::vector<double> &w, int parts, int minCount = 1);

// Per-direction particle counts per cell slab, summed over `comm`.
// x holds n points (3 per point), each counted once over all ranks.
std::array<std::vector<long>, 3> slabCounts(MPI_Comm comm, const GridSpec &spec, const double *x, int n);

// `spec` with procs and ownership set from the cost model. The rank grid is chosen too
// (directions fixed in spec.procs are kept): among all px*py*pz = ranks, the one whose
// largest block work is least (within 2 %: the fewest cut faces), each direction cut by
// splitContiguous of its slab weights. Collective; every rank returns the same spec.
GridSpec weightedOwnership(MPI_Comm comm, const GridSpec &spec, const double *x, int n, const PartitionCost &cost);

// Work per rank of a decomposition: owned cells and owned particles, max and mean
// over ranks, and the cost-model work cells*cell + particles*particle (max/mean).
struct RankLoad {
  long cellsMax = 0, particlesMax = 0;
  double cellsMean = 0, particlesMean = 0;
  double workMax = 0, workMean = 0;
  double cellImbalance() const { return cellsMean > 0 ? cellsMax / cellsMean : 1.0; }
  double particleImbalance() const { return particlesMean > 0 ? particlesMax / particlesMean : 1.0; }
  double workImbalance() const { return workMean > 0 ? workMax / workMean : 1.0; }
};
// localCells and localParticles are this rank's counts (collective over comm).
RankLoad rankLoad(MPI_Comm comm, long localCells, long localParticles, const PartitionCost &cost);

} // namespace mesh
