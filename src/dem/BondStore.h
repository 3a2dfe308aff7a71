#pragma once
// The bonds this rank computes: every bond with at least one owned end. A bond
// whose ends live on two ranks is held by both, computed identically on both
// from bit-identical inputs (the "owner" for counting and output is the rank
// that owns the lower-gid end, ga). Records travel with migrating particles.
#include "dem/Bond.h"
#include <unordered_map>
#include <vector>

namespace dem {

class BondStore {
public:
  std::vector<Bond> bonds;
  // Per local particle: bond entries 2k (particle is end a) or 2k+1 (end b),
  // sorted by the partner's gid so forces are summed in a decomposition-independent order.
  std::vector<int> start, entry;

  // Resolves ia/ib from gids (locals preferred over ghost images). Throws if an
  // end is neither local nor ghost (bond longer than the halo).
  void resolve(const Particles &P, const std::unordered_map<int64_t, int> &index, const BondParams &bp);
  void buildGather(const Particles &P);
  // Is local particle i bonded (intact) to the particle with gid g?
  bool bondedTo(int i, int64_t g) const {
    for (int e = start[i]; e < start[i + 1]; ++e) {
      const Bond &b = bonds[entry[e] >> 1];
      if (!b.broken && ((entry[e] & 1) ? b.ga : b.gb) == g) return true;
    }
    return false;
  }
  // Intact bonds whose lower-gid end is local.
  long ownedIntact(const Particles &P) const;
  // Removes broken bonds and bonds without a local end (by gid set).
  void prune(const std::unordered_map<int64_t, int> &localIndex);

  static void packRecord(const Bond &b, std::vector<char> &buf);
  static Bond unpackRecord(const char *&p);
};

} // namespace dem
