// The force evaluation of a DEM step: bonds, contact pairs, walls, external force,
// gravity and local damping, summed per particle in partner-gid order.
#include "dem/DemEvents.h"
#include "dem/DemSystem.h"
#include <cmath>

namespace dem {

namespace {
inline double sgn(double v) { return (v > 0) - (v < 0); }
} // namespace

// Bond forces at the current state; a bond that breaks is recorded where its lower-gid end lives.
void DemSystem::updateBonds(double dt) {
  const int nl = P_.nlocal;
  const V3 *x = P_.x.data(), *v = P_.v.data(), *w = P_.w.data();
  const MinImage mi = mi_;
  const BondParams bp = cfg_.bond;
  const bool brk = cfg_.breakage;
  for (Bond &b : bonds_.bonds) {
    if (b.broken) continue;
    if (updateBond(b, x, v, w, mi, bp, dt, brk)) {
      lists_.brokeSinceRebuild = true;
      if (b.ia < nl) {
        ++expect_.brokenOwnedSinceCheck;
        broken_.push_back({b.ga, b.gb, clock_.step + 1});
      }
    }
  }
}

void DemSystem::computeForces(double dt) {
  EventScope scope(demEvents().forces);
  for (auto &h : hooks_) h(*this);
  const int nl = P_.nlocal;
  if (cfg_.bonds) updateBonds(dt);
  if (cfg_.contacts) law_->computePairs(pairs_, P_, mi_, dt);
  const Bond *bd = bonds_.bonds.data();
  const int *bs = bonds_.start.data(), *be = bonds_.entry.data();
  const int *cs = pairs_.start.data(), *ce = pairs_.entry.data();
  const V3 *cF = pairs_.Fb.data(), *cTa = pairs_.Ta.data(), *cTb = pairs_.Tb.data();
  const double alpha = cfg_.dampingCoefficient;
  const bool rec = parts_.record, walls = walls_.count() > 0;
  if (rec) {
    parts_.bond.assign(nl, V3{});
    parts_.contact.assign(nl, V3{});
  }
  for (int i = 0; i < nl; ++i) {
    V3 F{}, T{};
    if (cfg_.bonds)
      for (int e = bs[i]; e < bs[i + 1]; ++e) {
        const Bond &b = bd[be[e] >> 1];
        if (be[e] & 1) { F += b.Fb; T += b.Tb; }
        else { F -= b.Fb; T += b.Ta; }
      }
    if (rec) parts_.bond[i] = F;
    if (cfg_.contacts) {
      for (int e = cs[i]; e < cs[i + 1]; ++e) {
        const int k = ce[e] >> 1;
        if (ce[e] & 1) { F += cF[k]; T += cTb[k]; }
        else { F -= cF[k]; T += cTa[k]; }
      }
      if (walls) walls_.add(P_, i, *law_, dt, F, T);
    }
    if (rec) parts_.contact[i] = F - parts_.bond[i];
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
}

} // namespace dem
