#include "dem/DemSystem.h"
#include "sys/ByteCodec.h"
#include <petsclog.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <map>
#include <tuple>

namespace dem {

namespace {
// PetscLog events, one per phase, registered once per process.
struct Events {
  PetscLogEvent forces, integrate, migrate, halo, neighbour;
};
const Events &events() {
  static Events ev = [] {
    Events e;
    PetscClassId cid;
    PetscClassIdRegister("DEM", &cid);
    PetscLogEventRegister("DEMForces", cid, &e.forces);
    PetscLogEventRegister("DEMIntegrate", cid, &e.integrate);
    PetscLogEventRegister("DEMMigrate", cid, &e.migrate);
    PetscLogEventRegister("DEMHalo", cid, &e.halo);
    PetscLogEventRegister("DEMNeighbour", cid, &e.neighbour);
    return e;
  }();
  return ev;
}

using sys::get;
using sys::put;
inline double sgn(double v) { return (v > 0) - (v < 0); }
} // namespace

DemSystem::DemSystem(const mesh::Decomposition &decomp, const DemConfig &cfg)
    : dec_(decomp), cfg_(cfg), law_(cfg.contact), ex_(decomp) {
  events();
  std::array<bool, 3> per{dec_.periodic(0), dec_.periodic(1), dec_.periodic(2)};
  mi_ = MinImage(per, dec_.length());
  for (int w = 0; w < 6; ++w) {
    if (!cfg_.walls[w]) continue;
    if (per[w / 2]) throw std::invalid_argument("DEM: a wall was requested on a periodic side");
    wallDim_.push_back(w / 2);
    wallSide_.push_back(w % 2);
  }
  P_.nwall = (int)wallDim_.size();
  if (cfg_.contacts && cfg_.contact.model == ContactModel::LinearSpringDashpot && !(cfg_.contact.normalStiffness > 0))
    throw std::invalid_argument("DEM: linear contact model needs a positive normal stiffness");
  if (cfg_.contacts && !(cfg_.contact.restitution > 0 && cfg_.contact.restitution <= 1))
    throw std::invalid_argument("DEM: restitution coefficient must lie in (0, 1]");
}

bool DemSystem::addParticle(const ParticleInit &p) {
  if (setUp_) throw std::logic_error("DemSystem::addParticle after setup");
  if (dec_.ownerOf(&p.x.x) != dec_.rank()) return false;
  P_.addLocal(p);
  return true;
}

void DemSystem::addBond(int64_t ga, V3 xa, double ra, int64_t gb, V3 xb, double rb) {
  if (setUp_) throw std::logic_error("DemSystem::addBond after setup");
  const int me = dec_.rank();
  if (dec_.ownerOf(&xa.x) != me && dec_.ownerOf(&xb.x) != me) return;
  Bond b;
  b.ga = std::min(ga, gb);
  b.gb = std::max(ga, gb);
  b.R = cfg_.bond.radiusRatio * std::min(ra, rb);
  bonds_.bonds.push_back(b);
  maxBondLen_ = std::max(maxBondLen_, norm(mi_.delta(xa, xb)));
}

void DemSystem::setup(double requestedDt) {
  prepare();
  computeForces(0.0);
  if (recordParts_) partsStep_ = step_;
  dtCrit_ = computeCriticalTimeStep();
  dt_ = chooseTimeStep(requestedDt, dtCrit_, cfg_.dtSafety).dt;
}

// Halo and skin from the particles present, expected counts, first rebuild.
void DemSystem::prepare() {
  MPI_Comm comm = dec_.comm();
  double loc[2] = {0, maxBondLen_}, glob[2];
  for (int i = 0; i < P_.nlocal; ++i) loc[0] = std::max(loc[0], P_.r[i]);
  MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_MAX, comm);
  rmax_ = glob[0];
  const double maxBond = glob[1];
  skin_ = cfg_.skin >= 0 ? cfg_.skin : 0.2 * rmax_;
  const bool interact = (cfg_.bonds && !bonds_.bonds.empty()) || cfg_.contacts || maxBond > 0;
  halo_ = interact ? std::max(2 * rmax_, 1.1 * maxBond) + skin_ : 0.0;
  for (int d = 0; d < 3 && halo_ > 0; ++d) {
    const auto &c = dec_.cuts(d);
    if (dec_.procs()[d] > 1)
      for (size_t p = 0; p + 1 < c.size(); ++p)
        if (c[p + 1] - c[p] < halo_)
          throw std::invalid_argument("DEM: a rank's box is " + std::to_string(c[p + 1] - c[p]) + " m wide in direction " +
                                      std::to_string(d) + ", less than the particle halo " + std::to_string(halo_) +
                                      " m: use fewer ranks in that direction");
    if (dec_.periodic(d) && dec_.length()[d] < 2 * halo_)
      throw std::invalid_argument("DEM: periodic length in direction " + std::to_string(d) +
                                  " is below twice the particle halo " + std::to_string(halo_) + " m");
  }
  // Expected global counts for the exchange checks (a bond counts where its lower-gid end lives).
  {
    std::unordered_set<int64_t> mine(P_.gid.begin(), P_.gid.begin() + P_.nlocal);
    long l[2] = {P_.nlocal, 0}, g[2];
    for (const Bond &b : bonds_.bonds) l[1] += mine.count(b.ga) ? 1 : 0;
    MPI_Allreduce(l, g, 2, MPI_LONG, MPI_SUM, comm);
    expectParticles_ = g[0];
    expectBonds_ = g[1];
  }
  setUp_ = true;
  rebuild();
  if (!spanKnown_) {
    // The exclusion span from the chains as built: bonds within a fibre, and spheres of
    // one fibre that overlap or touch (the contact list reported those it saw).
    long span = 0;
    for (const Bond &b : bonds_.bonds)
      if (P_.fibre[b.ia] >= 0 && P_.fibre[b.ia] == P_.fibre[b.ib]) span = std::max(span, (long)(b.gb - b.ga));
    span = std::max(span, builtOverlapSpan_);
    MPI_Allreduce(MPI_IN_PLACE, &span, 1, MPI_LONG, MPI_MAX, comm);
    spanKnown_ = true;
    if (span != exclusionSpan_) {
      exclusionSpan_ = span;
      if (cfg_.contacts) pairs_.build(P_, skin_, cfg_.bonds ? &bonds_ : nullptr, HistoryMap{}, exclusionSpan_);
    }
  }
}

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

size_t DemState::particleBytes(int nwall) {
  return (Particles::packedSize(nwall) + sizeof(double) - 1) / sizeof(double) * sizeof(double);
}

DemState DemSystem::saveState() const {
  DemState s;
  s.step = step_;
  s.time = time_;
  s.dt = dt_;
  s.particleRecordBytes = DemState::particleBytes(P_.nwall);
  MPI_Allreduce(&maxBondLen_, &s.maxBondLength, 1, MPI_DOUBLE, MPI_MAX, dec_.comm());
  s.contactExclusionSpan = exclusionSpan_;
  const size_t rec = DemState::particleBytes(P_.nwall);
  std::unordered_set<int64_t> mine;
  for (int i = 0; i < P_.nlocal; ++i) {
    const size_t at = s.particles.size();
    P_.pack(i, s.particles);
    if (s.particles.size() - at != Particles::packedSize(P_.nwall))
      throw std::logic_error("Particles::packedSize disagrees with Particles::pack");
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
  const size_t rec = DemState::particleBytes(P_.nwall);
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
    P_.unpackLocal(p);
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
  maxBondLen_ = all.maxBondLength;
  exclusionSpan_ = all.contactExclusionSpan;
  spanKnown_ = true;
  step_ = all.step;
  time_ = all.time;
  prepare();
  dtCrit_ = computeCriticalTimeStep();
  if (!keepSavedDt) {
    dt_ = chooseTimeStep(requestedDt, dtCrit_, cfg_.dtSafety).dt;
    // The same request recomputed (the critical step moves with the geometry
    // at round-off level): keep the saved step so the run continues exactly.
    if (all.dt > 0 && std::fabs(dt_ / all.dt - 1) < 1e-6) dt_ = all.dt;
    return;
  }
  if (!(all.dt > 0) || all.dt > dtCrit_ * (1 + 1e-12))
    throw std::invalid_argument("DEM state: saved time step " + std::to_string(all.dt) +
                                " s is not below the critical step " + std::to_string(dtCrit_) + " s of this system");
  dt_ = all.dt;
}

void DemSystem::rebuild() {
  const Events &ev = events();
  const int me = dec_.rank();
  PetscLogEventBegin(ev.migrate, 0, 0, 0, 0);
  HistoryMap hist;
  if (cfg_.contacts) pairs_.collectHistory(P_, hist);
  if (!restoredHistory_.empty()) {
    hist.insert(restoredHistory_.begin(), restoredHistory_.end());
    restoredHistory_.clear();
  }
  // Wrap into the periodic box and find the owners of particles that left.
  std::map<int, std::vector<char>> partBuf, bondBuf, histBuf;
  std::map<int, int> npart, nbond, nhist;
  std::unordered_map<int64_t, int> departing;
  int keep = 0;
  const int nl = P_.nlocal;
  P_.clearGhosts();
  for (int i = 0; i < nl; ++i) {
    dec_.wrap(&P_.x[i].x);
    const int dest = dec_.ownerOf(&P_.x[i].x);
    if (dest != me) {
      P_.pack(i, partBuf[dest]);
      ++npart[dest];
      ++migrated_;
      departing[P_.gid[i]] = dest;
    } else {
      P_.moveLocal(keep++, i);
    }
  }
  P_.resizeLocal(keep);
  if (!departing.empty()) {
    // Bond and contact records travel with each departing end.
    for (const Bond &b : bonds_.bonds) {
      if (b.broken) continue;
      int da = -1;
      for (int64_t g : {b.ga, b.gb}) {
        auto it = departing.find(g);
        if (it == departing.end() || it->second == da) continue;
        da = it->second;
        BondStore::packRecord(b, bondBuf[da]);
        ++nbond[da];
      }
    }
    for (const auto &kv : hist) {
      int da = -1;
      for (int64_t g : {kv.first.a, kv.first.b}) {
        auto it = departing.find(g);
        if (it == departing.end() || it->second == da) continue;
        da = it->second;
        auto &hb = histBuf[da];
        put(hb, kv.first.a);
        put(hb, kv.first.b);
        put(hb, kv.second);
        ++nhist[da];
      }
    }
  }
  std::map<int, std::vector<char>> out;
  for (auto &kv : partBuf) {
    const int d = kv.first;
    auto &o = out[d];
    put(o, npart[d]);
    o.insert(o.end(), kv.second.begin(), kv.second.end());
    put(o, nbond[d]);
    o.insert(o.end(), bondBuf[d].begin(), bondBuf[d].end());
    put(o, nhist[d]);
    o.insert(o.end(), histBuf[d].begin(), histBuf[d].end());
  }
  auto in = ex_.sparse(out);
  if (!in.empty()) {
    std::unordered_set<PairKey, PairKeyHash> have;
    for (const Bond &b : bonds_.bonds) have.insert(PairKey(b.ga, b.gb));
    for (auto &msg : in) {
      const char *p = msg.second.data();
      const int np = get<int>(p);
      for (int k = 0; k < np; ++k) P_.unpackLocal(p);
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
  std::unordered_map<int64_t, int> index;
  index.reserve(2 * (size_t)P_.nlocal + 16);
  for (int i = 0; i < P_.nlocal; ++i) index.emplace(P_.gid[i], i);
  bonds_.prune(index);
  for (int i = 0; i < P_.nlocal; ++i) P_.x0[i] = P_.x[i];
  PetscLogEventEnd(ev.migrate, 0, 0, 0, 0);

  PetscLogEventBegin(ev.halo, 0, 0, 0, 0);
  ex_.buildHalo(P_, halo_);
  PetscLogEventEnd(ev.halo, 0, 0, 0, 0);

  PetscLogEventBegin(ev.neighbour, 0, 0, 0, 0);
  for (int g = P_.nlocal; g < P_.size(); ++g) index.emplace(P_.gid[g], g);
  bonds_.resolve(P_, index, cfg_.bond);
  bonds_.buildGather(P_);
  if (cfg_.contacts) {
    const long seen = pairs_.build(P_, skin_, cfg_.bonds ? &bonds_ : nullptr, hist, exclusionSpan_);
    if (!spanKnown_) builtOverlapSpan_ = std::max(builtOverlapSpan_, seen);
  }
  PetscLogEventEnd(ev.neighbour, 0, 0, 0, 0);
  ++rebuilds_;
  sinceRebuild_ = 0;
  brokeSinceRebuild_ = false;
  if (cfg_.checkCounts) checkCounts();
}

void DemSystem::checkCounts() {
  long l[3] = {P_.nlocal, bonds_.ownedIntact(P_), brokenOwnedSinceCheck_}, g[3];
  MPI_Allreduce(l, g, 3, MPI_LONG, MPI_SUM, dec_.comm());
  brokenOwnedSinceCheck_ = 0;
  expectBonds_ -= g[2];
  if (g[0] != expectParticles_ || g[1] != expectBonds_)
    throw std::runtime_error("DEM exchange check failed at step " + std::to_string(step_) + ": " +
                             std::to_string(g[0]) + " particles (expected " + std::to_string(expectParticles_) + "), " +
                             std::to_string(g[1]) + " bonds (expected " + std::to_string(expectBonds_) + ")");
}

void DemSystem::step() {
  if (!setUp_) throw std::logic_error("DemSystem::step before setup");
  const Events &ev = events();
  if (cfg_.motion) {
    PetscLogEventBegin(ev.integrate, 0, 0, 0, 0);
    integrateFirst();
    PetscLogEventEnd(ev.integrate, 0, 0, 0, 0);
  }
  ++sinceRebuild_;
  double l[2] = {maxDisp2_, brokeSinceRebuild_ ? 1.0 : 0.0}, g[2];
  MPI_Allreduce(l, g, 2, MPI_DOUBLE, MPI_MAX, dec_.comm());
  const double half = 0.5 * skin_;
  if (g[0] > half * half || g[1] > 0 || (cfg_.rebuildEvery > 0 && sinceRebuild_ >= cfg_.rebuildEvery)) {
    rebuild();
  } else {
    PetscLogEventBegin(ev.halo, 0, 0, 0, 0);
    ex_.forward(P_);
    PetscLogEventEnd(ev.halo, 0, 0, 0, 0);
  }
  computeForces(dt_);
  if (cfg_.motion) {
    PetscLogEventBegin(ev.integrate, 0, 0, 0, 0);
    integrateSecond();
    PetscLogEventEnd(ev.integrate, 0, 0, 0, 0);
  }
  ++step_;
  time_ += dt_;
  if (recordParts_) partsStep_ = step_;
}

void DemSystem::computeForces(double dt) {
  const Events &ev = events();
  PetscLogEventBegin(ev.forces, 0, 0, 0, 0);
  for (auto &h : hooks_) h(*this);
  const int nl = P_.nlocal;
  if (cfg_.bonds) {
    const V3 *x = P_.x.data(), *v = P_.v.data(), *w = P_.w.data();
    const MinImage mi = mi_;
    const BondParams bp = cfg_.bond;
    const bool brk = cfg_.breakage;
    for (Bond &b : bonds_.bonds) {
      if (b.broken) continue;
      if (updateBond(b, x, v, w, mi, bp, dt, brk)) {
        brokeSinceRebuild_ = true;
        if (b.ia < nl) {
          ++brokenOwnedSinceCheck_;
          broken_.push_back({b.ga, b.gb, step_ + 1});
        }
      }
    }
  }
  if (cfg_.contacts) pairs_.compute(P_, mi_, law_, dt);
  const Bond *bd = bonds_.bonds.data();
  const int *bs = bonds_.start.data(), *be = bonds_.entry.data();
  const int *cs = pairs_.start.data(), *ce = pairs_.entry.data();
  const V3 *cF = pairs_.Fb.data(), *cTa = pairs_.Ta.data(), *cTb = pairs_.Tb.data();
  const int nwall = (int)wallDim_.size();
  const double alpha = cfg_.dampingCoefficient;
  const bool rec = recordParts_;
  if (rec) {
    bondForce_.assign(nl, V3{});
    contactForce_.assign(nl, V3{});
  }
  for (int i = 0; i < nl; ++i) {
    V3 F{}, T{};
    if (cfg_.bonds)
      for (int e = bs[i]; e < bs[i + 1]; ++e) {
        const Bond &b = bd[be[e] >> 1];
        if (be[e] & 1) { F += b.Fb; T += b.Tb; }
        else { F -= b.Fb; T += b.Ta; }
      }
    if (rec) bondForce_[i] = F;
    if (cfg_.contacts) {
      for (int e = cs[i]; e < cs[i + 1]; ++e) {
        const int k = ce[e] >> 1;
        if (ce[e] & 1) { F += cF[k]; T += cTb[k]; }
        else { F -= cF[k]; T += cTa[k]; }
      }
      for (int wl = 0; wl < nwall; ++wl) {
        const int d = wallDim_[wl];
        const double gap = wallSide_[wl] ? dec_.length()[d] - P_.x[i][d] : P_.x[i][d];
        V3 &s = *reinterpret_cast<V3 *>(&P_.wallShear[((size_t)i * nwall + wl) * 3]);
        const double delta = P_.r[i] - gap;
        if (delta <= 0) { s = V3{}; continue; }
        V3 n{};
        n[d] = wallSide_[wl] ? -1.0 : 1.0; // from the wall into the particle
        const V3 arm = (-(P_.r[i] - delta)) * n;
        const V3 vrel = P_.v[i] + cross(P_.w[i], arm);
        const V3 Fw = law_.force(n, delta, P_.r[i], std::sqrt(P_.m[i]), vrel, s, dt);
        F += Fw;
        T += cross(arm, Fw);
      }
    }
    if (rec) contactForce_[i] = F - bondForce_[i];
    F += P_.fext[i];
    if (cfg_.gravity) F += P_.m[i] * cfg_.gravityAccel;
    if (cfg_.damping) {
      // Potyondy-Cundall local damping: opposes the velocity, scales with the unbalanced force.
      for (int c = 0; c < 3; ++c) {
        F[c] -= alpha * std::fabs(F[c]) * sgn(P_.v[i][c]);
        T[c] -= alpha * std::fabs(T[c]) * sgn(P_.w[i][c]);
      }
    }
    P_.f[i] = F;
    P_.t[i] = T;
  }
  PetscLogEventEnd(ev.forces, 0, 0, 0, 0);
}

namespace {
// q <- exp(w dt / 2) q (space-frame spin). The half angle per step is tiny, so a
// series (error th^6/720) replaces sin/cos, and one Newton step renormalises.
inline void turn(Quat &q, const V3 &w, double dt) {
  const double th2 = 0.25 * norm2(w) * dt * dt;
  if (th2 == 0) return;
  double c, sc; // cos(th), sin(th)/th
  if (th2 < 1e-4) {
    c = 1 - th2 * (0.5 - th2 * (1.0 / 24));
    sc = 1 - th2 * (1.0 / 6 - th2 * (1.0 / 120));
  } else {
    const double th = std::sqrt(th2);
    c = std::cos(th);
    sc = std::sin(th) / th;
  }
  const double s = 0.5 * dt * sc;
  const double dx = s * w.x, dy = s * w.y, dz = s * w.z;
  const Quat o = q;
  q[0] = c * o[0] - dx * o[1] - dy * o[2] - dz * o[3];
  q[1] = c * o[1] + dx * o[0] + dy * o[3] - dz * o[2];
  q[2] = c * o[2] - dx * o[3] + dy * o[0] + dz * o[1];
  q[3] = c * o[3] + dx * o[2] - dy * o[1] + dz * o[0];
  const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  const double k = 1.5 - 0.5 * n2;
  for (double &e : q) e *= k;
}
} // namespace

void DemSystem::integrateFirst() {
  const int nl = P_.nlocal;
  const double h = 0.5 * dt_, dt = dt_;
  double md2 = 0;
  V3 *x = P_.x.data(), *v = P_.v.data(), *w = P_.w.data();
  const V3 *f = P_.f.data(), *t = P_.t.data(), *x0 = P_.x0.data();
  const double *im = P_.invm.data(), *iI = P_.invI.data();
  const uint8_t *flags = P_.flags.data();
  const bool orient = cfg_.trackOrientation;
  for (int i = 0; i < nl; ++i) {
    const uint8_t fl = flags[i];
    if (fl == 0) {
      v[i] += (h * im[i]) * f[i];
      w[i] += (h * iI[i]) * t[i];
    } else {
      if (fl & Prescribed) v[i] = P_.vpres[i];
      else
        for (int c = 0; c < 3; ++c) v[i][c] = (fl & (1 << c)) ? 0.0 : v[i][c] + h * im[i] * f[i][c];
      if (fl & FixRot) w[i] = V3{};
      else w[i] += (h * iI[i]) * t[i];
    }
    x[i] += dt * v[i];
    if (orient) turn(P_.q[i], w[i], dt);
    md2 = std::max(md2, norm2(x[i] - x0[i]));
  }
  maxDisp2_ = md2;
}

void DemSystem::integrateSecond() {
  const int nl = P_.nlocal;
  const double h = 0.5 * dt_;
  V3 *v = P_.v.data(), *w = P_.w.data();
  const V3 *f = P_.f.data(), *t = P_.t.data();
  const double *im = P_.invm.data(), *iI = P_.invI.data();
  const uint8_t *flags = P_.flags.data();
  for (int i = 0; i < nl; ++i) {
    const uint8_t fl = flags[i];
    if (fl == 0) {
      v[i] += (h * im[i]) * f[i];
      w[i] += (h * iI[i]) * t[i];
      continue;
    }
    if (!(fl & Prescribed))
      for (int c = 0; c < 3; ++c) v[i][c] = (fl & (1 << c)) ? 0.0 : v[i][c] + h * im[i] * f[i][c];
    if (!(fl & FixRot)) w[i] += (h * iI[i]) * t[i];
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
    for (int i = 0; i < nl; ++i) dtc = std::min(dtc, law_.criticalStep(P_.m[i], P_.r[i]));
  double g;
  MPI_Allreduce(&dtc, &g, 1, MPI_DOUBLE, MPI_MIN, dec_.comm());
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
  MPI_Allreduce(l, g, 3, MPI_DOUBLE, MPI_SUM, dec_.comm());
  return {g[0], g[1], g[2]};
}

GlobalCounts DemSystem::counts() const {
  long l[2] = {P_.nlocal, bonds_.ownedIntact(P_)}, g[2];
  MPI_Allreduce(l, g, 2, MPI_LONG, MPI_SUM, dec_.comm());
  return {g[0], g[1]};
}

double DemSystem::maxSpeed() const {
  double l = 0, g;
  for (int i = 0; i < P_.nlocal; ++i) l = std::max(l, norm2(P_.v[i]));
  MPI_Allreduce(&l, &g, 1, MPI_DOUBLE, MPI_MAX, dec_.comm());
  return std::sqrt(g);
}

std::vector<ParticleState> DemSystem::gatherState(int root) const {
  MPI_Comm comm = dec_.comm();
  std::vector<ParticleState> mine(P_.nlocal);
  for (int i = 0; i < P_.nlocal; ++i) mine[i] = {P_.gid[i], P_.x[i], P_.v[i], P_.w[i], P_.f[i]};
  const int bytes = (int)(mine.size() * sizeof(ParticleState));
  std::vector<int> counts(dec_.size()), displs(dec_.size());
  MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm);
  std::vector<ParticleState> all;
  if (dec_.rank() == root) {
    int tot = 0;
    for (int r = 0; r < dec_.size(); ++r) { displs[r] = tot; tot += counts[r]; }
    all.resize(tot / sizeof(ParticleState));
  }
  MPI_Gatherv(mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, root, comm);
  std::sort(all.begin(), all.end(), [](const ParticleState &a, const ParticleState &b) { return a.gid < b.gid; });
  return all;
}

std::vector<BrokenBondEvent> DemSystem::gatherBroken(int root) const {
  MPI_Comm comm = dec_.comm();
  const int bytes = (int)(broken_.size() * sizeof(BrokenBondEvent));
  std::vector<int> counts(dec_.size()), displs(dec_.size());
  MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm);
  std::vector<BrokenBondEvent> all;
  if (dec_.rank() == root) {
    int tot = 0;
    for (int r = 0; r < dec_.size(); ++r) { displs[r] = tot; tot += counts[r]; }
    all.resize(tot / sizeof(BrokenBondEvent));
  }
  MPI_Gatherv(broken_.data(), bytes, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, root, comm);
  std::sort(all.begin(), all.end(), [](const BrokenBondEvent &a, const BrokenBondEvent &b) {
    return std::tie(a.step, a.ga, a.gb) < std::tie(b.step, b.ga, b.gb);
  });
  return all;
}

} // namespace dem
