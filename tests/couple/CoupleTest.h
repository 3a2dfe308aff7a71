#pragma once
// Scaffolding for the coupling tests: a rank-agreeing checker (PASS/FAIL lines,
// as tests/fvm/FlowCase.h), printing on rank 0, and a deterministic random stream.
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <petscsys.h>

namespace testing_couple {

struct Checker {
  int failures = 0;
  void check(bool ok, const char *fmt, double measured, double limit) {
    // Every rank must agree on the outcome.
    int mine = ok ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
    ok = all == 1;
    int rank;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (!rank) {
      std::printf("%s  ", ok ? "PASS" : "FAIL");
      std::printf(fmt, measured, limit);
      std::printf("\n");
      std::fflush(stdout);
    }
    if (!ok) ++failures;
  }
  void below(const char *what, double measured, double limit) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s: %%.4g <= %%.4g", what);
    check(std::isfinite(measured) && measured <= limit, buf, measured, limit);
  }
  void above(const char *what, double measured, double limit) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s: %%.4g >= %%.4g", what);
    check(std::isfinite(measured) && measured >= limit, buf, measured, limit);
  }
  void equal(const char *what, double measured, double expected) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s: %%.6g == %%.6g", what);
    check(measured == expected, buf, measured, expected);
  }
  int finish() const {
    int rank;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (!rank) std::printf("%s (%d failure%s)\n", failures ? "FAILED" : "OK", failures, failures == 1 ? "" : "s");
    return failures ? 1 : 0;
  }
};

inline void say(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
inline void say(const char *fmt, ...) {
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank) return;
  va_list ap;
  va_start(ap, fmt);
  std::vprintf(fmt, ap);
  va_end(ap);
  std::fflush(stdout);
}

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
