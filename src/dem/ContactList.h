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
  std::vector<V3> Fb, Ta, Tb;
  std::vector<int> start, entry; // gather CSR over locals: 2k (end a) / 2k+1 (end b)

  // skin: extra reach beyond touching. bonds: bonded pairs are excluded.
  void build(const Particles &P, double skin, const BondStore *bonds, const HistoryMap &hist);
  // History of touching pairs (non-zero spring) for carrying across a rebuild.
  void collectHistory(const Particles &P, HistoryMap &out) const;
  size_t size() const { return a.size(); }

  // Computes all pair forces of the step (dt = 0: no history increment).
  void compute(const Particles &P, const MinImage &mi, const ContactLaw &law, double dt) {
    const int np = (int)a.size();
    const V3 *x = P.x.data(), *v = P.v.data(), *w = P.w.data();
    const double *r = P.r.data(), *m = P.m.data();
    for (int k = 0; k < np; ++k) {
      const int i = a[k], j = b[k];
      const V3 d = mi.delta(x[i], x[j]);
      const double rsq = norm2(d), rs = r[i] + r[j];
      if (rsq >= rs * rs) {
        shear[k] = V3{};
        Fb[k] = Ta[k] = Tb[k] = V3{};
        continue;
      }
      const double len = std::sqrt(rsq);
      const V3 n = (1.0 / len) * d;
      const double delta = rs - len;
      const V3 armA = (r[i] - 0.5 * delta) * n, armB = (-(r[j] - 0.5 * delta)) * n;
      const V3 vrel = (v[j] + cross(w[j], armB)) - (v[i] + cross(w[i], armA));
      const double Rs = r[i] * r[j] / rs, ms = m[i] * m[j] / (m[i] + m[j]);
      const V3 F = law.force(n, delta, Rs, ms, vrel, shear[k], dt);
      Fb[k] = F;
      Ta[k] = cross(armA, -F);
      Tb[k] = cross(armB, F);
    }
  }
};

} // namespace dem
