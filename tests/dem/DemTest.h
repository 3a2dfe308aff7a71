#pragma once
// Minimal assertion helpers for the DEM tests (ctest reads the exit code).
#include <petscsys.h>
#include <cmath>
#include <cstdio>
#include <string>

namespace demtest {

inline int &failures() { static int f = 0; return f; }
inline int rank() { int r; MPI_Comm_rank(PETSC_COMM_WORLD, &r); return r; }

// Prints measured vs expected and records a failure if |measured/expected - 1| > tol.
inline void checkRel(const char *what, double measured, double expected, double tol) {
  const double err = std::fabs(measured / expected - 1);
  const bool ok = err <= tol && std::isfinite(measured);
  if (rank() == 0)
    std::printf("%-52s measured %.9g expected %.9g rel.err %.3e (tol %.1e) %s\n", what, measured, expected, err, tol,
                ok ? "ok" : "FAIL");
  if (!ok) ++failures();
}
inline void checkLess(const char *what, double value, double limit) {
  const bool ok = value < limit && std::isfinite(value);
  if (rank() == 0) std::printf("%-52s %.6g < %.6g %s\n", what, value, limit, ok ? "ok" : "FAIL");
  if (!ok) ++failures();
}
inline void checkTrue(const char *what, bool cond) {
  if (rank() == 0) std::printf("%-52s %s\n", what, cond ? "ok" : "FAIL");
  if (!cond) ++failures();
}
inline int finish() {
  int f = failures(), g;
  MPI_Allreduce(&f, &g, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  if (rank() == 0) std::printf("%s\n", g ? "TEST FAILED" : "TEST PASSED");
  return g ? 1 : 0;
}

} // namespace demtest
