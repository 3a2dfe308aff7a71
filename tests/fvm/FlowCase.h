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
#include "../common/Checker.h"
#include <string>

namespace testing_fp {

using testing_common::Checker;
using testing_common::order;
using testing_common::say;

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

// A channel along x with slip sides and a uniform inlet superficial velocity U.
struct SlipChannel {
  mesh::GridSpec g;
  fvm::FlowBoundary bc;
  SlipChannel(const mesh::Int3 &cells, const mesh::Vec3 &length, double U) {
    g.cells = cells;
    g.length = length;
    g.sideY = g.sideZ = mesh::SideKind::Slip;
    bc.inletSuperficial = [U](double, double) { return U; };
  }
};

} // namespace testing_fp
