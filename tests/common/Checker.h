#pragma once
// The assertion tool of the compiled tests: PASS/FAIL lines printed by rank 0,
// outcomes agreed by all ranks (so every rank exits with the same code), and a
// rank-0 printf. Shared by the fluid, DEM, coupling and app test programs.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <petscsys.h>

namespace testing_common {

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
  // A check made by one rank alone (a comparison it computed by itself, e.g. against
  // a serial run on rank 0): printed by that rank, agreed by finish().
  void local(bool ok, const char *fmt, double measured, double limit) {
    std::printf("%s  ", ok ? "PASS" : "FAIL");
    std::printf(fmt, measured, limit);
    std::printf("\n");
    std::fflush(stdout);
    if (!ok) ++failures;
  }
  // Collective: every rank returns the same code (1 if any rank saw a failure).
  int finish() const {
    int rank, all = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    MPI_Allreduce(&failures, &all, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
    if (!rank) std::printf("%s (%d failure%s)\n", all ? "FAILED" : "OK", all, all == 1 ? "" : "s");
    return all ? 1 : 0;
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

inline double order(double eCoarse, double eFine, double ratio = 2.0) { return std::log(eCoarse / eFine) / std::log(ratio); }

} // namespace testing_common
