#pragma once
// Options shared by every scene with a fluid: grid, fluid, solver.
#include "app/Options.h"
#include "fvm/FlowDiagnostics.h"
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

// One line for the run log: which velocity-block preconditioner the solver chose, and why.
std::string velocityBlockLine(const fvm::FlowSolver &solver);

// Cell-centred velocity, pressure and porosity of the current state to
// DIR/fields.h5 + fields.xmf (fills `cells` from the state first).
void writeFluidFields(MPI_Comm comm, const std::string &dir, const mesh::Grid &grid, const fvm::FlowSolver &solver,
                      const fvm::Medium &medium, fvm::CellFields &cells);

} // namespace app
