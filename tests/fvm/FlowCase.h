#pragma once
// Shared scaffolding for the fluid tests: a grid, a medium, a solver, and a
// tiny assertion tool that agrees across ranks. No particle code here.
#include "fvm/FlowDiagnostics.h"
#include "fvm/FlowSolver.h"
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <petscsys.h>
#include <string>

namespace testing_fp {

struct Checker {
  int failures = 0;
  void check(bool ok, const char *fmt, double measured, double limit) {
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
  // Relative/absolute bound: passes when measured <= limit.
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
  int finish() const {
    int rank;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (!rank) std::printf("%s (%d failure%s)\n", failures ? "FAILED" : "OK", failures, failures == 1 ? "" : "s");
    return failures ? 1 : 0;
  }
};

struct FlowCase {
  std::unique_ptr<mesh::Grid> grid;
  std::unique_ptr<fvm::Medium> medium;
  std::unique_ptr<fvm::FlowSolver> solver;
  FlowCase(const mesh::GridSpec &g, const fvm::FluidProperties &f, const fvm::FlowBoundary &bc,
           fvm::SolverSettings s = {}) {
    grid = std::make_unique<mesh::Grid>(PETSC_COMM_WORLD, g, 4);
    medium = std::make_unique<fvm::Medium>(*grid);
    solver = std::make_unique<fvm::FlowSolver>(*grid, f, bc, s);
  }
};

inline double order(double eCoarse, double eFine, double ratio = 2.0) { return std::log(eCoarse / eFine) / std::log(ratio); }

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

} // namespace testing_fp
