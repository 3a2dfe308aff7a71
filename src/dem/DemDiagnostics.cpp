// The diagnostics of a DEM system (energies, counts, gathered states), its fibre axes
// and its critical time step.
#include "dem/Check.h"
#include "dem/DemSystem.h"
#include <algorithm>
#include <cmath>
#include <tuple>

namespace dem {

void DemSystem::fibreAxes(std::vector<V3> &out) const {
  out.assign(P_.nlocal, V3{});
  for (int i = 0; i < P_.nlocal; ++i) {
    V3 t{};
    for (int e = bonds_.start[i]; e < bonds_.start[i + 1]; ++e) {
      const Bond &b = bonds_.bonds[bonds_.entry[e] >> 1];
      if (b.broken) continue;
      const V3 d = mi_.delta(P_.x[b.ia], P_.x[b.ib]); // from the lower gid to the higher
      const double l = norm(d);
      if (l > 0) t += (1.0 / l) * d;
    }
    const double l = norm(t);
    if (l > 0) out[i] = (1.0 / l) * t;
  }
}

double DemSystem::computeCriticalTimeStep() const {
  double dtc = 1e300;
  const int nl = P_.nlocal;
  const BondParams &bp = cfg_.bond;
  if (cfg_.bonds)
    for (int i = 0; i < nl; ++i) {
      double Kt = 0, Kr = 0;
      for (int e = bonds_.start[i]; e < bonds_.start[i + 1]; ++e) {
        const Bond &b = bonds_.bonds[bonds_.entry[e] >> 1];
        if (b.broken) continue;
        const BondGeometry g(b.R);
        const double len = norm(mi_.delta(P_.x[b.ia], P_.x[b.ib]));
        const double ri = P_.r[i], rj = (bonds_.entry[e] & 1) ? P_.r[b.ia] : P_.r[b.ib];
        const double arm = len * ri / (ri + rj);
        Kt += std::max(bp.normalStiffness, bp.shearStiffness) * g.A;
        Kr += bp.shearStiffness * g.A * arm * arm + std::max(bp.normalStiffness * g.I, bp.shearStiffness * g.J);
      }
      if (Kt > 0) dtc = std::min({dtc, std::sqrt(P_.m[i] / Kt), std::sqrt(P_.inertia[i] / Kr)});
    }
  if (cfg_.contacts)
    for (int i = 0; i < nl; ++i) dtc = std::min(dtc, law_->criticalStep(P_.m[i], P_.r[i]));
  double g;
  DEM_CHECK(MPI_Allreduce(&dtc, &g, 1, MPI_DOUBLE, MPI_MIN, dec_.comm()));
  return g;
}

Energies DemSystem::energies() const {
  double l[3] = {0, 0, 0}, g[3];
  for (int i = 0; i < P_.nlocal; ++i) {
    l[0] += 0.5 * P_.m[i] * norm2(P_.v[i]);
    l[1] += 0.5 * P_.inertia[i] * norm2(P_.w[i]);
  }
  if (cfg_.bonds)
    for (const Bond &b : bonds_.bonds)
      if (!b.broken && b.ia < P_.nlocal) l[2] += bondEnergy(b, cfg_.bond);
  DEM_CHECK(MPI_Allreduce(l, g, 3, MPI_DOUBLE, MPI_SUM, dec_.comm()));
  return {g[0], g[1], g[2]};
}

GlobalCounts DemSystem::counts() const {
  long l[2] = {P_.nlocal, bonds_.ownedIntact(P_)}, g[2];
  DEM_CHECK(MPI_Allreduce(l, g, 2, MPI_LONG, MPI_SUM, dec_.comm()));
  return {g[0], g[1]};
}

double DemSystem::maxSpeed() const {
  double l = 0, g;
  for (int i = 0; i < P_.nlocal; ++i) l = std::max(l, norm2(P_.v[i]));
  DEM_CHECK(MPI_Allreduce(&l, &g, 1, MPI_DOUBLE, MPI_MAX, dec_.comm()));
  return std::sqrt(g);
}

namespace {
// Every rank's records of a trivially copyable T, in rank order, on root (empty elsewhere).
template <class T> std::vector<T> gatherOnRoot(const std::vector<T> &mine, int root, const mesh::Decomposition &dec) {
  MPI_Comm comm = dec.comm();
  const int bytes = (int)(mine.size() * sizeof(T));
  std::vector<int> counts(dec.size()), displs(dec.size());
  DEM_CHECK(MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm));
  std::vector<T> all;
  if (dec.rank() == root) {
    int tot = 0;
    for (int r = 0; r < dec.size(); ++r) { displs[r] = tot; tot += counts[r]; }
    all.resize(tot / sizeof(T));
  }
  DEM_CHECK(MPI_Gatherv(mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, root, comm));
  return all;
}
} // namespace

std::vector<ParticleState> DemSystem::gatherState(int root) const {
  std::vector<ParticleState> mine(P_.nlocal);
  for (int i = 0; i < P_.nlocal; ++i) mine[i] = {P_.gid[i], P_.x[i], P_.v[i], P_.w[i], P_.f[i]};
  std::vector<ParticleState> all = gatherOnRoot(mine, root, dec_);
  std::sort(all.begin(), all.end(), [](const ParticleState &a, const ParticleState &b) { return a.gid < b.gid; });
  return all;
}

std::vector<BrokenBondEvent> DemSystem::gatherBroken(int root) const {
  std::vector<BrokenBondEvent> all = gatherOnRoot(broken_, root, dec_);
  std::sort(all.begin(), all.end(), [](const BrokenBondEvent &a, const BrokenBondEvent &b) {
    return std::tie(a.step, a.ga, a.gb) < std::tie(b.step, b.ga, b.gb);
  });
  return all;
}

} // namespace dem
