#pragma once
// Verlet pair list with skin, built by cell binning (linear in N), each pair
// once per rank ("half" list over owned particles; a pair with a ghost is
// computed on both ranks involved, from identical inputs). Pairs are stored
// canonically (gid[a] < gid[b]) with their tangential history; forces are
// written per pair and summed per particle in partner-gid order (gather CSR),
// so results do not depend on the decomposition.
#include "dem/BondStore.h"
#include "dem/ContactLaw.h"
#include "dem/MinImage.h"
#include "dem/PairKey.h"
#include "dem/Particles.h"
#include <unordered_map>
#include <vector>

namespace dem {

using HistoryMap = std::unordered_map<PairKey, V3, PairKeyHash>;

class ContactList {
public:
  std::vector<int> a, b;
  std::vector<V3> shear; // tangential spring of the pair
  std::vector<double> Rs, sm; // R* and sqrt(m*) of the pair (static between rebuilds)
  std::vector<V3> Fb, Ta, Tb;
  std::vector<uint8_t> touching;
  std::vector<int> start, entry; // gather CSR over locals: 2k (end a) / 2k+1 (end b)

  // skin: extra reach beyond touching. Excluded pairs never form contacts: bonded
  // pairs (bonds), and pairs of one fibre whose gids differ by at most span (the
  // spheres of a chain that were bonded or overlapped when it was built, DemSystem).
  // Returns the largest gid difference of a same-fibre pair that overlaps now.
  long build(const Particles &P, double skin, const BondStore *bonds, const HistoryMap &hist, long span);
  // History of touching pairs (non-zero spring) for carrying across a rebuild.
  void collectHistory(const Particles &P, HistoryMap &out) const;
  size_t size() const { return a.size(); }

  // Computes all pair forces of the step (dt = 0: no history increment).
  // Pairs out of contact keep a zero force (touching[k] = 0).
  // Law: a ModelForce (ContactLaw::computePairs calls this).
  template <class Law> void compute(const Particles &P, const MinImage &miRef, const Law &lawRef, double dt) {
    // Local copies: the force stores below could alias doubles behind references.
    const Law law = lawRef;
    const MinImage mi = miRef;
    const int np = (int)a.size();
    const V3 *__restrict x = P.x.data(), *__restrict v = P.v.data(), *__restrict w = P.w.data();
    const double *__restrict r = P.r.data(), *__restrict Rsp = Rs.data(), *__restrict smp = sm.data();
    const int *__restrict ap = a.data(), *__restrict bp = b.data();
    V3 *__restrict sh = shear.data(), *__restrict Fp = Fb.data(), *__restrict Tap = Ta.data(), *__restrict Tbp = Tb.data();
    uint8_t *__restrict on = touching.data();
    for (int k = 0; k < np; ++k) {
      const int i = ap[k], j = bp[k];
      const V3 d = mi.delta(x[i], x[j]);
      const double rsq = norm2(d), rs = r[i] + r[j];
      if (rsq >= rs * rs) {
        // Zero the stored force once, when the contact ends, so the gather needs no branch.
        if (on[k]) { sh[k] = V3{}; Fp[k] = Tap[k] = Tbp[k] = V3{}; on[k] = 0; }
        continue;
      }
      on[k] = 1;
      const double len = std::sqrt(rsq);
      const V3 n = (1.0 / len) * d;
      const double delta = rs - len;
      const V3 armA = (r[i] - 0.5 * delta) * n, armB = (-(r[j] - 0.5 * delta)) * n;
      const V3 vrel = (v[j] + cross(w[j], armB)) - (v[i] + cross(w[i], armA));
      const V3 F = law.force(n, delta, Rsp[k], smp[k], vrel, sh[k], dt);
      Fp[k] = F;
      Tap[k] = cross(armA, -F);
      Tbp[k] = cross(armB, F);
    }
  }
};

} // namespace dem
