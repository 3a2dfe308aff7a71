// DemState: the records a restart needs, written by saveState and read by restoreState.
#include "dem/Check.h"
#include "dem/DemSystem.h"
#include "sys/ByteCodec.h"
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace dem {

using sys::get;
using sys::put;

size_t DemState::particleBytes(const Particles &P) {
  return (P.recordBytes(Restart) + sizeof(double) - 1) / sizeof(double) * sizeof(double);
}

DemState DemSystem::saveState() const {
  DemState s;
  s.step = clock_.step;
  s.time = clock_.time;
  s.dt = clock_.dt;
  const size_t rec = DemState::particleBytes(P_);
  s.particleRecordBytes = rec;
  DEM_CHECK(MPI_Allreduce(&maxBondLen_, &s.maxBondLength, 1, MPI_DOUBLE, MPI_MAX, dec_.comm()));
  s.contactExclusionSpan = excl_.span;
  std::unordered_set<int64_t> mine;
  for (int i = 0; i < P_.nlocal; ++i) {
    const size_t at = s.particles.size();
    P_.pack(i, s.particles, Restart);
    s.particles.resize(at + rec, 0); // zero padding to whole doubles
    mine.insert(P_.gid[i]);
  }
  for (const Bond &b : bonds_.bonds)
    if (!b.broken && mine.count(b.ga)) BondStore::packRecord(b, s.bonds);
  if (cfg_.contacts) {
    HistoryMap hist;
    pairs_.collectHistory(P_, hist);
    for (const auto &kv : hist) {
      if (!mine.count(kv.first.a)) continue; // the pair is saved by its lower-gid end's owner
      put(s.contacts, kv.first.a);
      put(s.contacts, kv.first.b);
      put(s.contacts, kv.second);
    }
  }
  for (const BrokenBondEvent &e : broken_) {
    put(s.broken, e.ga);
    put(s.broken, e.gb);
    put(s.broken, (int64_t)e.step);
  }
  return s;
}

void DemSystem::restoreState(const DemState &all, bool keepSavedDt, double requestedDt) {
  if (setUp_ || P_.nlocal > 0 || !bonds_.bonds.empty())
    throw std::logic_error("DemSystem::restoreState needs an empty, not yet set-up system");
  restoreRecords(all);
  maxBondLen_ = all.maxBondLength;
  excl_.span = all.contactExclusionSpan;
  excl_.known = true;
  clock_.step = all.step;
  clock_.time = all.time;
  prepare();
  restoreClock(all, keepSavedDt, requestedDt);
}

// Keeps the particles whose position this rank owns, and the bonds, springs and
// broken-bond events that touch them.
void DemSystem::restoreRecords(const DemState &all) {
  const size_t rec = DemState::particleBytes(P_);
  if (all.particleRecordBytes != rec || all.particles.size() % rec || all.bonds.size() % DemState::kBondBytes ||
      all.contacts.size() % DemState::kContactBytes || all.broken.size() % DemState::kBrokenBytes)
    throw std::invalid_argument("DEM state: record sizes do not match this build (walls or layout differ)");
  const int me = dec_.rank();
  for (size_t at = 0; at < all.particles.size(); at += rec) {
    const char *p = all.particles.data() + at;
    double x[3];
    std::memcpy(x, p, sizeof x); // a record starts with the position
    dec_.wrap(x);
    if (dec_.ownerOf(x) != me) continue;
    P_.unpackLocal(p, Restart);
  }
  std::unordered_set<int64_t> mine(P_.gid.begin(), P_.gid.begin() + P_.nlocal);
  for (const char *p = all.bonds.data(), *e = p + all.bonds.size(); p < e;) {
    Bond b = BondStore::unpackRecord(p);
    if (mine.count(b.ga) || mine.count(b.gb)) bonds_.bonds.push_back(b);
  }
  for (const char *p = all.contacts.data(), *e = p + all.contacts.size(); p < e;) {
    const int64_t ga = get<int64_t>(p), gb = get<int64_t>(p);
    const V3 sh = get<V3>(p);
    if (mine.count(ga) || mine.count(gb)) restoredHistory_.emplace(PairKey(ga, gb), sh);
  }
  for (const char *p = all.broken.data(), *e = p + all.broken.size(); p < e;) {
    BrokenBondEvent ev;
    ev.ga = get<int64_t>(p);
    ev.gb = get<int64_t>(p);
    ev.step = (long)get<int64_t>(p);
    if (mine.count(ev.ga)) broken_.push_back(ev);
  }
}

// The saved step, or one chosen as setup() does (the restart changes it on purpose).
void DemSystem::restoreClock(const DemState &all, bool keepSavedDt, double requestedDt) {
  clock_.dtCrit = computeCriticalTimeStep();
  if (!keepSavedDt) {
    clock_.dt = chooseTimeStep(requestedDt, clock_.dtCrit, cfg_.dtSafety).dt;
    // The same request recomputed (the critical step moves with the geometry
    // at round-off level): keep the saved step so the run continues exactly.
    if (all.dt > 0 && std::fabs(clock_.dt / all.dt - 1) < 1e-6) clock_.dt = all.dt;
    return;
  }
  if (!(all.dt > 0) || all.dt > clock_.dtCrit * (1 + 1e-12))
    throw std::invalid_argument("DEM state: saved time step " + std::to_string(all.dt) +
                                " s is not below the critical step " + std::to_string(clock_.dtCrit) +
                                " s of this system");
  clock_.dt = all.dt;
}

} // namespace dem
