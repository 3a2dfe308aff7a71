#pragma once
// Scaffolding for the coupling tests: a rank-agreeing checker (PASS/FAIL lines,
// as tests/fvm/FlowCase.h), printing on rank 0, and a deterministic random stream.
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <petscsys.h>
#include "../common/Checker.h"

namespace testing_couple {

using testing_common::Checker;
using testing_common::say;

// SplitMix64: the same stream on every rank and platform.
struct Rng {
  uint64_t s;
  explicit Rng(uint64_t seed) : s(seed) {}
  uint64_t next() {
    uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return (next() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
};

} // namespace testing_couple
