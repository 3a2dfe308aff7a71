#include "app/FluidOptions.h"
#include "app/Output.h"
#include "sys/PetscError.h"
#include <cstdio>
#include <cstdlib>

namespace app {

void FluidSetup::read(OptionReader &opt, const mesh::GridSpec &def) {
  opt.group("Domain and fluid grid");
  grid.length = opt.real3("-domain_size", def.length, "m", "fluid box Lx,Ly,Lz; flow along +x", 0.0, true);
  const char *gname[3] = {"-da_grid_x", "-da_grid_y", "-da_grid_z"};
  const char *gpro[3] = {"-da_processors_x", "-da_processors_y", "-da_processors_z"};
  for (int d = 0; d < 3; ++d) {
    grid.cells[d] = opt.integer(gname[d], def.cells[d], "fluid cells in this direction", 1);
    grid.procs[d] = opt.integer(gpro[d], PETSC_DECIDE, "ranks in this direction (PETSC_DECIDE = -1)", -1);
    if (grid.procs[d] == 0) throw InputError(std::string(gpro[d]) + " must be >= 1 (or -1 to let PETSc decide)");
  }
  if (!opt.helpOnly()) {
    // A box outside 1 um - 1 km is a units mistake (mm for m), and its coefficients
    // (mu / h^2) leave the range the solvers are scaled for: hypre's setup hung at 1e300 m.
    static const char *axis = "xyz";
    for (int d = 0; d < 3; ++d)
      if (grid.length[d] < kMinDomainLength || grid.length[d] > kMaxDomainLength) {
        char b[200];
        std::snprintf(b, sizeof b, "-domain_size: L%c = %g m is outside [%g, %g] m (the box is in metres)", axis[d],
                      grid.length[d], kMinDomainLength, kMaxDomainLength);
        throw InputError(b);
      }
    // Every field's global size must fit PETSc's index type (the medium has the most dof).
    const double cells = (double)grid.cells[0] * grid.cells[1] * grid.cells[2];
    const double maxCells = (double)PETSC_MAX_INT / kMaxFieldDof;
    if (cells > maxCells) {
      char b[240];
      std::snprintf(b, sizeof b,
                    "-da_grid_x/y/z: %d x %d x %d = %.4g cells; with %d-byte PETSc indices a field of %d values per "
                    "cell allows at most %.4g",
                    grid.cells[0], grid.cells[1], grid.cells[2], cells, (int)sizeof(PetscInt), kMaxFieldDof, maxCells);
      throw InputError(b);
    }
  }
  // Explicit DMDA ownership ranges (PETSc has no command-line option for them).
  const char *oname[3] = {"-da_ownership_x", "-da_ownership_y", "-da_ownership_z"};
  int worldSize = 1;
  sys::petscCheck(MPI_Comm_size(PETSC_COMM_WORLD, &worldSize), "MPI_Comm_size");
  long rankProduct = 1;
  bool anyOwnership = false;
  for (int d = 0; d < 3; ++d) {
    const auto own = opt.list(oname[d], "cells per rank along this direction, comma separated (sum = -da_grid_*; "
                                        "absent: PETSc's even split)");
    grid.ownership[d].clear();
    if (own.empty()) {
      rankProduct *= grid.procs[d] > 0 ? grid.procs[d] : 0;
      continue;
    }
    anyOwnership = true;
    long sum = 0;
    for (const auto &t : own) {
      char *end = nullptr;
      const long v = std::strtol(t.c_str(), &end, 10);
      if (t.empty() || *end || v < 1)
        throw InputError(std::string(oname[d]) + ": '" + t + "' is not a positive cell count");
      grid.ownership[d].push_back((PetscInt)v);
      sum += v;
    }
    if (sum != grid.cells[d])
      throw InputError(std::string(oname[d]) + " sums to " + std::to_string(sum) + " cells, but " + gname[d] + " = " +
                       std::to_string(grid.cells[d]));
    if (grid.procs[d] > 0 && grid.procs[d] != (int)own.size())
      throw InputError(std::string(oname[d]) + " has " + std::to_string(own.size()) + " entries but " + gpro[d] +
                       " = " + std::to_string(grid.procs[d]));
    grid.procs[d] = (int)own.size();
    rankProduct *= grid.procs[d];
  }
  if (!opt.helpOnly() && anyOwnership) {
    // Directions without ranges need -da_processors_* so the rank grid is known.
    for (int d = 0; d < 3; ++d)
      if (grid.ownership[d].empty() && grid.procs[d] <= 0)
        throw InputError(std::string(oname[d]) + " or " + gpro[d] + " is needed with " +
                         (d ? oname[0] : oname[1]) + " (the rank grid must be complete)");
    if (rankProduct != worldSize)
      throw InputError("-da_ownership_*/-da_processors_* describe " + std::to_string(rankProduct) +
                       " ranks, the run has " + std::to_string(worldSize));
  }
  grid.sideY = mesh::parseSideKind(opt.text("-boundary_y", mesh::sideKindName(def.sideY),
                                            "boundary on y = 0 and y = Ly", {"periodic", "slip", "wall"}));
  grid.sideZ = mesh::parseSideKind(opt.text("-boundary_z", mesh::sideKindName(def.sideZ),
                                            "boundary on z = 0 and z = Lz", {"periodic", "slip", "wall"}));
  opt.group("Fluid");
  inletVelocity = opt.real("-inlet_velocity", 0.01, "m/s", "superficial velocity at the inlet x = 0", 0.0);
  fluid.density = opt.real("-fluid_density", 1000.0, "kg/m^3", "fluid density rho_f", 0.0, 1e300, true);
  fluid.viscosity = opt.real("-fluid_viscosity", 1e-3, "Pa s", "dynamic viscosity mu_f", 0.0, 1e300, true);
  fluid.convection = opt.flag("-flow_convection", true, "keep the convective term rho div(n U U)");
  const std::string scheme = opt.text("-flow_convection_scheme", "hybrid",
                                      "hybrid: central where the cell Peclet number <= 2, else upwind; central; "
                                      "central_deferred: central via upwind matrix and deferred correction",
                                      {"hybrid", "central", "central_deferred"});
  fluid.scheme = scheme == "central"            ? fvm::FluidProperties::Convection::Central
                 : scheme == "central_deferred" ? fvm::FluidProperties::Convection::CentralDeferred
                                                : fvm::FluidProperties::Convection::Hybrid;
  opt.group("Flow solver");
  solver.linearRtol = opt.real("-flow_linear_rtol", 1e-8, "", "relative tolerance of each saddle-point solve (a steady solve's last one ends at ||r|| <= rtol ||b||)", 0, 1, true);
  solver.linearMaxIt = opt.integer("-flow_linear_max_it", 500, "iteration cap of each saddle-point solve", 1);
  solver.picardRtol = opt.real("-flow_picard_rtol", 1e-8, "", "steady solve: nonlinear residual target", 0, 1, true);
  solver.picardLinearRtol = opt.real("-flow_picard_linear_rtol", 1e-3, "",
                                     "steady solve: residual reduction asked of each inexact linear solve", 0, 1, true);
  solver.picardMaxIt = opt.integer("-flow_picard_max_it", 50, "steady solve: Picard iteration cap", 1);
  solver.darcyStart = opt.text("-flow_start", "darcy",
                               "steady solve from rest: start from the medium's Darcy state (pressure from the "
                               "Darcy equation, velocities from Darcy's law; potential flow in clear fluid) or from rest",
                               {"darcy", "rest"}) == "darcy";
  solver.cfl = opt.real("-flow_cfl", 0.5, "", "transient solve: time step = cfl * min(h/|u|)", 0, 10, true);
  const std::string schur =
      opt.text("-flow_schur", "brinkman", "Schur complement preconditioner", {"brinkman", "selfp"});
  solver.brinkmanSchur = schur == "brinkman";
  solver.schurConvectionWeight = opt.real("-flow_schur_convection_weight", 1.0, "",
                                          "weight of the Oseen reaction rho n |u| pi/sqrt(L h) (per direction) in the Brinkman Schur preconditioner", 0.0);
  solver.jacobiDominance =
      opt.real("-flow_velocity_jacobi_ratio", 0.5, "",
               "velocity block: point Jacobi instead of AMG when every velocity row's off-diagonal sum is below "
               "this fraction of its diagonal (Darcy-dominated flow); 0: always AMG; -velocity_pc_type wins",
               0.0, 1.0);
  solver.pfmgContrast =
      opt.real("-flow_schur_pfmg_contrast", 10.0, "",
               "Brinkman Schur block: hypre PFMG (structured multigrid) instead of BoomerAMG where the velocity "
               "block is point Jacobi, no side is periodic and the largest ratio of two face coefficients of a "
               "cell is below this; 0: always BoomerAMG; -pressure_pc_type wins",
               0.0);
  solver.directSchur = opt.flag("-flow_schur_direct", true,
                                "with a point-Jacobi velocity block, apply the Schur upper factorisation directly "
                                "(no sub-matrices) instead of through PCFIELDSPLIT");
  if (opt.helpOnly()) return;
  // PETSc's diagonal scaling D A D, D = 1/sqrt|diag A|, leaves D = 0 where the diagonal
  // is 0, as on every continuity row of the saddle point: the scaled system is singular.
  PetscBool dscale = PETSC_FALSE;
  sys::petscCheck(PetscOptionsGetBool(nullptr, nullptr, "-flow_ksp_diagonal_scale", &dscale, nullptr),
                  "PetscOptionsGetBool");
  if (dscale)
    throw InputError("-flow_ksp_diagonal_scale: the continuity rows of the saddle point have a zero diagonal, so "
                     "the scaled system would be singular (the block preconditioner scales each block already)");
  // A geometric pressure multigrid must be able to halve every direction per level.
  char pc[64] = "";
  PetscBool set = PETSC_FALSE;
  sys::petscCheck(PetscOptionsGetString(nullptr, nullptr, "-pressure_pc_type", pc, sizeof pc, &set),
                  "PetscOptionsGetString");
  if (set && std::string(pc) == "pfmg") {
    if (!solver.brinkmanSchur)
      throw InputError("-pressure_pc_type pfmg needs -flow_schur brinkman (its structured matrix is the Brinkman operator)");
    if (grid.sideY == mesh::SideKind::Periodic || grid.sideZ == mesh::SideKind::Periodic)
      throw InputError("-pressure_pc_type pfmg: hypre's structured matrix (PETSc 3.18) has no periodic sides; "
                       "-boundary_y and -boundary_z must be slip or wall");
  }
  if (set && std::string(pc) == "mg") {
    PetscInt levels = 1;
    sys::petscCheck(PetscOptionsGetInt(nullptr, nullptr, "-pressure_pc_mg_levels", &levels, nullptr),
                    "PetscOptionsGetInt");
    const int f = 1 << (levels - 1);
    for (int d = 0; d < 3; ++d)
      if (grid.cells[d] % f != 0 || grid.cells[d] / f < 2)
        throw InputError(std::string(gname[d]) + " = " + std::to_string(grid.cells[d]) +
                         " cannot be coarsened by -pressure_pc_mg_levels " + std::to_string(levels) +
                         ": each grid size must be divisible by " + std::to_string(f) + " and leave >= 2 cells");
    if (!solver.brinkmanSchur)
      throw InputError("-pressure_pc_type mg needs -flow_schur brinkman (selfp has no grid hierarchy)");
  }
}

std::string preconditionerLines(const fvm::FlowSolver &solver) {
  char buf[200];
  if (solver.velocityPreconditioner() == "none")
    std::snprintf(buf, sizeof buf, "  no velocity block: -flow_pc_type acts on the whole saddle point\n");
  else if (solver.velocityOffDiagonal() < 0)
    std::snprintf(buf, sizeof buf, "  velocity block: %s (-velocity_pc_type)\n", solver.velocityPreconditioner().c_str());
  else
    std::snprintf(buf, sizeof buf, "  velocity block: %s (largest off-diagonal/diagonal ratio %.3g; Jacobi below "
                  "-flow_velocity_jacobi_ratio)\n", solver.velocityPreconditioner().c_str(), solver.velocityOffDiagonal());
  std::string line = buf;
  const fvm::BrinkmanSchur *schur = solver.brinkmanSchur();
  if (schur && !schur->innerPreconditioner().empty()) {
    std::snprintf(buf, sizeof buf, "  Schur block inner solve: %s (coefficient contrast %.3g; PFMG below "
                  "-flow_schur_pfmg_contrast with a Jacobi velocity block and no periodic side; "
                  "-pressure_pc_type wins)\n",
                  schur->innerPreconditioner().c_str(), schur->coefficientContrast());
    line += buf;
    if (schur->oseenShare() > 0) {
      std::snprintf(buf, sizeof buf, "  Schur block Oseen term: %s (at most %.2g %% of a face coefficient; kept from %g %%)\n",
                    schur->oseenKept() ? "kept" : "left out", 100 * schur->oseenShare(),
                    100 * fvm::BrinkmanSchur::kOseenNegligible);
      line += buf;
    }
  }
  if (solver.directSchur()) line += "  block preconditioner applied directly, without sub-matrices (-flow_schur_direct)\n";
  return line;
}

std::string pressurePreconditioner(const fvm::FlowSolver &solver) {
  const fvm::BrinkmanSchur *schur = solver.brinkmanSchur();
  if (!schur) return "selfp";
  return schur->innerPreconditioner().empty() ? "none" : schur->innerPreconditioner();
}

std::vector<io::FieldSet> fluidFieldSets(const mesh::Grid &grid, const fvm::FlowSolver &solver,
                                         const fvm::Medium &medium, fvm::CellFields &cells) {
  cells.fill(solver.assembler(), grid, medium, solver.state());
  return {{"velocity", cells.dm3, cells.velocity}, {"pressure", cells.dm1, cells.pressure},
          {"porosity", cells.dm1, cells.porosity}};
}

void writeFluidFields(MPI_Comm comm, const std::string &dir, const mesh::Grid &grid, const fvm::FlowSolver &solver,
                      const fvm::Medium &medium, fvm::CellFields &cells) {
  const auto &g = grid.spec();
  const double L[3] = {g.length[0], g.length[1], g.length[2]};
  const int N[3] = {g.cells[0], g.cells[1], g.cells[2]};
  io::writeFields(comm, dir, "fields", fluidFieldSets(grid, solver, medium, cells), L, N);
}

} // namespace app
