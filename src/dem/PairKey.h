#pragma once
// Key of a particle pair by global ids (lower first): bond and contact history
// identity that survives migration and re-indexing.
#include <cstdint>
#include <functional>

namespace dem {

struct PairKey {
  int64_t a, b;
  PairKey(int64_t x, int64_t y) : a(x < y ? x : y), b(x < y ? y : x) {}
  bool operator==(const PairKey &o) const { return a == o.a && b == o.b; }
};

struct PairKeyHash {
  size_t operator()(const PairKey &k) const {
    uint64_t h = (uint64_t)k.a * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t)k.b + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    return (size_t)h;
  }
};

} // namespace dem
