// bending: the step loop (the scene is described in BendingScene.h).
#include "app/scenes/BendingScene.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>

namespace app {

bool BendingScene::run(RunContext &ctx, Json &s, std::string &failure) {
  const bool restarted = !restart_.empty();
  History hist(ctx.comm, ctx.out.file("history.csv"), {"time_s", "tip_displacement_m", "mean_tip_displacement_m"},
               restarted ? startTime_ : -1.0);
  tot_ = Totals();
  tot_.wallStart = tot_.wallLast = MPI_Wtime();
  tipDisplacement(ctx.comm, tot_.tipMax, tot_.tipMean);
  if (!hist.continued()) hist.row({timeAt(dem_->stepCount()), tot_.tipMax, tot_.tipMean});
  tot_.fluidSteps = startFluidSteps_;
  // A failed step keeps the last good state: the snapshot of the step before.
  snapshot_->capture(record(tot_.fluidSteps, dem_->stepCount(), timeAt(dem_->stepCount())), solver_->state(),
                     medium_->global(), *dem_);
  tot_.firstStep = dem_->stepCount();
  {
    // The forces at the start: the fluid at the particles (the void fraction of set-up).
    StageScope stage(ctx.effects, "drag");
    coupler_->sampleForces(couple::viewOf(dem_->particles(), &axes_), *solver_, *medium_);
  }
  series_.open(ctx.comm, ctx.out, outInterval_, restarted ? startTime_ : -1.0);
  // A restart continues a series after the checkpoint's time, whose step (written
  // before the checkpoint) it holds already; a series without it (a new output
  // directory, another -output_interval) starts with the restart's state.
  series_.write(timeAt(dem_->stepCount()), seriesSources(), true);
  while (dem_->stepCount() < endStep_)
    if (!fluidStep(ctx, hist, failure)) return false;
  writeFinalState(ctx);
  summarise(ctx, s, beamLoad(ctx.comm));
  return true;
}

// One fluid step, 1-5 of BendingScene.h, and what it writes.
bool BendingScene::fluidStep(RunContext &ctx, History &hist, std::string &failure) {
  const long now = dem_->stepCount(), next = nextBoundary(now);
  const int k = (int)(next - now);
  const double dtFluid = k * dtDem_;
  const bool output = outInterval_ > 0 && (isEvent(next, outInterval_) || next == endStep_);
  ++tot_.fluidSteps;
  {
    // 1: the forces' reaction into the medium.
    StageScope stage(ctx.effects, "drag");
    coupler_->deposit(couple::viewOf(dem_->particles(), &axes_), *medium_);
  }
  // 2: one fluid step.
  const fvm::SolveReport rep = [&] {
    StageScope stage(ctx.effects, "flow");
    return solver_->step(*medium_, dtFluid);
  }();
  if (!rep.converged)
    return keepLastGood(ctx, "fluid step " + std::to_string(tot_.fluidSteps) + " did not converge: " + rep.reason,
                        failure);
  tot_.linear += rep.linearIterations;
  tot_.maxPicard = std::max(tot_.maxPicard, rep.picardIterations);
  tot_.maxCfl = std::max(tot_.maxCfl, solver_->convectiveRate() * dtFluid);
  {
    // 3: forces with the new fluid velocity, frozen over the DEM sub-steps.
    StageScope stage(ctx.effects, "drag");
    coupler_->sampleForces(couple::viewOf(dem_->particles(), &axes_), *solver_, *medium_);
    coupler_->freeze(dem_->particles(), dtDem_);
  }
  moveParticles(ctx, k, output || next == endStep_);
  const double time = timeAt(dem_->stepCount());
  const std::string diverged = divergence(ctx.comm, time);
  if (!diverged.empty()) return keepLastGood(ctx, diverged, failure);
  // 5: the void fraction at the new positions (the porosity changed over the DEM
  // sub-steps: that interval sets dn/dt) and the forces there.
  std::string overfilled;
  {
    StageScope stage(ctx.effects, "drag");
    try { // moved particles can overfill cells beyond what the floor can place
      dem_->fibreAxes(axes_);
      const couple::ParticleView view = couple::viewOf(dem_->particles(), &axes_);
      vfReport_ = coupler_->voidFraction(view, *medium_, couple::PorosityUpdate::Transient, dtFluid);
      coupler_->sampleForces(view, *solver_, *medium_);
    } catch (const std::exception &e) {
      overfilled = "void fraction after fluid step " + std::to_string(tot_.fluidSteps) + ": " + e.what();
    }
  }
  if (!overfilled.empty()) return keepLastGood(ctx, overfilled, failure);
  saveState(ctx, hist, output, time);
  progress(ctx, time);
  return true;
}

// 4: k DEM steps; the last (last: the step ends on an output or the end) keeps its bond
// and contact forces for the outputs.
void BendingScene::moveParticles(RunContext &ctx, int k, bool last) {
  StageScope stage(ctx.effects, "motion");
  dem_->run(last ? k - 1 : k);
  dem_->recordForceParts(last);
  if (last) dem_->run(1);
  dem_->recordForceParts(false);
}

std::string BendingScene::divergence(MPI_Comm comm, double time) {
  tipDisplacement(comm, tot_.tipMax, tot_.tipMean);
  const double tipMax = tot_.tipMax;
  const std::string where = "diverged at t = " + fmt(time) + " s (fluid step " + std::to_string(tot_.fluidSteps) +
                            ", DEM step " + std::to_string(dem_->stepCount()) + "): ";
  if (!std::isfinite(tipMax) || !std::isfinite(tot_.tipMean) || tipMax > fibreSpec_.length)
    return where + "tip displacement " + fmt(tipMax) + " m " +
           (std::isfinite(tipMax) ? "exceeds the fibre length" : "is not a number") +
           "; reduce -dem_dt (or -dem_dt_safety) or -couple_interval";
  const double vmax = dem_->maxSpeed();
  if (!std::isfinite(vmax))
    return where + "a particle speed is not a number; reduce -dem_dt (or -dem_dt_safety) or -couple_interval";
  return "";
}

// The step's end: its history row, series step, snapshot and checkpoint.
void BendingScene::saveState(RunContext &ctx, History &hist, bool output, double time) {
  const long at = dem_->stepCount();
  if (outInterval_ <= 0 || isEvent(at, outInterval_) || at == endStep_) hist.row({time, tot_.tipMax, tot_.tipMean});
  if (output) series_.write(time, seriesSources());
  const double c0 = MPI_Wtime();
  snapshot_->capture(record(tot_.fluidSteps, at, time), solver_->state(), medium_->global(), *dem_);
  tot_.captureSeconds += MPI_Wtime() - c0;
  if (ckInterval_ > 0 && (isEvent(at, ckInterval_) || at == endStep_)) {
    const double w0 = MPI_Wtime(); // a failed write throws io::IoError: the run ends (exit 4)
    tot_.ckBytes = snapshot_->write(ctx.comm, ctx.out.file("checkpoint.h5"));
    tot_.ckSeconds += MPI_Wtime() - w0;
    ++tot_.checkpoints;
  }
}

// A progress line every 2 s of wall time and at the end.
void BendingScene::progress(RunContext &ctx, double time) {
  const long at = dem_->stepCount();
  const double wall = MPI_Wtime();
  if (wall - tot_.wallLast < 2.0 && at != endStep_) return;
  tot_.wallLast = wall;
  const double el = wall - tot_.wallStart, left = el * (endStep_ - at) / std::max(1L, at - tot_.firstStep);
  ctx.say("  step %ld (DEM %ld/%ld)  t %.4g s  tip %.4g m (mean %.4g m)  elapsed %.1f s  left ~%.1f s\n",
          tot_.fluidSteps, at, endStep_, time, tot_.tipMax, tot_.tipMean, el, left);
}

// A failed step keeps the last good state: the snapshot of the step before.
bool BendingScene::keepLastGood(RunContext &ctx, const std::string &why, std::string &failure) {
  const std::string path = ctx.out.file("last_good.h5");
  try {
    snapshot_->write(ctx.comm, path);
    failure = why + "; the last good state (t = " + fmt(snapshot_->run().clock.at("time")) + " s) is in " + path +
              " (resume with -restart " + path + ")";
  } catch (const io::IoError &e) {
    failure = why + "; the last good state could not be written: " + e.what();
  }
  return false;
}

bool BendingScene::isEvent(long n, double every) const {
  if (every <= 0) return false;
  const long k = std::llround((timeAt(n) - 0.0) / every);
  return k >= 1 && stepAt(k * every) == n;
}

// The end of the fluid step starting at DEM step n: the steps to the next output,
// checkpoint or end step are split into the fewest equal fluid steps (to a DEM step)
// of at most -couple_interval DEM steps, so none is a sliver.
long BendingScene::nextBoundary(long n) const {
  long next = endStep_;
  for (double every : {outInterval_, ckInterval_}) {
    if (every <= 0) continue;
    for (long k = std::max(1L, (long)std::floor(timeAt(n) / every)); ; ++k) {
      const long at = stepAt(k * every);
      if (at > n) {
        next = std::min(next, at);
        break;
      }
    }
  }
  const long m = next - n, k = (m + interval_ - 1) / interval_;
  return n + (m + k - 1) / k;
}

// Largest and mean horizontal displacement of the top spheres (collective).
void BendingScene::tipDisplacement(MPI_Comm comm, double &mx, double &mean) const {
  const dem::Particles &P = dem_->particles();
  const double Ly = set_.grid.length[1];
  const bool perY = grid_->periodic(1);
  double l[2] = {0, 0}, g[2];
  for (int i = 0; i < P.nlocal; ++i) {
    if (P.gid[i] % nsf_ != nsf_ - 1) continue;
    const auto &c = layout_.centres[P.gid[i] / nsf_];
    const double dx = P.x[i][0] - c[0];
    double dy = P.x[i][1] - c[1];
    if (perY) dy -= Ly * std::round(dy / Ly);
    const double h = std::sqrt(dx * dx + dy * dy);
    l[0] = std::isfinite(h) ? std::max(l[0], h) : NAN;
    l[1] += h;
  }
  // NaN-safe maximum: a NaN anywhere is reported as NaN.
  const int bad = std::isnan(l[0]) ? 1 : 0;
  int anyBad = 0;
  sys::petscCheck(MPI_Allreduce(&bad, &anyBad, 1, MPI_INT, MPI_MAX, comm), "MPI_Allreduce");
  sys::petscCheck(MPI_Allreduce(&l[0], &g[0], 1, MPI_DOUBLE, MPI_MAX, comm), "MPI_Allreduce");
  sys::petscCheck(MPI_Allreduce(&l[1], &g[1], 1, MPI_DOUBLE, MPI_SUM, comm), "MPI_Allreduce");
  mx = anyBad ? NAN : g[0];
  mean = g[1] / (double)layout_.centres.size();
}

// What a restart must share with the run that wrote the checkpoint, and where it stands.
io::RunRecord BendingScene::record(long fluidSteps, long demStep, double time) const {
  io::RunRecord r;
  const auto &g = set_.grid;
  std::string fx;
  for (const auto &e : effects_) fx += (fx.empty() ? "" : ",") + e;
  r.identity = {{"scene", "bending"},
                {"grid", std::to_string(g.cells[0]) + "x" + std::to_string(g.cells[1]) + "x" + std::to_string(g.cells[2])},
                {"domain_size_m", fmt(g.length[0]) + "," + fmt(g.length[1]) + "," + fmt(g.length[2])},
                {"sides_y_z", std::string(mesh::sideKindName(g.sideY)) + "," + mesh::sideKindName(g.sideZ)},
                {"spheres", std::to_string(nGlobal_)},
                {"spheres_per_fibre", std::to_string(nsf_)},
                {"effects", fx},
                {"voidfraction_method", bundle_.voidFractionMethod},
                {"drag_closure", coupling_.closure}};
  r.clock = {{"fluid_step", (double)fluidSteps},
             {"dem_step", (double)demStep},
             {"time", time},
             {"couple_interval", (double)interval_}};
  return r;
}

} // namespace app
