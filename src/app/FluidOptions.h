#pragma once
// Options shared by every scene with a fluid: grid, fluid, solver.
#include "app/Options.h"
#include "fvm/FlowSolver.h"
#include "mesh/Grid.h"

namespace app {

struct FluidSetup {
  mesh::GridSpec grid;
  fvm::FluidProperties fluid;
  fvm::SolverSettings solver;
  double inletVelocity = 0.01;
  // Reads the options; defaults given by the scene.
  void read(OptionReader &opt, const mesh::GridSpec &defGrid);
};

} // namespace app
