// bending: the final outputs and the summary (the scene is described in BendingScene.h).
#include "app/scenes/BendingScene.h"
#include "fvm/FlowDiagnostics.h"
#include "io/TextFile.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>

namespace app {
namespace {

// First cantilever eigenvalue: beta_1 L = 1.8751, omega_1 = beta_1^2 sqrt(EI / (m' L^4)).
const double kBeta1L = 1.87510406871196;

} // namespace

// The final state: particles with the forces of step 5, bonds as line segments.
void BendingScene::writeFinalState(RunContext &ctx) {
  const DemColumns dc = demColumns();
  io::writeParticleFile(ctx.comm, ctx.out.path(), "particles", dem_->particles().nlocal, particleColumns(dc));
  io::RankZeroH5 f(ctx.comm, ctx.out.file("bonds.h5"));
  const std::string grid = writeBondLines(f, "bonds.h5", "", bondLines(*dem_, *grid_));
  f.close();
  io::writeTextFile(ctx.comm, ctx.out.file("bonds.xmf"), io::xdmfFile(grid));
}

// Beam theory with the fluid load per length measured at the end: per fibre, the
// fluid force on its free spheres over the length from the clamp.
BendingScene::BeamLoad BendingScene::beamLoad(MPI_Comm comm) const {
  const int nf = (int)layout_.centres.size();
  const double Lb = layout_.spacing;
  const double L = (nsf_ - clamped_) * Lb;
  const double EI = bendingStiffness();
  // Per fibre: total fluid load x, its drag part, discrete-load deflection, tip x.
  std::vector<double> loc(4 * (size_t)nf, 0.0), glob(4 * (size_t)nf, 0.0);
  dem::Particles &P = dem_->particles();
  const couple::FrozenCoupling fc(P);
  for (int i = 0; i < P.nlocal; ++i) {
    const int fib = (int)(P.gid[i] / nsf_), k = (int)(P.gid[i] % nsf_);
    if (k < clamped_) continue;
    const double Fx = fc.force(P, i)[0];
    const double a = (k - clamped_ + 1) * Lb; // distance from the clamp
    loc[4 * fib] += Fx;
    loc[4 * fib + 1] += Fx - fc.explicitForce(i)[0];
    loc[4 * fib + 2] += Fx * a * a * (3 * L - a) / (6 * EI);
    if (k == nsf_ - 1) loc[4 * fib + 3] = P.x[i][0] - layout_.centres[fib][0];
  }
  sys::petscCheck(MPI_Allreduce(loc.data(), glob.data(), 4 * nf, MPI_DOUBLE, MPI_SUM, comm), "MPI_Allreduce");
  BeamLoad b;
  for (int fi = 0; fi < nf; ++fi) {
    const double q = glob[4 * fi] / L;
    b.qMean += q / nf;
    b.qDrag += glob[4 * fi + 1] / L / nf;
    b.disc += glob[4 * fi + 2] / nf;
    b.tipX += glob[4 * fi + 3] / nf;
    const double th = q * std::pow(L, 4) / (8 * EI);
    if (th != 0) b.worst = std::max(b.worst, std::fabs(glob[4 * fi + 3] / th - 1));
  }
  b.theory = b.qMean * std::pow(L, 4) / (8 * EI);
  return b;
}

void BendingScene::summarise(RunContext &ctx, Json &s, const BeamLoad &b) {
  double fluidForce[3] = {0, 0, 0}; // the sum over the particles of the forces written
  {
    const std::vector<double> &tot = coupler_->forces().total;
    for (size_t i = 0; i < tot.size(); ++i) fluidForce[i % 3] += tot[i];
    sys::petscCheck(MPI_Allreduce(MPI_IN_PLACE, fluidForce, 3, MPI_DOUBLE, MPI_SUM, ctx.comm), "MPI_Allreduce");
  }
  const double L = (nsf_ - clamped_) * layout_.spacing;
  const double EI = bendingStiffness(), I = M_PI * std::pow(fibreSpec_.diameter, 4) / 64, E = EI / I;
  ctx.say("  final tip displacement %.5g m (max), %.5g m (mean along x); fluid load per length %.5g N/m (drag %.5g) "
          "-> q L^4/(8 E I) = %.5g m (%+.2f %%), discrete-load beam %.5g m\n",
          tot_.tipMax, b.tipX, b.qMean, b.qDrag, b.theory, b.theory != 0 ? 100 * (b.tipX / b.theory - 1) : 0.0, b.disc);
  writeFluidFields(ctx.comm, ctx.out.path(), *grid_, *solver_, *medium_, cells());
  long long brokenLocal = (long long)dem_->brokenBonds().size(), broken = 0;
  sys::petscCheck(MPI_Allreduce(&brokenLocal, &broken, 1, MPI_LONG_LONG, MPI_SUM, ctx.comm), "MPI_Allreduce");
  {
    const mesh::Int3 oc = grid_->ownedCount();
    const mesh::RankLoad load = mesh::rankLoad(ctx.comm, (long)oc[0] * oc[1] * oc[2],
                                               (long)dem_->particles().nlocal, bundle_.partitionCost());
    s.set("balance", bundle_.balance)
        .set("particles_per_rank_max", (int)load.particlesMax)
        .set("particles_per_rank_mean", load.particlesMean)
        .set("particle_imbalance", load.particleImbalance());
  }
  s.set("tip_displacement_m", tot_.tipMax)
      .set("broken_bonds", (int)broken)
      .set("mean_tip_displacement_m", tot_.tipMean)
      .set("mean_tip_displacement_x_m", b.tipX)
      .set("steps", (int)dem_->stepCount())
      .set("fluid_steps", (int)tot_.fluidSteps)
      .set("simulated_time_s", timeAt(dem_->stepCount()))
      .set("dem_dt_s", dtDem_)
      .set("critical_dt_s", dem_->criticalTimeStep())
      .set("fluid_dt_s", interval_ * dtDem_)
      .set("couple_interval", interval_)
      .set("first_bending_period_s", bendingPeriod())
      .set("max_cfl", tot_.maxCfl)
      .set("linear_iterations", (int)tot_.linear)
      .set("velocity_preconditioner", solver_->velocityPreconditioner())
      .set("pressure_preconditioner", pressurePreconditioner(*solver_))
      .set("max_picard_iterations", tot_.maxPicard)
      .set("superficial_velocity", set_.inletVelocity)
      .set("viscosity", set_.fluid.viscosity)
      .set("reynolds_number", set_.fluid.density * set_.inletVelocity * fibreSpec_.diameter / set_.fluid.viscosity)
      .set("drag_closure", coupling_.closure)
      .set("fibre_diameter", fibreSpec_.diameter)
      .set("fibre_length", fibreSpec_.length)
      .set("spheres_per_fibre", nsf_)
      .set("beam_length_m", L)
      .set("youngs_modulus_Pa", E)
      .set("second_moment_m4", I)
      .set("bending_stiffness_N_m2", EI)
      .set("fluid_force_x_N", fluidForce[0])
      .set("fluid_force_y_N", fluidForce[1])
      .set("fluid_force_z_N", fluidForce[2])
      .set("load_per_length_N_per_m", b.qMean)
      .set("drag_per_length_N_per_m", b.qDrag)
      .set("beam_theory_tip_displacement_m", b.theory)
      .set("beam_theory_relative_error", b.theory != 0 ? b.tipX / b.theory - 1 : 0.0)
      .set("beam_theory_worst_fibre_relative_error", b.worst)
      .set("beam_theory_discrete_tip_displacement_m", b.disc)
      .set("fibres", (int)layout_.centres.size())
      .set("spheres", (int)nGlobal_)
      .set("porosity", n_)
      .set("achieved_porosity", layout_.porosity)
      .set("bundle_thickness", thickness_)
      .set("bundle_thickness_requested", bundle_.thickness)
      .set("fibre_arrangement", bundle_.arrangement)
      .set("voidfraction_method", bundle_.voidFractionMethod)
      .set("porosity_floor_hits", (int)vfReport_.floorHits)
      .set("min_cell_porosity", vfReport_.minPorosity)
      .set("restarted_from", restart_)
      .set("restart_time_s", startTime_)
      .set("checkpoints_written", tot_.checkpoints)
      .set("checkpoint_bytes", (double)tot_.ckBytes)
      .set("checkpoint_write_s", tot_.ckSeconds)
      .set("snapshot_capture_s", tot_.captureSeconds);
  series_.report(s);
  s.set("run_wall_s", MPI_Wtime() - tot_.wallStart);
}

DemColumns BendingScene::demColumns() const {
  return DemColumns(*dem_, *grid_, [this](int64_t gid) {
    const auto &c = layout_.centres[gid / nsf_];
    return dem::sphereCentre(fibreSpec_, c[0], c[1], 0.0, (int)(gid % nsf_));
  });
}

// The particles' columns: the DEM's and the fluid forces of the last coupling update.
std::vector<io::Column> BendingScene::particleColumns(const DemColumns &dc) const {
  std::vector<io::Column> c = dc.columns();
  addFluidForceColumns(coupler_->forces(), coupler_->settings().forces, c);
  return c;
}

fvm::CellFields &BendingScene::cells() {
  if (!cells_) cells_ = std::make_unique<fvm::CellFields>(*grid_);
  return *cells_;
}

// What a series step holds: the state of step 5 (positions, the forces there).
SeriesOutput::Sources BendingScene::seriesSources() {
  SeriesOutput::Sources src;
  src.particles = [this] {
    stepColumns_ = std::make_unique<DemColumns>(demColumns()); // the columns point into its arrays
    return std::make_pair((long long)dem_->particles().nlocal, particleColumns(*stepColumns_));
  };
  src.fields = [this] { return fluidFieldSets(*grid_, *solver_, *medium_, cells()); };
  src.bonds = [this] { return bondLines(*dem_, *grid_); };
  const auto &gs = grid_->spec();
  for (int d = 0; d < 3; ++d) boxLength_[d] = gs.length[d], boxCells_[d] = gs.cells[d];
  src.length = boxLength_;
  src.cells = boxCells_;
  return src;
}

// The chain's bending stiffness: a bond of radius R = lambda r resists bending by
// k_bn pi R^4/4 per relative rotation over L_b (docs/dem.md).
double BendingScene::bendingStiffness() const {
  const double R = fibre_.bond.radiusRatio * 0.5 * fibreSpec_.diameter;
  return fibre_.bond.normalStiffness * layout_.spacing * M_PI * std::pow(R, 4) / 4;
}

// First bending period of a free fibre as a cantilever of the beam length, with its
// mass per length (the spheres' mass over the fibre length).
double BendingScene::bendingPeriod() const {
  double mass = 0;
  for (int k = 0; k < nsf_; ++k) mass += fibreSpec_.density * dem::segmentVolume(fibreSpec_, k);
  const double L = (nsf_ - clamped_) * layout_.spacing, perLength = mass / fibreSpec_.length;
  const double omega = kBeta1L * kBeta1L * std::sqrt(bendingStiffness() / (perLength * std::pow(L, 4)));
  return 2 * M_PI / omega;
}

} // namespace app
