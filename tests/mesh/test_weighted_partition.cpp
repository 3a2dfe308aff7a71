// Weighted DMDA ownership (src/mesh/WeightedPartition):
//  * splitContiguous gives the optimal min-max contiguous split (brute force over
//    every cut placement on small random cases), honours the minimum piece size,
//    and refuses an impossible split;
//  * weightedOwnership on a slab of particles in the middle of x: the ranges sum
//    to the cell counts, every rank computes the same ranges, the grid accepts
//    them, and the cost-model work imbalance falls below that of PETSc's split;
//  * particle counts of the decomposition agree with the owners of the points.
#include "common/Checker.h"
#include "mesh/WeightedPartition.h"
#include <algorithm>
#include <functional>
#include <random>

using testing_common::Checker;

// Best bottleneck over every placement of parts-1 cuts (pieces >= minCount).
static double bruteForce(const std::vector<double> &w, int parts, int minCount) {
  const int n = (int)w.size();
  double best = 1e300;
  std::vector<int> cut;
  std::function<void(int, int, double)> rec = [&](int start, int left, double worst) {
    if (left == 1) {
      if (n - start < minCount) return;
      double s = 0;
      for (int i = start; i < n; ++i) s += w[i];
      best = std::min(best, std::max(worst, s));
      return;
    }
    double s = 0;
    for (int end = start + 1; end <= n; ++end) {
      s += w[end - 1];
      if (end - start >= minCount && n - end >= (left - 1) * minCount) rec(end, left - 1, std::max(worst, s));
    }
  };
  rec(0, parts, 0.0);
  return best;
}

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  Checker ck;
  {
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> u(0.0, 10.0);
    double worstGap = 0;
    int sizeViolations = 0, sumViolations = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const int n = 2 + trial % 11, parts = 1 + trial % std::min(n, 5), minCount = 1 + (trial / 7) % 2;
      if (parts * minCount > n) continue;
      std::vector<double> w(n);
      for (auto &v : w) v = trial % 3 == 0 ? std::floor(u(gen)) : u(gen); // ties and zeros too
      const auto split = mesh::splitContiguous(w, parts, minCount);
      double worst = 0, s = 0;
      int pos = 0, total = 0;
      for (PetscInt k : split) {
        if (k < minCount) ++sizeViolations;
        s = 0;
        for (int i = 0; i < k; ++i) s += w[pos + i];
        worst = std::max(worst, s);
        pos += (int)k;
        total += (int)k;
      }
      if (total != n || (int)split.size() != parts) ++sumViolations;
      const double opt = bruteForce(w, parts, minCount);
      worstGap = std::max(worstGap, (worst - opt) / std::max(opt, 1e-300));
    }
    ck.below("splitContiguous: largest piece over the brute-force optimum, relative", worstGap, 1e-9);
    ck.equal("splitContiguous: pieces below the minimum size", sizeViolations, 0);
    ck.equal("splitContiguous: splits with wrong piece count or sum", sumViolations, 0);
    bool threw = false;
    try {
      mesh::splitContiguous(std::vector<double>(5, 1.0), 3, 2);
    } catch (const std::invalid_argument &) {
      threw = true;
    }
    ck.check(threw, "splitContiguous refuses %g cells in 3 pieces of >= %g", 5, 2);
    // Uniform weights: the even split.
    const auto even = mesh::splitContiguous(std::vector<double>(12, 1.0), 4, 1);
    ck.check(even == std::vector<PetscInt>{3, 3, 3, 3}, "uniform weights split evenly (%g pieces of %g)", 4, 3);
  }
  {
    int rank, size;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    MPI_Comm_size(PETSC_COMM_WORLD, &size);
    mesh::GridSpec g;
    g.length = {0.012, 0.001, 0.001};
    g.cells = {48, 4, 4};
    g.sideY = mesh::SideKind::Periodic;
    // Particles in the middle third of x (a bundle), contributed by rank 0 only.
    std::vector<double> x;
    if (rank == 0)
      for (int i = 0; i < 3000; ++i) {
        const double p[3] = {0.004 + 0.004 * (i + 0.5) / 3000, 0.001 * ((i * 7) % 97 + 0.5) / 97,
                             0.001 * ((i * 13) % 89 + 0.5) / 89};
        x.insert(x.end(), p, p + 3);
      }
    mesh::PartitionCost cost{1.0, 1.0, 1};
    const mesh::GridSpec b = mesh::weightedOwnership(PETSC_COMM_WORLD, g, x.data(), (int)x.size() / 3, cost);
    int sums = 1, same = 1;
    for (int d = 0; d < 3; ++d) {
      PetscInt s = 0;
      for (PetscInt v : b.ownership[d]) s += v;
      sums &= s == g.cells[d];
      // Same ranges on every rank: compare with rank 0's.
      std::vector<PetscInt> r0 = b.ownership[d];
      MPI_Bcast(r0.data(), (int)r0.size(), MPIU_INT, 0, PETSC_COMM_WORLD);
      same &= r0 == b.ownership[d];
    }
    ck.check(sums, "weighted ranges sum to the cell counts (%g directions checked on %g ranks)", 3, size);
    ck.check(same, "every rank computes the same ranges (%g directions, %g ranks)", 3, size);
    // Loads before and after, with particle owners from each grid's decomposition.
    std::vector<double> all = x;
    int n0 = (int)all.size();
    MPI_Bcast(&n0, 1, MPI_INT, 0, PETSC_COMM_WORLD);
    all.resize(n0);
    MPI_Bcast(all.data(), n0, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
    double imb[2];
    long counted[2];
    for (int k = 0; k < 2; ++k) {
      mesh::Grid grid(PETSC_COMM_WORLD, k == 0 ? g : b, 1);
      const auto &dec = grid.decomposition();
      long mine = 0;
      for (int i = 0; i < n0 / 3; ++i) mine += dec.ownerOf(&all[3 * i]) == rank;
      const auto c = grid.ownedCount();
      const auto load = mesh::rankLoad(PETSC_COMM_WORLD, (long)c[0] * c[1] * c[2], mine, cost);
      imb[k] = load.workImbalance();
      counted[k] = (long)std::llround(load.particlesMean * size);
    }
    testing_common::say("  %d ranks: work max/mean %.4f (PETSc's split) -> %.4f (weighted)\n", size, imb[0], imb[1]);
    ck.equal("every particle has exactly one owner (PETSc's split)", (double)counted[0], 3000);
    ck.equal("every particle has exactly one owner (weighted split)", (double)counted[1], 3000);
    // A minimum box width (the DEM halo of a particle scene) holds in every direction.
    mesh::PartitionCost wide = cost;
    wide.minWidth = 0.0048; // 19.2 cells of 0.25 mm in x: at most 2 ranks along x; y and z are 1 mm
    bool refused = false;
    mesh::GridSpec bw;
    try {
      bw = mesh::weightedOwnership(PETSC_COMM_WORLD, g, x.data(), (int)x.size() / 3, wide);
    } catch (const std::invalid_argument &) {
      refused = true;
    }
    double narrowest = 1e300;
    if (!refused)
      for (int d = 0; d < 3; ++d)
        if (bw.ownership[d].size() > 1)
          for (PetscInt k : bw.ownership[d]) narrowest = std::min(narrowest, k * g.length[d] / g.cells[d]);
    // 1 mm in y, z admits one rank there; 12 mm in x at most 2: more than 2 ranks must be refused.
    if (size <= 2) {
      ck.check(!refused, "minWidth 4.8 mm on %g rank(s) is accepted (up to %g fit)", size, 2);
      if (size == 2) ck.above("narrowest split rank box with minWidth 4.8 mm, m", narrowest, 0.0048 - 1e-12);
    }
    else ck.check(refused, "minWidth 4.8 mm on %g ranks is refused (at most %g fit)", size, 2);
    if (size > 1) {
      ck.below("weighted split: work max/mean", imb[1], 1.1);
      if (size == 2) // the centred slab is split evenly by PETSc already
        ck.check(imb[1] <= imb[0] + 1e-12, "weighted split keeps work max/mean (%.4f <= %.4f)", imb[1], imb[0]);
      else
        ck.check(imb[1] < imb[0], "weighted split lowers work max/mean (%.4f < %.4f)", imb[1], imb[0]);
    } else
      ck.equal("one rank: work max/mean", imb[1], 1.0);
  }
  const int rc = ck.finish();
  PetscFinalize();
  return rc;
}
