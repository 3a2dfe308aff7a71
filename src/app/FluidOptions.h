#pragma once
// Options shared by every scene with a fluid: grid, fluid, solver.
#include "app/Options.h"
#include "fvm/FlowDiagnostics.h"
#include "fvm/FlowSolver.h"
#include "fvm/Medium.h"
#include "io/FieldFile.h"
#include "mesh/Grid.h"

namespace app {

// The box lengths a run accepts (m), and the most values per cell of any field (the
// medium's), which with PETSc's index type bounds the cell count.
constexpr double kMinDomainLength = 1e-6, kMaxDomainLength = 1e3;
constexpr int kMaxFieldDof = fvm::kMediumDof;

struct FluidSetup {
  mesh::GridSpec grid;
  fvm::FluidProperties fluid;
  fvm::SolverSettings solver;
  double inletVelocity = 0.01;
  // Reads the options; defaults given by the scene.
  void read(OptionReader &opt, const mesh::GridSpec &defGrid);
};

// Lines for the run log: which velocity-block and Schur-block preconditioners the solver
// chose, and why.
std::string preconditionerLines(const fvm::FlowSolver &solver);
// The Schur block's inner PC type chosen at set-up (BrinkmanSchur), "selfp" with
// -flow_schur selfp, "none" without a field split.
std::string pressurePreconditioner(const fvm::FlowSolver &solver);

// Cell-centred velocity, pressure and porosity of the current state (fills `cells`
// from the state first): the fields of fields.h5 and of every fields_series step.
std::vector<io::FieldSet> fluidFieldSets(const mesh::Grid &grid, const fvm::FlowSolver &solver,
                                         const fvm::Medium &medium, fvm::CellFields &cells);
// The same to DIR/fields.h5 + fields.xmf.
void writeFluidFields(MPI_Comm comm, const std::string &dir, const mesh::Grid &grid, const fvm::FlowSolver &solver,
                      const fvm::Medium &medium, fvm::CellFields &cells);

} // namespace app
