#include "dem/DemSystem.h"
#include "dem/Check.h"
#include "dem/DemEvents.h"
#include "dem/Integrator.h"
#include <algorithm>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace dem {

const DemEvents &demEvents() {
  static DemEvents ev = [] {
    DemEvents e;
    DEM_CHECK(sys::registerEvents("DEM", {{"DEMForces", &e.forces},
                                          {"DEMIntegrate", &e.integrate},
                                          {"DEMMigrate", &e.migrate},
                                          {"DEMHalo", &e.halo},
                                          {"DEMNeighbour", &e.neighbour}}));
    return e;
  }();
  return ev;
}

namespace {
std::array<bool, 3> periodicOf(const mesh::Decomposition &d) { return {d.periodic(0), d.periodic(1), d.periodic(2)}; }
} // namespace

DemSystem::DemSystem(const mesh::Decomposition &decomp, const DemConfig &cfg)
    : dec_(decomp), cfg_(cfg), mi_(periodicOf(decomp), decomp.length()),
      walls_(cfg.walls, periodicOf(decomp), decomp.length()), ex_(decomp) {
  demEvents();
  if (cfg_.contacts) law_ = makeContactLaw(cfg_.contact);
  P_.setWallHistory(walls_.count(), law_ ? law_->historyDoubles() : 0);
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
  if (parts_.record) parts_.step = clock_.step;
  clock_.dtCrit = computeCriticalTimeStep();
  clock_.dt = chooseTimeStep(requestedDt, clock_.dtCrit, cfg_.dtSafety).dt;
}

// Halo and skin from the particles present, expected counts, first rebuild.
void DemSystem::prepare() {
  MPI_Comm comm = dec_.comm();
  double loc[2] = {0, maxBondLen_}, glob[2];
  for (int i = 0; i < P_.nlocal; ++i) loc[0] = std::max(loc[0], P_.r[i]);
  DEM_CHECK(MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_MAX, comm));
  lists_.rmax = glob[0];
  const double maxBond = glob[1];
  lists_.skin = cfg_.skin >= 0 ? cfg_.skin : 0.2 * lists_.rmax;
  const bool interact = (cfg_.bonds && !bonds_.bonds.empty()) || cfg_.contacts || maxBond > 0;
  lists_.halo = interact ? std::max(2 * lists_.rmax, 1.1 * maxBond) + lists_.skin : 0.0;
  checkHalo();
  // Expected global counts for the exchange checks (a bond counts where its lower-gid end lives).
  {
    std::unordered_set<int64_t> mine(P_.gid.begin(), P_.gid.begin() + P_.nlocal);
    long l[2] = {P_.nlocal, 0}, g[2];
    for (const Bond &b : bonds_.bonds) l[1] += mine.count(b.ga) ? 1 : 0;
    DEM_CHECK(MPI_Allreduce(l, g, 2, MPI_LONG, MPI_SUM, comm));
    expect_.particles = g[0];
    expect_.bonds = g[1];
  }
  setUp_ = true;
  rebuild();
  if (!excl_.known) findExclusionSpan();
}

// Every rank's box and every periodic length must hold the halo.
void DemSystem::checkHalo() const {
  const double halo = lists_.halo;
  for (int d = 0; d < 3 && halo > 0; ++d) {
    const auto &c = dec_.cuts(d);
    if (dec_.procs()[d] > 1)
      for (size_t p = 0; p + 1 < c.size(); ++p)
        if (c[p + 1] - c[p] < halo)
          throw std::invalid_argument("DEM: a rank's box is " + std::to_string(c[p + 1] - c[p]) + " m wide in direction " +
                                      std::to_string(d) + ", less than the particle halo " + std::to_string(halo) +
                                      " m: use fewer ranks in that direction");
    if (dec_.periodic(d) && dec_.length()[d] < 2 * halo)
      throw std::invalid_argument("DEM: periodic length in direction " + std::to_string(d) +
                                  " is below twice the particle halo " + std::to_string(halo) + " m");
  }
}

// The exclusion span from the chains as built: bonds within a fibre, and spheres of
// one fibre that overlap or touch (the contact list reported those it saw).
void DemSystem::findExclusionSpan() {
  long span = 0;
  for (const Bond &b : bonds_.bonds)
    if (P_.fibre[b.ia] >= 0 && P_.fibre[b.ia] == P_.fibre[b.ib]) span = std::max(span, (long)(b.gb - b.ga));
  span = std::max(span, excl_.builtOverlap);
  DEM_CHECK(MPI_Allreduce(MPI_IN_PLACE, &span, 1, MPI_LONG, MPI_MAX, dec_.comm()));
  excl_.known = true;
  if (span != excl_.span) {
    excl_.span = span;
    if (cfg_.contacts) pairs_.build(P_, lists_.skin, cfg_.bonds ? &bonds_ : nullptr, HistoryMap{}, excl_.span);
  }
}

void DemSystem::step() {
  if (!setUp_) throw std::logic_error("DemSystem::step before setup");
  const DemEvents &ev = demEvents();
  if (cfg_.motion) {
    EventScope e(ev.integrate);
    lists_.maxDisp2 = integrateFirst(P_, clock_.dt, cfg_.trackOrientation);
  }
  ++lists_.sinceRebuild;
  double l[2] = {lists_.maxDisp2, lists_.brokeSinceRebuild ? 1.0 : 0.0}, g[2];
  DEM_CHECK(MPI_Allreduce(l, g, 2, MPI_DOUBLE, MPI_MAX, dec_.comm()));
  const double half = 0.5 * lists_.skin;
  if (g[0] > half * half || g[1] > 0 || (cfg_.rebuildEvery > 0 && lists_.sinceRebuild >= cfg_.rebuildEvery)) {
    rebuild();
  } else {
    EventScope e(ev.halo);
    ex_.forward(P_);
  }
  computeForces(clock_.dt);
  if (cfg_.motion) {
    EventScope e(ev.integrate);
    integrateSecond(P_, clock_.dt);
  }
  ++clock_.step;
  clock_.time += clock_.dt;
  if (parts_.record) parts_.step = clock_.step;
}

} // namespace dem
