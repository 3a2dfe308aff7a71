#pragma once
// The fluid of a channel scene, built once by every scene that solves one: the grid (4
// unknowns per cell), its medium and the flow solver with the uniform superficial inlet
// velocity -inlet_velocity; then, once the medium is filled, the solver's preparation.
#include "app/FluidOptions.h"
#include "app/Scene.h"
#include <memory>

namespace app {

void buildChannelFluid(MPI_Comm comm, const FluidSetup &set, std::unique_ptr<mesh::Grid> &grid,
                       std::unique_ptr<fvm::Medium> &medium, std::unique_ptr<fvm::FlowSolver> &solver);
// Prepares the solver for the filled medium in the flow stage and logs its preconditioners.
void prepareChannelFluid(const RunContext &ctx, fvm::FlowSolver &solver, fvm::Medium &medium);

} // namespace app
