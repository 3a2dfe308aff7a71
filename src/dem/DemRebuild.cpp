// The rebuild of a DEM step: migration (particles to their owners, with their bond
// and contact records), the ghost halo, bond resolution and the contact pair list.
#include "dem/Check.h"
#include "dem/DemEvents.h"
#include "dem/DemSystem.h"
#include "sys/ByteCodec.h"
#include <algorithm>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace dem {

using sys::get;
using sys::put;

void DemSystem::rebuild() {
  const DemEvents &ev = demEvents();
  HistoryMap hist;
  {
    EventScope e(ev.migrate);
    if (cfg_.contacts) pairs_.collectHistory(P_, hist);
    if (!restoredHistory_.empty()) {
      hist.insert(restoredHistory_.begin(), restoredHistory_.end());
      restoredHistory_.clear();
    }
    migrate(hist);
  }
  {
    EventScope e(ev.halo);
    ex_.buildHalo(P_, lists_.halo);
  }
  {
    EventScope e(ev.neighbour);
    relist(hist);
  }
  ++lists_.rebuilds;
  lists_.sinceRebuild = 0;
  lists_.brokeSinceRebuild = false;
  if (cfg_.checkCounts) checkCounts();
}

// Wraps the locals into the periodic box and sends those that left to their owners.
void DemSystem::migrate(HistoryMap &hist) {
  std::map<int, Outgoing> dep = departures(hist);
  std::map<int, std::vector<char>> out;
  for (auto &kv : dep) {
    const Outgoing &o = kv.second;
    auto &m = out[kv.first];
    put(m, o.np);
    m.insert(m.end(), o.particles.begin(), o.particles.end());
    put(m, o.nb);
    m.insert(m.end(), o.bonds.begin(), o.bonds.end());
    put(m, o.nh);
    m.insert(m.end(), o.history.begin(), o.history.end());
  }
  arrivals(ex_.sparse(out), hist);
  std::unordered_map<int64_t, int> index;
  index.reserve(2 * (size_t)P_.nlocal + 16);
  for (int i = 0; i < P_.nlocal; ++i) index.emplace(P_.gid[i], i);
  bonds_.prune(index);
  for (int i = 0; i < P_.nlocal; ++i) P_.x0[i] = P_.x[i];
}

// Packs the locals another rank now owns (removing them here), with the bond and
// contact records of each departing end.
std::map<int, DemSystem::Outgoing> DemSystem::departures(HistoryMap &hist) {
  const int me = dec_.rank();
  std::map<int, Outgoing> out;
  std::unordered_map<int64_t, int> departing;
  int keep = 0;
  const int nl = P_.nlocal;
  P_.clearGhosts();
  for (int i = 0; i < nl; ++i) {
    dec_.wrap(&P_.x[i].x);
    const int dest = dec_.ownerOf(&P_.x[i].x);
    if (dest != me) {
      Outgoing &o = out[dest];
      P_.pack(i, o.particles, Migrate);
      ++o.np;
      ++lists_.migrated;
      departing[P_.gid[i]] = dest;
    } else {
      P_.moveLocal(keep++, i);
    }
  }
  P_.resizeLocal(keep);
  if (departing.empty()) return out;
  auto sendTo = [&](int64_t ga, int64_t gb, auto &&write) {
    int da = -1;
    for (int64_t g : {ga, gb}) {
      auto it = departing.find(g);
      if (it == departing.end() || it->second == da) continue;
      da = it->second;
      write(out[da]);
    }
  };
  for (const Bond &b : bonds_.bonds)
    if (!b.broken) sendTo(b.ga, b.gb, [&](Outgoing &o) { BondStore::packRecord(b, o.bonds); ++o.nb; });
  for (const auto &kv : hist)
    sendTo(kv.first.a, kv.first.b, [&](Outgoing &o) {
      put(o.history, kv.first.a);
      put(o.history, kv.first.b);
      put(o.history, kv.second);
      ++o.nh;
    });
  return out;
}

// Unpacks the particles, bonds (each once) and contact springs sent here.
void DemSystem::arrivals(const std::vector<std::pair<int, std::vector<char>>> &in, HistoryMap &hist) {
  if (in.empty()) return;
  std::unordered_set<PairKey, PairKeyHash> have;
  for (const Bond &b : bonds_.bonds) have.insert(PairKey(b.ga, b.gb));
  for (auto &msg : in) {
    const char *p = msg.second.data();
    const int np = get<int>(p);
    for (int k = 0; k < np; ++k) P_.unpackLocal(p, Migrate);
    const int nb = get<int>(p);
    for (int k = 0; k < nb; ++k) {
      Bond b = BondStore::unpackRecord(p);
      if (have.insert(PairKey(b.ga, b.gb)).second) bonds_.bonds.push_back(b);
    }
    const int nh = get<int>(p);
    for (int k = 0; k < nh; ++k) {
      const int64_t ga = get<int64_t>(p), gb = get<int64_t>(p);
      const V3 s = get<V3>(p);
      hist.emplace(PairKey(ga, gb), s);
    }
  }
}

// Bonds resolved to local and ghost indices, their gather, and the contact pairs.
void DemSystem::relist(const HistoryMap &hist) {
  std::unordered_map<int64_t, int> index;
  index.reserve(2 * (size_t)P_.size() + 16);
  for (int g = 0; g < P_.size(); ++g) index.emplace(P_.gid[g], g);
  bonds_.resolve(P_, index, cfg_.bond);
  bonds_.buildGather(P_);
  if (cfg_.contacts) {
    const long seen = pairs_.build(P_, lists_.skin, cfg_.bonds ? &bonds_ : nullptr, hist, excl_.span);
    if (!excl_.known) excl_.builtOverlap = std::max(excl_.builtOverlap, seen);
  }
}

void DemSystem::checkCounts() {
  long l[3] = {P_.nlocal, bonds_.ownedIntact(P_), expect_.brokenOwnedSinceCheck}, g[3];
  DEM_CHECK(MPI_Allreduce(l, g, 3, MPI_LONG, MPI_SUM, dec_.comm()));
  expect_.brokenOwnedSinceCheck = 0;
  expect_.bonds -= g[2];
  if (g[0] != expect_.particles || g[1] != expect_.bonds)
    throw std::runtime_error("DEM exchange check failed at step " + std::to_string(clock_.step) + ": " +
                             std::to_string(g[0]) + " particles (expected " + std::to_string(expect_.particles) + "), " +
                             std::to_string(g[1]) + " bonds (expected " + std::to_string(expect_.bonds) + ")");
}

} // namespace dem
