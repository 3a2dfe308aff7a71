#include "dem/BondStore.h"
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace dem {

void BondStore::resolve(const Particles &P, const std::unordered_map<int64_t, int> &index, const BondParams &bp) {
  for (Bond &b : bonds) {
    auto ia = index.find(b.ga), ib = index.find(b.gb);
    if (ia == index.end() || ib == index.end())
      throw std::runtime_error("DEM: bond " + std::to_string(b.ga) + "-" + std::to_string(b.gb) +
                               " has an end outside the ghost halo (bond stretched beyond the halo width)");
    b.ia = ia->second;
    b.ib = ib->second;
    bondConstants(b, bp, P.r[b.ia], P.r[b.ib]);
  }
}

void BondStore::buildGather(const Particles &P) {
  const int n = P.nlocal;
  start.assign(n + 1, 0);
  auto localOf = [&](int idx) { return idx < n ? idx : P.origin[idx]; };
  for (const Bond &b : bonds) {
    const int la = localOf(b.ia), lb = localOf(b.ib);
    if (la >= 0) ++start[la + 1];
    if (lb >= 0) ++start[lb + 1];
  }
  for (int i = 0; i < n; ++i) start[i + 1] += start[i];
  entry.assign(start[n], 0);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int k = 0; k < (int)bonds.size(); ++k) {
    const int la = localOf(bonds[k].ia), lb = localOf(bonds[k].ib);
    if (la >= 0) entry[fill[la]++] = 2 * k;
    if (lb >= 0) entry[fill[lb]++] = 2 * k + 1;
  }
  for (int i = 0; i < n; ++i)
    std::sort(entry.begin() + start[i], entry.begin() + start[i + 1], [&](int e1, int e2) {
      const Bond &b1 = bonds[e1 >> 1], &b2 = bonds[e2 >> 1];
      return ((e1 & 1) ? b1.ga : b1.gb) < ((e2 & 1) ? b2.ga : b2.gb);
    });
}

long BondStore::ownedIntact(const Particles &P) const {
  long c = 0;
  for (const Bond &b : bonds)
    if (!b.broken && b.ia >= 0 && b.ia < P.nlocal) ++c;
  return c;
}

void BondStore::prune(const std::unordered_map<int64_t, int> &localIndex) {
  size_t k = 0;
  for (size_t j = 0; j < bonds.size(); ++j) {
    const Bond &b = bonds[j];
    if (b.broken) continue;
    if (!localIndex.count(b.ga) && !localIndex.count(b.gb)) continue;
    bonds[k++] = b;
  }
  bonds.resize(k);
}

void BondStore::packRecord(const Bond &b, std::vector<char> &buf) {
  double d[kBondRecordDoubles];
  std::memcpy(&d[0], &b.ga, 8);
  std::memcpy(&d[1], &b.gb, 8);
  d[2] = b.R;
  d[3] = b.Fn; d[4] = b.Mt;
  d[5] = b.Fs.x; d[6] = b.Fs.y; d[7] = b.Fs.z;
  d[8] = b.Mb.x; d[9] = b.Mb.y; d[10] = b.Mb.z;
  d[11] = b.broken;
  const size_t n = buf.size();
  buf.resize(n + sizeof d);
  std::memcpy(buf.data() + n, d, sizeof d);
}

Bond BondStore::unpackRecord(const char *&p) {
  double d[kBondRecordDoubles];
  std::memcpy(d, p, sizeof d);
  p += sizeof d;
  Bond b;
  std::memcpy(&b.ga, &d[0], 8);
  std::memcpy(&b.gb, &d[1], 8);
  b.R = d[2];
  b.Fn = d[3]; b.Mt = d[4];
  b.Fs = {d[5], d[6], d[7]};
  b.Mb = {d[8], d[9], d[10]};
  b.broken = (uint8_t)d[11];
  return b;
}

} // namespace dem
