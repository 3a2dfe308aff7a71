// bending: the permeability scene's bundle with only the bottom end (z = 0) of
// each fibre clamped, in transient coupled flow (seed Fig. 4-5). Measures the
// tip displacement history and compares the final tip displacement with
// cantilever theory under the fluid load per length measured in the run.
//
// One fluid step of k DEM steps (k = -couple_interval, shortened so that steps end
// on every output, checkpoint and the end time), through couple::Coupler:
//   1. the reaction of the forces at the current state into the medium
//   2. one backward-Euler fluid step
//   3. the forces re-sampled with the new fluid state and frozen in each particle;
//      every DEM step relaxes the drag exactly against the particle's velocity
//   4. k DEM steps
//   5. void fraction from the new positions (transient: q = -dn/dt) and the fluid
//      forces there: the state at the step's end, which outputs, snapshots and
//      checkpoints hold and the next step's reaction starts from.
// docs/bending.md explains the choices.
#include "app/BundleOptions.h"
#include "app/DemOptions.h"
#include "app/FluidOptions.h"
#include "app/ParticleOutput.h"
#include "app/Scene.h"
#include "app/SeriesOutput.h"
#include "couple/Coupler.h"
#include "dem/FibreBuilder.h"
#include "fvm/FlowDiagnostics.h"
#include "io/Checkpoint.h"
#include "io/TextFile.h"
#include <algorithm>
#include <cmath>
#include <memory>

namespace app {
namespace {

// First cantilever eigenvalue: beta_1 L = 1.8751, omega_1 = beta_1^2 sqrt(EI / (m' L^4)).
const double kBeta1L = 1.87510406871196;

class BendingScene : public Scene {
public:
  std::vector<std::string> defaultEffects() const override {
    return {"flow", "motion", "bonds", "drag", "pressure_gradient_force"};
  }
  std::vector<std::string> supportedEffects() const override {
    std::vector<std::string> all;
    for (auto &e : effectCatalog()) all.push_back(e.name);
    return all;
  }
  std::vector<std::string> requiredEffects() const override { return {"flow", "motion", "bonds"}; }
  std::vector<int> grid() const override { return {set_.grid.cells[0], set_.grid.cells[1], set_.grid.cells[2]}; }
  std::string fluidMode() const override { return "transient coupled solve (implicit fluid steps, DEM sub-steps)"; }

  void readOptions(OptionReader &opt) override {
    mesh::GridSpec def;
    def.length = {0.015, 0.0008, 0.0032};
    def.cells = {96, 4, 16};
    def.sideY = mesh::SideKind::Periodic;
    def.sideZ = mesh::SideKind::Slip;
    set_.read(opt, def);
    fibre_.read(opt, opt.helpOnly() ? 0.0032 : set_.grid.length[2], "the domain height Lz");
    opt.group("Bundle");
    bundle_.readBundle(opt);
    bundle_.readLayout(opt);
    bundle_.readBalance(opt, 65.0); // -balance, -balance_particle_weight (measured cost ratio), -balance_min_width
    n_ = bundle_.porosity;
    thickness_ = bundle_.thickness;
    opt.group("bending scene: coupling");
    interval_ = opt.integer("-couple_interval", 0,
                            "DEM steps per fluid step; 0: the fluid's CFL bound or 1/20 of the fibres' first "
                            "bending period, whichever is shorter",
                            0);
    endTime_ = opt.real("-end_time", 0.02, "s", "simulated time (reached to within one DEM step)", 0.0, 1e300, true);
    outInterval_ = opt.real("-output_interval", 0.0, "s",
                            "simulated time between history rows and series steps (fluid steps end on them); 0: "
                            "history every fluid step, no series",
                            0.0);
    series_.readOptions(opt);
    bundle_.readVoidFraction(opt);
    coupling_.readCoupling(opt);
    damping_ = readDampingCoefficient(opt);
    contact_ = readContactParams(opt);
    opt.group("Checkpoint and restart");
    ckInterval_ = opt.real("-checkpoint_interval", 0.0, "s",
                           "simulated time between checkpoints (DIR/checkpoint.h5, replaced atomically; one more at the "
                           "end; fluid steps end on them); 0: none",
                           0.0);
    restart_ = opt.text("-restart", "",
                        "checkpoint to resume from, on any number of ranks (same scene, grid, fibres and effects; "
                        "the DEM step and -couple_interval continue unless given)");
    dtGiven_ = opt.given("-dem_dt") || opt.given("-dem_dt_safety");
    intervalGiven_ = opt.given("-couple_interval");
    if (opt.helpOnly()) return;
    bundle_.checkFits(set_.grid, fibre_.fibre.length);
  }

  void setup(RunContext &ctx) override {
    fibre_.applyEffects(ctx.effects);
    const auto &fx = ctx.effects;
    {
      // -balance particles: ownership ranges from cell + sphere work; every rank box at
      // least the DEM halo max(2r, 1.1 bond) + skin <= 1.5 max(1, s) d wide.
      dem::FibreSpec fb = fibre_.fibre;
      fb.ends = dem::EndCondition::BottomFixed;
      const double halo = 1.5 * std::max(1.0, fb.spacingRatio) * fb.diameter;
      set_.grid = bundle_.balancedGrid(ctx.comm, set_.grid, fb, 0.0, halo);
    }
    grid_ = std::make_unique<mesh::Grid>(ctx.comm, set_.grid, 4);
    medium_ = std::make_unique<fvm::Medium>(*grid_);
    fvm::FlowBoundary bc;
    const double U = set_.inletVelocity;
    bc.inletSuperficial = [U](double, double) { return U; };
    solver_ = std::make_unique<fvm::FlowSolver>(*grid_, set_.fluid, bc, set_.solver);

    // Bundle layout (the permeability scene's), bottom end clamped at z = 0.
    dem::FibreSpec f = fibre_.fibre;
    f.ends = dem::EndCondition::BottomFixed;
    try {
      nsf_ = dem::spheresPerFibre(f);
    } catch (const std::invalid_argument &e) {
      throw InputError(e.what());
    }
    layout_ = bundle_.layout(f, *grid_, 0.0);
    thickness_ = layout_.thickness; // holds the whole fibres at the porosity asked
    clamped_ = std::max(1, f.clampedSpheres);
    if (nsf_ < clamped_ + 2) throw InputError("-fibre_length too short: a fibre needs at least 3 spheres");
    fibreSpec_ = f;

    dem::DemConfig cfg;
    cfg.motion = true;
    cfg.bonds = true;
    cfg.breakage = fx.has("breakage");
    cfg.contacts = fx.has("contacts");
    cfg.gravity = fx.has("gravity");
    cfg.damping = fx.has("damping");
    cfg.dampingCoefficient = damping_;
    cfg.bond = fibre_.bond;
    cfg.contact = contact_;
    cfg.dtSafety = fibre_.dtSafety;
    dem_ = std::make_unique<dem::DemSystem>(grid_->decomposition(), cfg);
    couple::FrozenCoupling::addFields(dem_->particles());
    effects_ = ctx.effects.list();
    Vec savedMedium = nullptr; // the checkpoint's medium, put back after the set-up void fraction
    if (!restart_.empty()) {
      nGlobal_ = (long)layout_.centres.size() * nsf_;
      DMCreateGlobalVector(medium_->dm(), &savedMedium);
      io::Restored rs;
      try {
        rs = io::readCheckpoint(ctx.comm, restart_, record(0, 0, 0), solver_->state(), savedMedium);
        dem_->restoreState(rs.dem, !dtGiven_, fibre_.dt);
      } catch (const std::exception &e) {
        VecDestroy(&savedMedium);
        throw InputError(e.what());
      }
      startFluidSteps_ = (long)rs.run.clock.at("fluid_step");
      startTime_ = rs.run.clock.at("time");
      if (!intervalGiven_) interval_ = (int)rs.run.clock.at("couple_interval");
      // The clock of the events: DEM steps from the checkpoint, at the checkpoint's
      // step whatever the step length (a restart may change it).
      originStep_ = dem_->stepCount();
      originTime_ = startTime_;
      if (std::fabs(dem_->timeStep() / rs.dem.dt - 1) < 1e-12) originStep_ = 0, originTime_ = 0; // the same clock
    } else {
      nGlobal_ = dem::addBundle(*dem_, f, layout_, 0.0);
      dem_->recordForceParts(true); // the start state's outputs hold the bond forces too
      try {
        dem_->setup(fibre_.dt);
      } catch (const std::invalid_argument &e) {
        throw InputError(e.what());
      }
      dem_->recordForceParts(false);
    }
    dtDem_ = dem_->timeStep();

    try {
      coupler_ = std::make_unique<couple::Coupler>(
          *grid_, coupling_.settings(bundle_, bundle_.voidFraction(layout_, set_.grid, f.diameter, layout_.spacing),
                                     f.diameter, set_.fluid.density, set_.fluid.viscosity, fx));
      dem_->fibreAxes(axes_);
      vfReport_ = coupler_->voidFraction(couple::viewOf(dem_->particles(), &axes_), *medium_);
    } catch (const std::invalid_argument &e) {
      VecDestroy(&savedMedium);
      throw InputError(e.what());
    }
    if (savedMedium) { // porosity and its previous level as the interrupted run had them
      VecCopy(savedMedium, medium_->global());
      VecDestroy(&savedMedium);
    }

    // Fluid step: the CFL bound with the interstitial velocity the densest cell would
    // see (U / n_min), and a twentieth of the fibres' first bending period in whole
    // DEM steps.
    const double hmin = std::min({grid_->h(0), grid_->h(1), grid_->h(2)});
    const double nmin = std::max(bundle_.porosityFloor, vfReport_.minPorosity);
    const double uEst = std::max(set_.inletVelocity, 1e-12) / nmin;
    const double dtCfl = set_.solver.cfl * hmin / uEst;
    const double period = bendingPeriod();
    const double dtResponse = period / 20;
    if (interval_ == 0)
      interval_ = (int)std::max(1.0, std::floor(std::min(dtCfl, dtResponse) / dtDem_ * (1 + 1e-12)));
    {
      const std::string e = dem::stepCountError("-end_time " + fmt(endTime_) + " s", (endTime_ - startTime_) / dtDem_, dtDem_);
      if (!e.empty() && endTime_ > startTime_) throw InputError(e);
    }
    endStep_ = stepAt(endTime_);
    if (endStep_ <= dem_->stepCount())
      throw InputError("-end_time " + fmt(endTime_) + " s is not after the " +
                       (restart_.empty() ? std::string("start") : "checkpoint time " + fmt(startTime_) + " s of -restart " + restart_));
    const long dem = endStep_ - dem_->stepCount();
    ctx.say("  bundle: %zu fibres of %d spheres (%ld spheres), %s, porosity %.4f (target %.4f), bottom clamped, void "
            "fraction %s (min cell porosity %.4f)\n",
            layout_.centres.size(), nsf_, nGlobal_, bundle_.arrangement.c_str(), layout_.porosity, n_,
            bundle_.voidFractionMethod.c_str(), vfReport_.minPorosity);
    ctx.say("%s", CouplingSetup::describe(*coupler_).c_str());
    ctx.say("  DEM time step %.4g s (critical %.4g s); fluid step %.4g s = %d DEM steps (CFL bound %.4g s at "
            "u = U/n_min = %.4g m/s, -flow_cfl %g; 1/20 of the first bending period %.4g s)\n",
            dtDem_, dem_->criticalTimeStep(), interval_ * dtDem_, interval_, dtCfl, uEst, set_.solver.cfl, period);
    long fluidSteps = 0; // counted along the steps' boundaries (outputs and checkpoints end steps)
    if (dem / interval_ < 1000000)
      for (long n = dem_->stepCount(); n < endStep_; n = nextBoundary(n)) ++fluidSteps;
    else
      fluidSteps = (dem + interval_ - 1) / interval_;
    ctx.say("  transient to %.6g s: %ld DEM steps, %s%ld fluid steps\n", timeAt(endStep_), dem,
            dem / interval_ < 1000000 ? "" : "at least ", fluidSteps);
    if (!restart_.empty())
      ctx.say("  restart from %s at t = %.6g s (fluid step %ld, DEM step %ld)\n", restart_.c_str(), startTime_,
              startFluidSteps_, dem_->stepCount());
    if (ckInterval_ > 0)
      ctx.say("  checkpoint every %.4g s to %s\n", ckInterval_, ctx.out.file("checkpoint.h5").c_str());
    snapshot_ = std::make_unique<io::Checkpoint>(grid_->dm(), medium_->dm());
    if (interval_ * dtDem_ > 1.5 * dtCfl)
      ctx.say("  note: -couple_interval %d gives a fluid step %.3g times the CFL bound\n", interval_,
              interval_ * dtDem_ / dtCfl);

    // The frozen coupling of each particle travels with it (dem::Particles coupling
    // payload), so the hook needs no other rank's data.
    dem_->addForceHook([](dem::DemSystem &s) {
      dem::Particles &P = s.particles();
      const couple::FrozenCoupling fc(P);
      for (int i = 0; i < P.nlocal; ++i) P.fext[i] = fc.force(P, i);
    });
    PetscLogStagePush(ctx.effects.stage("flow"));
    solver_->prepare(*medium_);
    PetscLogStagePop();
    ctx.say("%s", preconditionerLines(*solver_).c_str());
  }

  bool run(RunContext &ctx, Json &s, std::string &failure) override {
    const bool restarted = !restart_.empty();
    History hist(ctx.comm, ctx.out.file("history.csv"), {"time_s", "tip_displacement_m", "mean_tip_displacement_m"},
                 restarted ? startTime_ : -1.0);
    const double t0 = MPI_Wtime();
    double tLast = t0;
    double tipMax = 0, tipMean = 0;
    tipDisplacement(ctx.comm, tipMax, tipMean);
    if (!hist.continued()) hist.row({timeAt(dem_->stepCount()), tipMax, tipMean});
    long linear = 0, fluidSteps = startFluidSteps_;
    int maxPicard = 0;
    double maxCfl = 0;
    long long ckBytes = 0;
    int checkpoints = 0;
    double ckSeconds = 0, captureSeconds = 0;
    snapshot_->capture(record(fluidSteps, dem_->stepCount(), timeAt(dem_->stepCount())), solver_->state(),
                       medium_->global(), *dem_);
    // A failed step keeps the last good state: the snapshot of the step before.
    auto keepLastGood = [&](const std::string &why) {
      const std::string path = ctx.out.file("last_good.h5");
      try {
        snapshot_->write(ctx.comm, path);
        failure = why + "; the last good state (t = " + fmt(snapshot_->run().clock.at("time")) + " s) is in " + path +
                  " (resume with -restart " + path + ")";
      } catch (const io::IoError &e) {
        failure = why + "; the last good state could not be written: " + e.what();
      }
      return false;
    };
    const long firstStep = dem_->stepCount();
    // The forces at the start: the fluid at the particles (the void fraction of set-up).
    PetscLogStagePush(ctx.effects.stage("drag"));
    coupler_->sampleForces(couple::viewOf(dem_->particles(), &axes_), *solver_, *medium_);
    PetscLogStagePop();
    series_.open(ctx.comm, ctx.out, outInterval_, restarted ? startTime_ : -1.0);
    // A restart continues a series after the checkpoint's time, whose step (written
    // before the checkpoint) it holds already; a series without it (a new output
    // directory, another -output_interval) starts with the restart's state.
    series_.write(timeAt(dem_->stepCount()), seriesSources(), true);
    while (dem_->stepCount() < endStep_) {
      const long now = dem_->stepCount(), next = nextBoundary(now);
      const int k = (int)(next - now);
      const double dtFluid = k * dtDem_;
      const bool output = outInterval_ > 0 && (isEvent(next, outInterval_) || next == endStep_);
      ++fluidSteps;
      // 1: the forces' reaction into the medium.
      PetscLogStagePush(ctx.effects.stage("drag"));
      coupler_->deposit(couple::viewOf(dem_->particles(), &axes_), *medium_);
      PetscLogStagePop();
      // 2: one fluid step.
      PetscLogStagePush(ctx.effects.stage("flow"));
      auto rep = solver_->step(*medium_, dtFluid);
      PetscLogStagePop();
      if (!rep.converged)
        return keepLastGood("fluid step " + std::to_string(fluidSteps) + " did not converge: " + rep.reason);
      linear += rep.linearIterations;
      maxPicard = std::max(maxPicard, rep.picardIterations);
      maxCfl = std::max(maxCfl, solver_->convectiveRate() * dtFluid);
      // 3: forces with the new fluid velocity, frozen over the DEM sub-steps.
      PetscLogStagePush(ctx.effects.stage("drag"));
      coupler_->sampleForces(couple::viewOf(dem_->particles(), &axes_), *solver_, *medium_);
      coupler_->freeze(dem_->particles(), dtDem_);
      PetscLogStagePop();
      // 4: DEM; the last step keeps its bond and contact forces for the outputs.
      PetscLogStagePush(ctx.effects.stage("motion"));
      const bool last = output || next == endStep_;
      dem_->run(last ? k - 1 : k);
      dem_->recordForceParts(last);
      if (last) dem_->run(1);
      dem_->recordForceParts(false);
      PetscLogStagePop();
      const double time = timeAt(dem_->stepCount());
      tipDisplacement(ctx.comm, tipMax, tipMean);
      if (!std::isfinite(tipMax) || !std::isfinite(tipMean) || tipMax > fibreSpec_.length)
        return keepLastGood("diverged at t = " + fmt(time) + " s (fluid step " + std::to_string(fluidSteps) +
                            ", DEM step " + std::to_string(dem_->stepCount()) + "): tip displacement " + fmt(tipMax) +
                            " m " + (std::isfinite(tipMax) ? "exceeds the fibre length" : "is not a number") +
                            "; reduce -dem_dt (or -dem_dt_safety) or -couple_interval");
      const double vmax = dem_->maxSpeed();
      if (!std::isfinite(vmax))
        return keepLastGood("diverged at t = " + fmt(time) + " s (fluid step " + std::to_string(fluidSteps) +
                            ", DEM step " + std::to_string(dem_->stepCount()) +
                            "): a particle speed is not a number; reduce -dem_dt (or -dem_dt_safety) or -couple_interval");
      // 5: the void fraction at the new positions (the porosity changed over the DEM
      // sub-steps: that interval sets dn/dt) and the forces there.
      PetscLogStagePush(ctx.effects.stage("drag"));
      try { // moved particles can overfill cells beyond what the floor can place
        dem_->fibreAxes(axes_);
        const couple::ParticleView view = couple::viewOf(dem_->particles(), &axes_);
        vfReport_ = coupler_->voidFraction(view, *medium_, couple::PorosityUpdate::Transient, dtFluid);
        coupler_->sampleForces(view, *solver_, *medium_);
      } catch (const std::exception &e) {
        PetscLogStagePop();
        return keepLastGood("void fraction after fluid step " + std::to_string(fluidSteps) + ": " + e.what());
      }
      PetscLogStagePop();
      const long at = dem_->stepCount();
      if (outInterval_ <= 0 || isEvent(at, outInterval_) || at == endStep_) hist.row({time, tipMax, tipMean});
      if (output) series_.write(time, seriesSources());
      const double c0 = MPI_Wtime();
      snapshot_->capture(record(fluidSteps, at, time), solver_->state(), medium_->global(), *dem_);
      captureSeconds += MPI_Wtime() - c0;
      if (ckInterval_ > 0 && (isEvent(at, ckInterval_) || at == endStep_)) {
        const double w0 = MPI_Wtime(); // a failed write throws io::IoError: the run ends (exit 4)
        ckBytes = snapshot_->write(ctx.comm, ctx.out.file("checkpoint.h5"));
        ckSeconds += MPI_Wtime() - w0;
        ++checkpoints;
      }
      const double wall = MPI_Wtime();
      if (wall - tLast >= 2.0 || at == endStep_) {
        tLast = wall;
        const double el = wall - t0, left = el * (endStep_ - at) / std::max(1L, at - firstStep);
        ctx.say("  step %ld (DEM %ld/%ld)  t %.4g s  tip %.4g m (mean %.4g m)  elapsed %.1f s  left ~%.1f s\n",
                fluidSteps, at, endStep_, time, tipMax, tipMean, el, left);
      }
    }

    // The final state: particles with the forces of step 5, bonds as line segments.
    {
      const DemColumns dc = demColumns();
      io::writeParticleFile(ctx.comm, ctx.out.path(), "particles", dem_->particles().nlocal, particleColumns(dc));
      io::RankZeroH5 f(ctx.comm, ctx.out.file("bonds.h5"));
      const std::string grid = writeBondLines(f, "bonds.h5", "", bondLines(*dem_, *grid_));
      f.close();
      io::writeTextFile(ctx.comm, ctx.out.file("bonds.xmf"), io::xdmfFile(grid));
    }
    double fluidForce[3] = {0, 0, 0}; // the sum over the particles of the forces written
    {
      const std::vector<double> &tot = coupler_->forces().total;
      for (size_t i = 0; i < tot.size(); ++i) fluidForce[i % 3] += tot[i];
      MPI_Allreduce(MPI_IN_PLACE, fluidForce, 3, MPI_DOUBLE, MPI_SUM, ctx.comm);
    }
    // Beam theory with the fluid load per length measured at the end: per fibre, the
    // fluid force on its free spheres over the length from the clamp.
    const int nf = (int)layout_.centres.size();
    const double Lb = layout_.spacing;
    const double L = (nsf_ - clamped_) * Lb;
    const double EI = bendingStiffness(), I = M_PI * std::pow(fibreSpec_.diameter, 4) / 64, E = EI / I;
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
    MPI_Allreduce(loc.data(), glob.data(), 4 * nf, MPI_DOUBLE, MPI_SUM, ctx.comm);
    double qMean = 0, qDrag = 0, tipX = 0, disc = 0, worst = 0;
    for (int fi = 0; fi < nf; ++fi) {
      const double q = glob[4 * fi] / L;
      qMean += q / nf;
      qDrag += glob[4 * fi + 1] / L / nf;
      disc += glob[4 * fi + 2] / nf;
      tipX += glob[4 * fi + 3] / nf;
      const double th = q * std::pow(L, 4) / (8 * EI);
      if (th != 0) worst = std::max(worst, std::fabs(glob[4 * fi + 3] / th - 1));
    }
    const double theory = qMean * std::pow(L, 4) / (8 * EI);
    ctx.say("  final tip displacement %.5g m (max), %.5g m (mean along x); fluid load per length %.5g N/m (drag %.5g) "
            "-> q L^4/(8 E I) = %.5g m (%+.2f %%), discrete-load beam %.5g m\n",
            tipMax, tipX, qMean, qDrag, theory, theory != 0 ? 100 * (tipX / theory - 1) : 0.0, disc);

    writeFluidFields(ctx.comm, ctx.out.path(), *grid_, *solver_, *medium_, cells());
    long long brokenLocal = (long long)dem_->brokenBonds().size(), broken = 0;
    MPI_Allreduce(&brokenLocal, &broken, 1, MPI_LONG_LONG, MPI_SUM, ctx.comm);
    {
      const mesh::Int3 oc = grid_->ownedCount();
      const mesh::RankLoad load = mesh::rankLoad(ctx.comm, (long)oc[0] * oc[1] * oc[2],
                                                 (long)dem_->particles().nlocal, bundle_.partitionCost());
      s.set("balance", bundle_.balance)
          .set("particles_per_rank_max", (int)load.particlesMax)
          .set("particles_per_rank_mean", load.particlesMean)
          .set("particle_imbalance", load.particleImbalance());
    }
    s.set("tip_displacement_m", tipMax)
        .set("broken_bonds", (int)broken)
        .set("mean_tip_displacement_m", tipMean)
        .set("mean_tip_displacement_x_m", tipX)
        .set("steps", (int)dem_->stepCount())
        .set("fluid_steps", (int)fluidSteps)
        .set("simulated_time_s", timeAt(dem_->stepCount()))
        .set("dem_dt_s", dtDem_)
        .set("critical_dt_s", dem_->criticalTimeStep())
        .set("fluid_dt_s", interval_ * dtDem_)
        .set("couple_interval", interval_)
        .set("first_bending_period_s", bendingPeriod())
        .set("max_cfl", maxCfl)
        .set("linear_iterations", (int)linear)
        .set("velocity_preconditioner", solver_->velocityPreconditioner())
        .set("pressure_preconditioner", pressurePreconditioner(*solver_))
        .set("max_picard_iterations", maxPicard)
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
        .set("load_per_length_N_per_m", qMean)
        .set("drag_per_length_N_per_m", qDrag)
        .set("beam_theory_tip_displacement_m", theory)
        .set("beam_theory_relative_error", theory != 0 ? tipX / theory - 1 : 0.0)
        .set("beam_theory_worst_fibre_relative_error", worst)
        .set("beam_theory_discrete_tip_displacement_m", disc)
        .set("fibres", nf)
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
        .set("checkpoints_written", checkpoints)
        .set("checkpoint_bytes", (double)ckBytes)
        .set("checkpoint_write_s", ckSeconds)
        .set("snapshot_capture_s", captureSeconds);
    series_.report(s);
    s.set("run_wall_s", MPI_Wtime() - t0);
    return true;
  }

private:
  DemColumns demColumns() const {
    return DemColumns(*dem_, *grid_, [this](int64_t gid) {
      const auto &c = layout_.centres[gid / nsf_];
      return dem::sphereCentre(fibreSpec_, c[0], c[1], 0.0, (int)(gid % nsf_));
    });
  }
  // The particles' columns: the DEM's and the fluid forces of the last coupling update.
  std::vector<io::Column> particleColumns(const DemColumns &dc) const {
    std::vector<io::Column> c = dc.columns();
    addFluidForceColumns(coupler_->forces(), coupler_->settings().forces, c);
    return c;
  }
  fvm::CellFields &cells() {
    if (!cells_) cells_ = std::make_unique<fvm::CellFields>(*grid_);
    return *cells_;
  }
  // What a series step holds: the state of step 5 (positions, the forces there).
  SeriesOutput::Sources seriesSources() {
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
  double bendingStiffness() const {
    const double R = fibre_.bond.radiusRatio * 0.5 * fibreSpec_.diameter;
    return fibre_.bond.normalStiffness * layout_.spacing * M_PI * std::pow(R, 4) / 4;
  }
  // First bending period of a free fibre as a cantilever of the beam length, with its
  // mass per length (the spheres' mass over the fibre length).
  double bendingPeriod() const {
    double mass = 0;
    for (int k = 0; k < nsf_; ++k) mass += fibreSpec_.density * dem::segmentVolume(fibreSpec_, k);
    const double L = (nsf_ - clamped_) * layout_.spacing, perLength = mass / fibreSpec_.length;
    const double omega = kBeta1L * kBeta1L * std::sqrt(bendingStiffness() / (perLength * std::pow(L, 4)));
    return 2 * M_PI / omega;
  }
  // The DEM step that falls on simulated time t, and the time of DEM step n, on the
  // events' clock (from the start, or from a checkpoint whose DEM step length changed).
  long stepAt(double t) const { return originStep_ + std::llround((t - originTime_) / dtDem_); }
  double timeAt(long n) const { return originTime_ + (n - originStep_) * dtDem_; }
  bool isEvent(long n, double every) const {
    if (every <= 0) return false;
    const long k = std::llround((timeAt(n) - 0.0) / every);
    return k >= 1 && stepAt(k * every) == n;
  }
  // The end of the fluid step starting at DEM step n: the steps to the next output,
  // checkpoint or end step are split into the fewest equal fluid steps (to a DEM step)
  // of at most -couple_interval DEM steps, so none is a sliver.
  long nextBoundary(long n) const {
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
  void tipDisplacement(MPI_Comm comm, double &mx, double &mean) const {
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
    MPI_Allreduce(&bad, &anyBad, 1, MPI_INT, MPI_MAX, comm);
    MPI_Allreduce(&l[0], &g[0], 1, MPI_DOUBLE, MPI_MAX, comm);
    MPI_Allreduce(&l[1], &g[1], 1, MPI_DOUBLE, MPI_SUM, comm);
    mx = anyBad ? NAN : g[0];
    mean = g[1] / (double)layout_.centres.size();
  }

  // What a restart must share with the run that wrote the checkpoint, and where it stands.
  io::RunRecord record(long fluidSteps, long demStep, double time) const {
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

  FluidSetup set_;
  FibreSetup fibre_;
  dem::ContactParams contact_;
  CouplingSetup coupling_;
  double ckInterval_ = 0, startTime_ = 0;
  std::string restart_;
  bool dtGiven_ = false, intervalGiven_ = false;
  long startFluidSteps_ = 0, endStep_ = 0, originStep_ = 0;
  double originTime_ = 0;
  std::vector<std::string> effects_;
  std::unique_ptr<io::Checkpoint> snapshot_;
  SeriesOutput series_;
  std::unique_ptr<DemColumns> stepColumns_; // the arrays of the last series step's columns
  double boxLength_[3] = {0, 0, 0};
  int boxCells_[3] = {0, 0, 0};
  std::unique_ptr<fvm::CellFields> cells_;
  dem::FibreSpec fibreSpec_;
  double n_ = 0.65, thickness_ = 0.005, endTime_ = 0.02, outInterval_ = 0, damping_ = 0.7;
  BundleSetup bundle_;
  int interval_ = 0, nsf_ = 0, clamped_ = 1;
  long nGlobal_ = 0;
  double dtDem_ = 0;
  dem::BundleLayout layout_;
  std::unique_ptr<mesh::Grid> grid_;
  std::unique_ptr<fvm::Medium> medium_;
  std::unique_ptr<fvm::FlowSolver> solver_;
  std::unique_ptr<dem::DemSystem> dem_;
  std::unique_ptr<couple::Coupler> coupler_;
  std::vector<dem::V3> axes_;
  couple::VoidFractionReport vfReport_;
};

} // namespace
SCENE_STYLE(bending, BendingScene,
            "fibre bundle, bottom ends clamped, transient coupled flow: tip displacement (seed Fig. 4-5)")
} // namespace app
