#include "app/scenes/ZoneFlow.h"
#include "app/ChannelFluid.h"
#include "sys/PetscError.h"
#include <cmath>

namespace app {

void ZoneFlow::readCommon(OptionReader &opt, const mesh::GridSpec &def) { set_.read(opt, def); }

void ZoneFlow::setup(RunContext &ctx) {
  const double Lx = set_.grid.length[0];
  if (thickness_ > Lx)
    throw InputError("the porous zone (" + fmt(thickness_) + " m thick) does not fit in -domain_size Lx = " + fmt(Lx) +
                     " m");
  buildChannelFluid(ctx.comm, set_, grid_, medium_, solver_);
  cells_ = std::make_unique<fvm::CellFields>(*grid_);
  buildMedium(ctx);
  prepareChannelFluid(ctx, *solver_, *medium_);
}

double ZoneFlow::zoneFraction(PetscInt i) const {
  const double Lx = set_.grid.length[0], h = grid_->h(0), x = grid_->centre(0, i);
  const double a = 0.5 * (Lx - thickness_), b = 0.5 * (Lx + thickness_);
  return std::max(0.0, std::min(x + 0.5 * h, b) - std::max(x - 0.5 * h, a)) / h;
}

void ZoneFlow::buildMedium(RunContext &) {
  double nz, bz;
  zoneCell(nz, bz);
  const double h = grid_->h(0);
  medium_->forEachCell([&](double x, double, double, PetscScalar *v) {
    const double frac = zoneFraction((PetscInt)std::floor(x / h));
    v[fvm::kN] = v[fvm::kNOld] = 1.0 - frac * (1.0 - nz);
    v[fvm::kBeta] = frac * bz;
  });
}

bool ZoneFlow::run(RunContext &ctx, Json &summary, std::string &failure) {
  History hist(ctx.comm, ctx.out.file("history.csv"), {"iteration", "residual", "linear_iterations"});
  const double t0 = MPI_Wtime();
  double prev = 0;
  solver_->setMonitor([&](int it, double res, int lin) {
    hist.row({(double)it, res, (double)lin});
    // Progress: residual and its rate give an estimate of the iterations left.
    const double target = set_.solver.picardRtol, el = MPI_Wtime() - t0;
    std::string eta = "?";
    if (it > 1 && res < prev && res > target) {
      const double left = std::log(res / target) / std::log(prev / res);
      char b[32];
      std::snprintf(b, sizeof b, "%.1f s", left * el / it);
      eta = b;
    } else if (res <= target) eta = "0 s";
    prev = res;
    ctx.say("  picard %2d  residual %.3e  (%d linear iterations)  elapsed %.2f s  left ~%s\n", it, res, lin, el,
            eta.c_str());
  });
  const fvm::SolveReport rep = [&] {
    StageScope stage(ctx.effects, "flow");
    return solver_->solveSteady(*medium_);
  }();
  solver_->setMonitor(nullptr); // it refers to this call's history and counters
  if (rep.darcyStartIterations >= 0)
    ctx.say("  started from the medium's Darcy state (%d pressure iterations; -flow_start)\n", rep.darcyStartIterations);
  else if (rep.darcyStartFailed)
    ctx.say("  the Darcy start's pressure solve did not converge (see -darcy_ksp_monitor, -darcy_ksp_max_it): "
            "started from rest\n");
  if (!rep.converged) {
    failure = rep.reason;
    return false;
  }
  const std::vector<double> pm = fvm::planeMeanPressure(*grid_, solver_->state());
  const double dp = pressureDrop(ctx.comm, pm);
  const double div = fvm::maxDivergence(solver_->assembler(), *grid_, *medium_, solver_->state());
  writeFluidFields(ctx.comm, ctx.out.path(), *grid_, *solver_, *medium_, *cells_);
  summary.set("pressure_drop_Pa", dp)
      .set("inlet_pressure_Pa", fvm::inletPressure(pm))
      .set("picard_iterations", rep.picardIterations)
      .set("linear_iterations", rep.linearIterations)
      .set("darcy_start_iterations", rep.darcyStartIterations)
      .set("velocity_preconditioner", solver_->velocityPreconditioner())
      .set("pressure_preconditioner", pressurePreconditioner(*solver_))
      .set("flow_residual", rep.residual)
      .set("max_divergence_per_s", div)
      .set("superficial_velocity", set_.inletVelocity)
      .set("viscosity", set_.fluid.viscosity);
  results(summary, dp);
  finishRun(ctx, summary, dp);
  return true;
}

// Pressure drop across the zone: plane means interpolated to its two faces (collective).
double ZoneFlow::pressureDrop(MPI_Comm comm, const std::vector<double> &pm) const {
  const double Lx = set_.grid.length[0], h = grid_->h(0);
  // Each face value is extrapolated from the clear fluid on its own side (p is
  // linear there), so the zone's steep gradient never leaks into the estimate.
  const int nx = (int)pm.size();
  const double xa = 0.5 * (Lx - thickness_), xb = 0.5 * (Lx + thickness_);
  auto centre = [&](int i) { return (i + 0.5) * h; };
  auto line = [&](double x0, double p0, double x1, double p1, double x) { return p0 + (p1 - p0) * (x - x0) / (x1 - x0); };
  // Clear planes: no solid anywhere in them (a coupling filter may spread the
  // bundle's solid a block beyond its faces).
  std::vector<double> solid(nx, 0.0);
  {
    const double hx = grid_->h(0);
    medium_->forEachCell([&](double x, double, double, PetscScalar *v) {
      solid[(int)std::floor(x / hx)] = std::max(solid[(int)std::floor(x / hx)], 1.0 - v[fvm::kN]);
    });
    sys::petscCheck(MPI_Allreduce(MPI_IN_PLACE, solid.data(), nx, MPI_DOUBLE, MPI_MAX, comm), "MPI_Allreduce");
  }
  auto clear = [&](int i) { return solid[i] < 1e-12; };
  double pa, pb;
  int iu = (int)std::floor(xa / h + 1e-9) - 1; // last cell fully upstream, and clear
  while (iu >= 0 && !clear(iu)) --iu;
  if (iu < 0) pa = fvm::inletPressure(pm);           // zone starts at the inlet
  else if (iu == 0) pa = line(-0.0, fvm::inletPressure(pm), centre(0), pm[0], xa);
  else pa = line(centre(iu - 1), pm[iu - 1], centre(iu), pm[iu], xa);
  int id = (int)std::ceil(xb / h - 1e-9); // first cell fully downstream, and clear
  while (id < nx && !clear(id)) ++id;
  if (id >= nx) pb = 0.0;                        // zone ends at the outlet, p = 0 there
  else if (id == nx - 1) pb = line(centre(id), pm[id], Lx, 0.0, xb);
  else pb = line(centre(id), pm[id], centre(id + 1), pm[id + 1], xb);
  return pa - pb;
}

} // namespace app
