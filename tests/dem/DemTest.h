#pragma once
// The DEM tests' assertions, on the one checker of the compiled tests
// (tests/common/Checker.h). Their checks may be made by one rank alone (rank 0
// comparing against a serial run), so they are local checks, agreed by finish().
#include "../common/Checker.h"
#include <cmath>
#include <cstdio>
#include <string>

namespace demtest {

inline testing_common::Checker &checker() {
  static testing_common::Checker c;
  return c;
}
inline int rank() { int r; MPI_Comm_rank(PETSC_COMM_WORLD, &r); return r; }
// `what` as literal text inside a printf format.
inline std::string literal(const char *what) {
  std::string s;
  for (const char *c = what; *c; ++c) s += *c == '%' ? std::string("%%") : std::string(1, *c);
  return s;
}

// |measured/expected - 1| <= tol (and measured finite).
inline void checkRel(const char *what, double measured, double expected, double tol) {
  const double err = std::fabs(measured / expected - 1);
  if (rank() != 0) {
    if (!(err <= tol && std::isfinite(measured))) ++checker().failures;
    return;
  }
  char tail[96];
  std::snprintf(tail, sizeof tail, " (relative error %.3e, tolerance %.1e)", err, tol);
  const std::string fmt = literal(what) + ": measured %.9g, expected %.9g" + tail;
  checker().local(err <= tol && std::isfinite(measured), fmt.c_str(), measured, expected);
}
inline void checkLess(const char *what, double value, double limit) {
  const bool ok = value < limit && std::isfinite(value);
  if (rank() != 0) {
    if (!ok) ++checker().failures;
    return;
  }
  checker().local(ok, (literal(what) + ": %.6g < %.6g").c_str(), value, limit);
}
inline void checkTrue(const char *what, bool cond) {
  if (rank() != 0) {
    if (!cond) ++checker().failures;
    return;
  }
  checker().local(cond, (literal(what) + " (%.0f, want %.0f)").c_str(), cond ? 1.0 : 0.0, 1.0);
}
// Collective.
inline int finish() { return checker().finish(); }

} // namespace demtest
