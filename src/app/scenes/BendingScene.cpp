// bending: the permeability scene's bundle with only the bottom end (z = 0) of
// each fibre clamped, in transient coupled flow (seed Fig. 4-5). Measures the
// tip displacement history and compares the final tip displacement with
// cantilever theory under the drag per length measured in the run.
//
// Coupling step (fluid step dtF = couple_interval DEM steps):
//   1. void fraction from the particle positions (transient: q = -dn/dt)
//   2. cell fields -> interpolation -> forces with the current fluid state
//   3. exchange deposition (semi-implicit beta, beta Up) into the medium
//   4. one backward-Euler fluid step of dtF
//   5. drag coefficient c and fluid velocity re-sampled with the new fluid state,
//      frozen over the interval; every DEM step the particle gets
//      c_eff (uf - v) with the particle's current velocity v and
//      c_eff = m/dt (1 - exp(-c dt/m)) (exact relaxation over one DEM step,
//      = c when m/c >> dt), so the drag stays stable and follows the particle
//      even though m/c is far shorter than the coupling step.
//   6. couple_interval DEM steps.
// docs/bending.md explains the choices.
#include "app/BundleOptions.h"
#include "app/DemOptions.h"
#include "app/FluidOptions.h"
#include "app/Scene.h"
#include "couple/Exchange.h"
#include "couple/FluidForces.h"
#include "couple/Interpolation.h"
#include "couple/VoidFraction.h"
#include "dem/FibreBuilder.h"
#include "fvm/FlowDiagnostics.h"
#include "io/Checkpoint.h"
#include <algorithm>
#include <cmath>
#include <memory>

namespace app {
namespace {

const double kPi = 3.14159265358979323846;

class BendingScene : public Scene {
public:
  std::vector<std::string> defaultEffects() const override { return {"flow", "motion", "bonds", "drag"}; }
  std::vector<int> grid() const override { return {set_.grid.cells[0], set_.grid.cells[1], set_.grid.cells[2]}; }
  std::string fluidMode() const override { return "transient coupled solve (implicit fluid steps, DEM sub-steps)"; }

  void readOptions(OptionReader &opt) override {
    mesh::GridSpec def;
    def.length = {0.015, 0.0008, 0.0032};
    def.cells = {96, 4, 16};
    def.sideY = mesh::SideKind::Periodic;
    def.sideZ = mesh::SideKind::Slip;
    set_.read(opt, def);
    fibre_.read(opt, opt.helpOnly() ? 0.0032 : set_.grid.length[2]);
    opt.group("Bundle");
    bundle_.readBundle(opt);
    bundle_.readLayout(opt);
    bundle_.readBalance(opt, 65.0); // -balance, -balance_particle_weight (measured cost ratio), -balance_min_width
    n_ = bundle_.porosity;
    thickness_ = bundle_.thickness;
    opt.group("bending scene: coupling");
    interval_ = opt.integer("-couple_interval", 0, "DEM steps per fluid step; 0: from -flow_cfl and the DEM step", 0);
    endTime_ = opt.real("-end_time", 0.02, "s", "simulated time", 0.0, 1e300, true);
    outInterval_ = opt.real("-output_interval", 0.0, "s", "simulated time between history rows; 0: every fluid step", 0.0);
    bundle_.readVoidFraction(opt);
    damping_ = opt.real("-damping_coefficient", 0.7, "", "local damping alpha (with effect 'damping')", 0.0, 1.0, false);
    opt.group("Checkpoint and restart");
    ckInterval_ = opt.real("-checkpoint_interval", 0.0, "s",
                           "simulated time between checkpoints (DIR/checkpoint.h5, replaced atomically; one more at the "
                           "end); 0: none",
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
    for (const char *e : {"flow", "motion", "bonds"})
      if (!ctx.effects.has(e))
        throw InputError(std::string("the bending scene moves bonded fibres in a flow: effect '") + e + "' must be active");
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
    cells_ = std::make_unique<fvm::CellFields>(*grid_);

    // Bundle layout (the permeability scene's), bottom end clamped at z = 0.
    dem::FibreSpec f = fibre_.fibre;
    f.ends = dem::EndCondition::BottomFixed;
    layout_ = bundle_.layout(f, *grid_, 0.0);
    nsf_ = layout_.spheresPerFibre;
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
    cfg.dtSafety = fibre_.dtSafety;
    dem_ = std::make_unique<dem::DemSystem>(grid_->decomposition(), cfg);
    effects_ = ctx.effects.list();
    Vec savedMedium = nullptr; // the checkpoint's medium, put back after the set-up void fraction
    if (!restart_.empty()) {
      nGlobal_ = (long)layout_.centres.size() * nsf_;
      DMCreateGlobalVector(medium_->dm(), &savedMedium);
      io::Restored rs;
      try {
        rs = io::readCheckpoint(ctx.comm, restart_, record(0, 0), solver_->state(), savedMedium);
        dem_->restoreState(rs.dem, !dtGiven_, fibre_.dt);
      } catch (const std::exception &e) {
        VecDestroy(&savedMedium);
        throw InputError(e.what());
      }
      startStep_ = (long)rs.run.clock.at("fluid_step");
      startTime_ = rs.run.clock.at("time");
      startOutput_ = rs.run.clock.at("output_time");
      if (!intervalGiven_) interval_ = (int)rs.run.clock.at("couple_interval");
    } else {
      nGlobal_ = dem::addBundle(*dem_, f, layout_, 0.0);
      try {
        dem_->setup(fibre_.dt);
      } catch (const std::invalid_argument &e) {
        throw InputError(e.what());
      }
    }
    dtDem_ = dem_->timeStep();

    vf_ = std::make_unique<couple::VoidFraction>(*grid_, bundle_.voidFraction());
    try {
      vfReport_ = vf_->compute(dem_->particles(), *medium_);
    } catch (const std::invalid_argument &e) {
      VecDestroy(&savedMedium);
      throw InputError(e.what());
    }
    if (savedMedium) { // porosity and its previous level as the interrupted run had them
      VecCopy(savedMedium, medium_->global());
      VecDestroy(&savedMedium);
    }
    interp_ = std::make_unique<couple::Interpolation>(*grid_, set_.fluid.viscosity);
    exchange_ = std::make_unique<couple::ExchangeDeposition>(*grid_);
    couple::FluidForceParams fp;
    fp.drag = fx.has("drag");
    fp.pressureGradient = fx.has("pressure_gradient_force");
    fp.buoyancy = fx.has("buoyancy");
    fp.viscous = fx.has("viscous_force");
    fp.density = set_.fluid.density;
    fp.viscosity = set_.fluid.viscosity;
    fp.gravity[0] = fp.gravity[1] = 0;
    fp.gravity[2] = -9.81;
    forces_ = std::make_unique<couple::FluidForces>(fp);

    // Fluid step: the CFL bound with the interstitial velocity the densest cell
    // would see (U / n_min), in whole DEM steps.
    double hmin = std::min({grid_->h(0), grid_->h(1), grid_->h(2)});
    const double nmin = std::max(bundle_.porosityFloor, vfReport_.minPorosity);
    const double uEst = std::max(set_.inletVelocity, 1e-12) / nmin;
    const double dtCfl = set_.solver.cfl * hmin / uEst;
    if (interval_ == 0) interval_ = (int)std::max(1.0, std::floor(dtCfl / dtDem_ * (1 + 1e-12)));
    dtFluid_ = interval_ * dtDem_;
    if (!restart_.empty() && std::fabs(startTime_ / dtFluid_ - startStep_) > 1e-6) {
      // A changed step: count steps from the checkpoint's time.
      startStep_ = (long)std::llround(startTime_ / dtFluid_);
      if (std::fabs(startTime_ / dtFluid_ - startStep_) > 1e-6)
        throw InputError("-restart " + restart_ + ": checkpoint time " + fmt(startTime_) +
                         " s is not a whole number of fluid steps of " + fmt(dtFluid_) +
                         " s (choose -couple_interval/-dem_dt so it is, or keep the checkpoint's)");
    }
    fluidSteps_ = std::max(1L, (long)std::ceil(endTime_ / dtFluid_ - 1e-9));
    if (!restart_.empty() && fluidSteps_ <= startStep_)
      throw InputError("-end_time " + fmt(endTime_) + " s is not after the checkpoint time " + fmt(startTime_) +
                       " s of -restart " + restart_);
    ctx.say("  bundle: %zu fibres of %d spheres (%ld spheres), %s, porosity %.4f (target %.4f), bottom clamped, void "
            "fraction %s (min cell porosity %.4f)\n",
            layout_.centres.size(), nsf_, nGlobal_, bundle_.arrangement.c_str(), layout_.porosity, n_,
            bundle_.voidFractionMethod.c_str(),
            vfReport_.minPorosity);
    ctx.say("  DEM time step %.4g s (critical %.4g s); fluid step %.4g s = %d DEM steps (CFL bound %.4g s at "
            "u = U/n_min = %.4g m/s, -flow_cfl %g)\n",
            dtDem_, dem_->criticalTimeStep(), dtFluid_, interval_, dtCfl, uEst, set_.solver.cfl);
    ctx.say("  transient to %.4g s: %ld fluid steps, %ld DEM steps\n", endTime_, fluidSteps_, fluidSteps_ * interval_);
    if (!restart_.empty())
      ctx.say("  restart from %s at t = %.6g s (fluid step %ld, DEM step %ld)\n", restart_.c_str(), startTime_,
              startStep_, dem_->stepCount());
    if (ckInterval_ > 0)
      ctx.say("  checkpoint every %.4g s to %s\n", ckInterval_, ctx.out.file("checkpoint.h5").c_str());
    snapshot_ = std::make_unique<io::Checkpoint>(grid_->dm(), medium_->dm());
    if (dtFluid_ > 1.5 * dtCfl)
      ctx.say("  note: -couple_interval %d gives a fluid step %.3g times the CFL bound\n", interval_, dtFluid_ / dtCfl);

    // The frozen coupling of each particle (c, uf, other forces) travels with it
    // (dem::Particles coupling payload), so the hook needs no other rank's data.
    dem_->addForceHook([](dem::DemSystem &s) {
      dem::Particles &P = s.particles();
      const double dt = s.timeStep();
      for (int i = 0; i < P.nlocal; ++i) P.fext[i] = couplingForce(P, i, dt);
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
    double tLast = t0, tOut = restarted ? startOutput_ : 0.0;
    double tipMax = 0, tipMean = 0;
    tipDisplacement(ctx.comm, tipMax, tipMean);
    if (!hist.continued()) hist.row({startTime_, tipMax, tipMean});
    long linear = 0;
    int maxPicard = 0;
    double time = startTime_, maxCfl = 0;
    double tCheck = startTime_;
    long long ckBytes = 0;
    int checkpoints = 0;
    double ckSeconds = 0, captureSeconds = 0;
    snapshot_->capture(record(startStep_, tOut), solver_->state(), medium_->global(), *dem_);
    // A failed step keeps the last good state: the snapshot of the step before.
    auto keepLastGood = [&](const std::string &why) {
      const std::string path = ctx.out.file("last_good.h5");
      try {
        snapshot_->write(ctx.comm, path);
        failure = why + "; the last good state (t = " + fmt(snapshot_->run().clock.at("time")) + " s) is in " + path +
                  " (resume with -restart " + path + ")";
      } catch (const io::CheckpointError &e) {
        failure = why + "; the last good state could not be written: " + e.what();
      }
      return false;
    };
    for (long st = startStep_ + 1; st <= fluidSteps_; ++st) {
      // 1-3: void fraction, forces with the current fluid, exchange into the medium.
      PetscLogStagePush(ctx.effects.stage("drag"));
      try { // moved particles can overfill cells beyond what the floor can place
        vfReport_ = vf_->compute(dem_->particles(), *medium_, couple::PorosityUpdate::Transient, dtFluid_);
      } catch (const std::exception &e) {
        PetscLogStagePop();
        return keepLastGood("void fraction at fluid step " + std::to_string(st) + ": " + e.what());
      }
      sampleForces();
      exchange_->deposit(vf_->footprints(), pf_.coefficient.data(), up_.data(), pf_.fluidExplicit.data(), *medium_);
      PetscLogStagePop();
      // 4: one fluid step.
      PetscLogStagePush(ctx.effects.stage("flow"));
      auto rep = solver_->step(*medium_, dtFluid_);
      PetscLogStagePop();
      if (!rep.converged) return keepLastGood("fluid step " + std::to_string(st) + " did not converge: " + rep.reason);
      linear += rep.linearIterations;
      maxPicard = std::max(maxPicard, rep.picardIterations);
      maxCfl = std::max(maxCfl, solver_->convectiveRate() * dtFluid_);
      // 5: forces with the new fluid velocity, frozen over the DEM sub-steps.
      PetscLogStagePush(ctx.effects.stage("drag"));
      sampleForces();
      storeCoupling();
      PetscLogStagePop();
      // 6: DEM.
      PetscLogStagePush(ctx.effects.stage("motion"));
      dem_->run(interval_);
      PetscLogStagePop();
      time = st * dtFluid_;
      tipDisplacement(ctx.comm, tipMax, tipMean);
      if (!std::isfinite(tipMax) || !std::isfinite(tipMean) || tipMax > fibreSpec_.length)
        return keepLastGood("diverged at t = " + fmt(time) + " s (fluid step " + std::to_string(st) + ", DEM step " +
                            std::to_string(dem_->stepCount()) + "): tip displacement " + fmt(tipMax) + " m " +
                            (std::isfinite(tipMax) ? "exceeds the fibre length" : "is not a number") +
                            "; reduce -dem_dt (or -dem_dt_safety) or -couple_interval");
      const double vmax = dem_->maxSpeed();
      if (!std::isfinite(vmax))
        return keepLastGood("diverged at t = " + fmt(time) + " s (fluid step " + std::to_string(st) + ", DEM step " +
                            std::to_string(dem_->stepCount()) +
                            "): a particle speed is not a number; reduce -dem_dt (or -dem_dt_safety) or -couple_interval");
      if (time >= tOut + outInterval_ * (1 - 1e-9) || st == fluidSteps_) {
        hist.row({time, tipMax, tipMean});
        tOut = time;
      }
      const double c0 = MPI_Wtime();
      snapshot_->capture(record(st, tOut), solver_->state(), medium_->global(), *dem_);
      captureSeconds += MPI_Wtime() - c0;
      if (ckInterval_ > 0 && (time >= tCheck + ckInterval_ * (1 - 1e-9) || st == fluidSteps_)) {
        try {
          const double w0 = MPI_Wtime();
          ckBytes = snapshot_->write(ctx.comm, ctx.out.file("checkpoint.h5"));
          ckSeconds += MPI_Wtime() - w0;
        } catch (const io::CheckpointError &e) {
          failure = e.what();
          return false;
        }
        tCheck = time;
        ++checkpoints;
      }
      const double now = MPI_Wtime();
      if (now - tLast >= 2.0 || st == fluidSteps_) {
        tLast = now;
        const double el = now - t0, left = el * (fluidSteps_ - st) / st;
        ctx.say("  step %ld/%ld (DEM %ld)  t %.4g s  tip %.4g m (mean %.4g m)  elapsed %.1f s  left ~%.1f s\n", st,
                fluidSteps_, dem_->stepCount(), time, tipMax, tipMean, el, left);
      }
    }

    {
      const dem::Particles &Pw = dem_->particles();
      static_assert(sizeof(dem::V3) == 3 * sizeof(double), "V3 is three packed doubles");
      const bool any = Pw.nlocal > 0; // a rank may own no particles
      writeParticles(ctx.comm, ctx.out.path(), "particles", Pw.nlocal, any ? &Pw.x[0].x : nullptr, Pw.r.data(),
                     any ? &Pw.v[0].x : nullptr, Pw.gid.data());
    }
    // Beam theory with the drag per length measured at the end: per fibre, the
    // fluid force on its free spheres over the length from the clamp.
    const int nf = (int)layout_.centres.size();
    const double Lb = layout_.spacing, d = fibreSpec_.diameter;
    const double L = (nsf_ - clamped_) * Lb;
    const double E = fibre_.bond.normalStiffness * Lb, I = kPi * std::pow(d, 4) / 64;
    std::vector<double> loc(3 * (size_t)nf, 0.0), glob(3 * (size_t)nf, 0.0); // q_x L, discrete theory, tip x
    const dem::Particles &P = dem_->particles();
    const double dt = dem_->timeStep();
    for (int i = 0; i < P.nlocal; ++i) {
      const int fib = (int)(P.gid[i] / nsf_), k = (int)(P.gid[i] % nsf_);
      if (k < clamped_) continue;
      const double Fx = couplingForce(P, i, dt)[0];
      const double a = (k - clamped_ + 1) * Lb; // distance from the clamp
      loc[3 * fib] += Fx;
      loc[3 * fib + 1] += Fx * a * a * (3 * L - a) / (6 * E * I);
      if (k == nsf_ - 1) loc[3 * fib + 2] = P.x[i][0] - layout_.centres[fib][0];
    }
    MPI_Allreduce(loc.data(), glob.data(), 3 * nf, MPI_DOUBLE, MPI_SUM, ctx.comm);
    double qMean = 0, tipX = 0, disc = 0, worst = 0;
    for (int fi = 0; fi < nf; ++fi) {
      const double q = glob[3 * fi] / L;
      qMean += q / nf;
      tipX += glob[3 * fi + 2] / nf;
      disc += glob[3 * fi + 1] / nf;
      const double th = q * std::pow(L, 4) / (8 * E * I);
      if (th != 0) worst = std::max(worst, std::fabs(glob[3 * fi + 2] / th - 1));
    }
    const double theory = qMean * std::pow(L, 4) / (8 * E * I);
    ctx.say("  final tip displacement %.5g m (max), %.5g m (mean along x); drag per length %.5g N/m -> q L^4/(8 E I) = "
            "%.5g m (%+.2f %%), discrete-load beam %.5g m\n",
            tipMax, tipX, qMean, theory, theory != 0 ? 100 * (tipX / theory - 1) : 0.0, disc);

    writeFluidFields(ctx.comm, ctx.out.path(), *grid_, *solver_, *medium_, *cells_);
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
        .set("fluid_steps", (int)fluidSteps_)
        .set("simulated_time_s", time)
        .set("dem_dt_s", dtDem_)
        .set("critical_dt_s", dem_->criticalTimeStep())
        .set("fluid_dt_s", dtFluid_)
        .set("couple_interval", interval_)
        .set("max_cfl", maxCfl)
        .set("linear_iterations", (int)linear)
        .set("velocity_preconditioner", solver_->velocityPreconditioner())
        .set("pressure_preconditioner", pressurePreconditioner(*solver_))
      .set("pressure_preconditioner", pressurePreconditioner(*solver_))
        .set("max_picard_iterations", maxPicard)
        .set("superficial_velocity", set_.inletVelocity)
        .set("viscosity", set_.fluid.viscosity)
        .set("fibre_diameter", d)
        .set("fibre_length", fibreSpec_.length)
        .set("beam_length_m", L)
        .set("youngs_modulus_Pa", E)
        .set("second_moment_m4", I)
        .set("drag_per_length_N_per_m", qMean)
        .set("beam_theory_tip_displacement_m", theory)
        .set("beam_theory_relative_error", theory != 0 ? tipX / theory - 1 : 0.0)
        .set("beam_theory_worst_fibre_relative_error", worst)
        .set("beam_theory_discrete_tip_displacement_m", disc)
        .set("fibres", nf)
        .set("spheres", (int)nGlobal_)
        .set("porosity", n_)
        .set("achieved_porosity", layout_.porosity)
        .set("bundle_thickness", thickness_)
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
    return true;
  }

private:
  // Forces on the owned particles from the current fluid state (into pf_, up_).
  void sampleForces() {
    const dem::Particles &P = dem_->particles();
    const int n = P.nlocal;
    cells_->fill(solver_->assembler(), *grid_, *medium_, solver_->state());
    interp_->update(cells_->velocity, cells_->pressure, medium_.get());
    r_.resize(n);
    up_.resize(3 * (size_t)n);
    x_.resize(3 * (size_t)n);
    uf_.resize(3 * (size_t)n);
    nf_.resize(n);
    for (int i = 0; i < n; ++i) {
      r_[i] = P.r[i];
      for (int c = 0; c < 3; ++c) {
        up_[3 * i + c] = P.v[i][c];
        x_[3 * i + c] = P.x[i][c];
      }
    }
    interp_->sampleFootprint(vf_->footprints(), uf_.data(), nf_.data());
    const auto &fp = forces_->params();
    const double *gp = nullptr, *dtau = nullptr;
    if (fp.pressureGradient || fp.viscous) {
      samples_.resize(n);
      interp_->sample(x_.data(), n, samples_.data());
      gradP_.resize(3 * (size_t)n);
      divTau_.resize(3 * (size_t)n);
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
          gradP_[3 * i + c] = samples_[i].gradP[c];
          divTau_[3 * i + c] = samples_[i].divTau[c];
        }
      gp = gradP_.data();
      dtau = divTau_.data();
    }
    forces_->compute(n, r_.data(), up_.data(), uf_.data(), nf_.data(), gp, dtau, pf_);
    if (pf_.fluidExplicit.size() < 3 * (size_t)n) pf_.fluidExplicit.assign(3 * (size_t)n, 0.0);
  }
  // Every rank gets (c, uf, other forces) of every particle by gid, so the DEM
  // sub-steps find them whichever rank a particle migrates to.
  // Stores each owned particle's frozen coupling in its migrating payload.
  void storeCoupling() {
    dem::Particles &P = dem_->particles();
    const bool drag = forces_->params().drag && !pf_.drag.empty();
    for (int i = 0; i < P.nlocal; ++i) {
      P.couplingCoef[i] = drag ? pf_.c[i] : 0.0;
      for (int c = 0; c < 3; ++c) {
        P.couplingVel[i][c] = uf_[3 * i + c];
        P.couplingForce[i][c] = pf_.total[3 * i + c] - (drag ? pf_.drag[3 * i + c] : 0.0);
      }
    }
  }
  // Drag relaxed exactly over one DEM step (coefficient <= m/dt, stable for any
  // response time) plus the explicit fluid forces.
  static dem::V3 couplingForce(const dem::Particles &P, int i, double dt) {
    const double c = P.couplingCoef[i], m = P.m[i];
    const double ce = c > 0 ? m / dt * (1 - std::exp(-c * dt / m)) : 0.0;
    dem::V3 f;
    for (int k = 0; k < 3; ++k) f[k] = ce * (P.couplingVel[i][k] - P.v[i][k]) + P.couplingForce[i][k];
    return f;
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
  io::RunRecord record(long fluidStep, double outputTime) const {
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
                  {"voidfraction_method", bundle_.voidFractionMethod}};
    r.clock = {{"fluid_step", (double)fluidStep},
               {"time", fluidStep * dtFluid_},
               {"output_time", outputTime},
               {"couple_interval", (double)interval_},
               {"fluid_dt", dtFluid_}};
    return r;
  }

  FluidSetup set_;
  FibreSetup fibre_;
  double ckInterval_ = 0, startTime_ = 0, startOutput_ = 0;
  std::string restart_;
  bool dtGiven_ = false, intervalGiven_ = false;
  long startStep_ = 0;
  std::vector<std::string> effects_;
  std::unique_ptr<io::Checkpoint> snapshot_;
  dem::FibreSpec fibreSpec_;
  double n_ = 0.65, thickness_ = 0.005, endTime_ = 0.02, outInterval_ = 0, damping_ = 0.7;
  BundleSetup bundle_;
  int interval_ = 0, nsf_ = 0, clamped_ = 1;
  long nGlobal_ = 0, fluidSteps_ = 0;
  double dtDem_ = 0, dtFluid_ = 0;
  dem::BundleLayout layout_;
  std::unique_ptr<mesh::Grid> grid_;
  std::unique_ptr<fvm::Medium> medium_;
  std::unique_ptr<fvm::FlowSolver> solver_;
  std::unique_ptr<fvm::CellFields> cells_;
  std::unique_ptr<dem::DemSystem> dem_;
  std::unique_ptr<couple::VoidFraction> vf_;
  couple::VoidFractionReport vfReport_;
  std::unique_ptr<couple::Interpolation> interp_;
  std::unique_ptr<couple::ExchangeDeposition> exchange_;
  std::unique_ptr<couple::FluidForces> forces_;
  couple::ParticleForces pf_;
  std::vector<double> r_, up_, x_, uf_, nf_, gradP_, divTau_;
  std::vector<couple::FluidSample> samples_;
};

} // namespace
SceneEntry bendingScene() {
  return {"bending", "fibre bundle, bottom ends clamped, transient coupled flow: tip displacement (seed Fig. 4-5)",
          [] { return std::unique_ptr<Scene>(new BendingScene); }};
}
} // namespace app
