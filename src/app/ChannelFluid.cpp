#include "app/ChannelFluid.h"

namespace app {

void buildChannelFluid(MPI_Comm comm, const FluidSetup &set, std::unique_ptr<mesh::Grid> &grid,
                       std::unique_ptr<fvm::Medium> &medium, std::unique_ptr<fvm::FlowSolver> &solver) {
  grid = std::make_unique<mesh::Grid>(comm, set.grid, 4);
  medium = std::make_unique<fvm::Medium>(*grid);
  fvm::FlowBoundary bc;
  const double U = set.inletVelocity;
  bc.inletSuperficial = [U](double, double) { return U; };
  solver = std::make_unique<fvm::FlowSolver>(*grid, set.fluid, bc, set.solver);
}

void prepareChannelFluid(const RunContext &ctx, fvm::FlowSolver &solver, fvm::Medium &medium) {
  {
    StageScope stage(ctx.effects, "flow");
    solver.prepare(medium);
  }
  ctx.say("%s", preconditionerLines(solver).c_str());
}

} // namespace app
