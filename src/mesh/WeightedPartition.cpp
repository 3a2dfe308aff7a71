#include "mesh/WeightedPartition.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace mesh {

namespace {

// Can w be cut into exactly `parts` contiguous pieces, each of >= minCount
// entries and sum <= B? reach[j][i]: the first i entries split into j such
// pieces. With w >= 0 the prefix sums S rise, so the admissible starts k of a
// piece ending at i form the range [first k with S[k] >= S[i] - B, i - minCount],
// checked in O(1) with a running count of reachable positions. O(parts * n).
// On success and with `out`, backtracks one such split.
bool feasible(const std::vector<double> &S, int parts, int minCount, double B, std::vector<PetscInt> *out) {
  const int n = (int)S.size() - 1;
  std::vector<std::vector<char>> reach(parts + 1, std::vector<char>(n + 1, 0));
  reach[0][0] = 1;
  std::vector<int> count(n + 2);
  for (int j = 1; j <= parts; ++j) {
    count[0] = 0;
    for (int i = 0; i <= n; ++i) count[i + 1] = count[i] + reach[j - 1][i];
    int k0 = 0;
    for (int i = 0; i <= n; ++i) {
      while (k0 < i && S[i] - S[k0] > B) ++k0;
      const int k1 = i - minCount;
      reach[j][i] = k1 >= k0 && count[k1 + 1] - count[k0] > 0;
    }
  }
  if (!reach[parts][n]) return false;
  if (out) {
    out->assign(parts, 0);
    int i = n;
    for (int j = parts; j >= 1; --j) {
      int k = i - minCount;
      while (!(reach[j - 1][k] && S[i] - S[k] <= B)) --k; // exists by construction
      (*out)[j - 1] = i - k;
      i = k;
    }
  }
  return true;
}

bool isPeriodic(const GridSpec &s, int d) {
  return d == 1 ? s.sideY == SideKind::Periodic : d == 2 ? s.sideZ == SideKind::Periodic : false;
}

} // namespace

std::vector<PetscInt> splitContiguous(const std::vector<double> &w, int parts, int minCount) {
  const int n = (int)w.size();
  if (parts < 1 || minCount < 1 || (long)parts * minCount > n)
    throw std::invalid_argument("cannot split " + std::to_string(n) + " cells into " + std::to_string(parts) +
                                " pieces of at least " + std::to_string(minCount));
  for (double v : w)
    if (!(v >= 0) || !std::isfinite(v)) throw std::invalid_argument("split weights must be finite and >= 0");
  std::vector<double> S(n + 1, 0.0);
  for (int i = 0; i < n; ++i) S[i + 1] = S[i] + w[i];
  // Bottleneck bounds: the heaviest entry and the mean piece below, the total above.
  double lo = S[n] / parts, hi = S[n];
  for (double v : w) lo = std::max(lo, v);
  if (feasible(S, parts, minCount, lo, nullptr)) hi = lo;
  else
    for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (feasible(S, parts, minCount, mid, nullptr)) hi = mid;
      else lo = mid;
    }
  std::vector<PetscInt> out;
  if (!feasible(S, parts, minCount, hi, &out)) throw std::logic_error("splitContiguous: no feasible split");
  return out;
}

std::array<std::vector<long>, 3> slabCounts(MPI_Comm comm, const GridSpec &spec, const double *x, int n) {
  std::array<std::vector<long>, 3> c;
  for (int d = 0; d < 3; ++d) c[d].assign(spec.cells[d], 0);
  for (int p = 0; p < n; ++p)
    for (int d = 0; d < 3; ++d) {
      const double L = spec.length[d];
      double y = x[3 * p + d];
      if (isPeriodic(spec, d)) y -= L * std::floor(y / L);
      const int i = std::min(spec.cells[d] - 1, std::max(0, (int)std::floor(y / L * spec.cells[d])));
      ++c[d][i];
    }
  for (int d = 0; d < 3; ++d)
    sys::petscCheck(MPI_Allreduce(MPI_IN_PLACE, c[d].data(), (int)c[d].size(), MPI_LONG, MPI_SUM, comm),
                    "MPI_Allreduce");
  return c;
}

GridSpec weightedOwnership(MPI_Comm comm, const GridSpec &spec, const double *x, int n, const PartitionCost &cost) {
  if (!(cost.cell > 0) || !(cost.particle >= 0)) throw std::invalid_argument("partition costs must be cell > 0, particle >= 0");
  int size = 1;
  sys::petscCheck(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  const auto counts = slabCounts(comm, spec, x, n);
  long total = 0;
  for (long c : counts[0]) total += c;
  std::array<std::vector<double>, 3> w;
  Int3 minCells;
  for (int d = 0; d < 3; ++d) {
    const double h = spec.length[d] / spec.cells[d];
    minCells[d] = std::max(cost.minCells, (int)std::ceil(cost.minWidth / h - 1e-9));
    const double slabCells = (double)spec.cells[0] * spec.cells[1] * spec.cells[2] / spec.cells[d];
    w[d].resize(spec.cells[d]);
    for (int i = 0; i < spec.cells[d]; ++i) w[d][i] = cost.cell * slabCells + cost.particle * (double)counts[d][i];
  }
  // Rank grids: every px*py*pz = size that fits (directions given in spec.procs are kept).
  // Each is scored by its largest block work, estimated with particles spread as the
  // product of the three slab profiles (exact for a bundle uniform along y and z), and
  // by its cut faces; the most even wins, and among grids within 2 % of it the fewest cut faces.
  struct Cand {
    Int3 p;
    std::array<std::vector<PetscInt>, 3> own;
    double work = 0;
    double cut = 0;
  };
  std::vector<Cand> cands;
  for (int px = 1; px <= size; ++px) {
    if (size % px) continue;
    for (int py = 1; py <= size / px; ++py) {
      if ((size / px) % py) continue;
      const Int3 p{px, py, size / (px * py)};
      bool ok = true;
      for (int d = 0; d < 3; ++d) {
        if (spec.procs[d] > 0 && spec.procs[d] != p[d]) ok = false;
        if (p[d] > 1 && (long)p[d] * minCells[d] > spec.cells[d]) ok = false; // one rank: the whole box
      }
      if (!ok) continue;
      Cand c;
      c.p = p;
      std::array<std::vector<double>, 3> frac, cells;
      for (int d = 0; d < 3; ++d) {
        c.own[d] = splitContiguous(w[d], p[d], p[d] > 1 ? minCells[d] : 1);
        int pos = 0;
        for (PetscInt k : c.own[d]) {
          long pc = 0;
          for (int i = pos; i < pos + (int)k; ++i) pc += counts[d][i];
          frac[d].push_back(total > 0 ? (double)pc / total : 0.0);
          cells[d].push_back((double)k);
          pos += (int)k;
        }
        const int cuts = p[d] - 1 + (isPeriodic(spec, d) && p[d] > 1 ? 1 : 0);
        c.cut += (double)cuts * spec.cells[0] * spec.cells[1] * spec.cells[2] / spec.cells[d];
      }
      for (int i = 0; i < p[0]; ++i)
        for (int j = 0; j < p[1]; ++j)
          for (int k = 0; k < p[2]; ++k)
            c.work = std::max(c.work, cost.cell * cells[0][i] * cells[1][j] * cells[2][k] +
                                          cost.particle * (double)total * frac[0][i] * frac[1][j] * frac[2][k]);
      cands.push_back(std::move(c));
    }
  }
  if (cands.empty())
    throw std::invalid_argument("no rank grid of " + std::to_string(size) + " ranks gives every rank at least " +
                                std::to_string(minCells[0]) + "," + std::to_string(minCells[1]) + "," +
                                std::to_string(minCells[2]) + " cells along x,y,z");
  double best = 1e300;
  for (const auto &c : cands) best = std::min(best, c.work);
  const Cand *pick = nullptr;
  for (const auto &c : cands)
    if (c.work <= best * 1.02 && (!pick || c.cut < pick->cut)) pick = &c;
  GridSpec out = spec;
  for (int d = 0; d < 3; ++d) {
    out.procs[d] = pick->p[d];
    out.ownership[d] = pick->own[d];
  }
  return out;
}

RankLoad rankLoad(MPI_Comm comm, long localCells, long localParticles, const PartitionCost &cost) {
  int size = 1;
  sys::petscCheck(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  long mx[2] = {localCells, localParticles}, sm[2] = {localCells, localParticles};
  sys::petscCheck(MPI_Allreduce(MPI_IN_PLACE, mx, 2, MPI_LONG, MPI_MAX, comm), "MPI_Allreduce");
  sys::petscCheck(MPI_Allreduce(MPI_IN_PLACE, sm, 2, MPI_LONG, MPI_SUM, comm), "MPI_Allreduce");
  double work = cost.cell * localCells + cost.particle * localParticles, wmax = work, wsum = work;
  sys::petscCheck(MPI_Allreduce(MPI_IN_PLACE, &wmax, 1, MPI_DOUBLE, MPI_MAX, comm), "MPI_Allreduce");
  sys::petscCheck(MPI_Allreduce(MPI_IN_PLACE, &wsum, 1, MPI_DOUBLE, MPI_SUM, comm), "MPI_Allreduce");
  RankLoad r;
  r.cellsMax = mx[0];
  r.particlesMax = mx[1];
  r.cellsMean = (double)sm[0] / size;
  r.particlesMean = (double)sm[1] / size;
  r.workMax = wmax;
  r.workMean = wsum / size;
  return r;
}

} // namespace mesh
