// bending: options and set-up (the scene is described in BendingScene.h).
#include "app/scenes/BendingScene.h"
#include "app/ChannelFluid.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>

namespace app {

std::vector<std::string> BendingScene::supportedEffects() const {
  std::vector<std::string> all;
  for (auto &e : effectCatalog()) all.push_back(e.name);
  return all;
}

void BendingScene::readOptions(OptionReader &opt) {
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

void BendingScene::setup(RunContext &ctx) {
  fibre_.applyEffects(ctx.effects);
  {
    // -balance particles: ownership ranges from cell + sphere work; every rank box at
    // least the DEM halo max(2r, 1.1 bond) + skin <= 1.5 max(1, s) d wide.
    dem::FibreSpec fb = fibre_.fibre;
    fb.ends = dem::EndCondition::BottomFixed;
    const double halo = 1.5 * std::max(1.0, fb.spacingRatio) * fb.diameter;
    set_.grid = bundle_.balancedGrid(ctx.comm, set_.grid, fb, 0.0, halo);
  }
  buildChannelFluid(ctx.comm, set_, grid_, medium_, solver_);
  buildBundle();
  const auto &fx = ctx.effects;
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
  Vec savedMedium = startDem(ctx.comm);
  dtDem_ = dem_->timeStep();
  buildCoupler(ctx, savedMedium);
  chooseFluidStep(ctx);

  // The frozen coupling of each particle travels with it (couple's fields on the
  // particles), so the hook needs no other rank's data.
  dem_->addForceHook([](dem::DemSystem &s) {
    dem::Particles &P = s.particles();
    const couple::FrozenCoupling fc(P);
    for (int i = 0; i < P.nlocal; ++i) P.fext[i] = fc.force(P, i);
  });
  prepareChannelFluid(ctx, *solver_, *medium_);
}

// The bundle layout (the permeability scene's), bottom end clamped at z = 0.
void BendingScene::buildBundle() {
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
}

// The particles: the checkpoint's with -restart (and its medium, returned to be put back
// after the set-up void fraction), else the bundle at rest.
Vec BendingScene::startDem(MPI_Comm comm) {
  Vec savedMedium = nullptr;
  if (restart_.empty()) {
    nGlobal_ = dem::addBundle(*dem_, fibreSpec_, layout_, 0.0);
    dem_->recordForceParts(true); // the start state's outputs hold the bond forces too
    try {
      dem_->setup(fibre_.dt);
    } catch (const std::invalid_argument &e) {
      throw InputError(e.what());
    }
    dem_->recordForceParts(false);
    return savedMedium;
  }
  nGlobal_ = (long)layout_.centres.size() * nsf_;
  sys::petscCheck(DMCreateGlobalVector(medium_->dm(), &savedMedium), "DMCreateGlobalVector");
  io::Restored rs;
  try {
    rs = io::readCheckpoint(comm, restart_, record(0, 0, 0), solver_->state(), savedMedium);
    dem_->restoreState(rs.dem, !dtGiven_, fibre_.dt);
  } catch (const std::exception &e) {
    sys::petscCheck(VecDestroy(&savedMedium), "VecDestroy");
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
  return savedMedium;
}

void BendingScene::buildCoupler(const RunContext &ctx, Vec savedMedium) {
  const dem::FibreSpec &f = fibreSpec_;
  try {
    coupler_ = std::make_unique<couple::Coupler>(
        *grid_, coupling_.settings(bundle_, bundle_.voidFraction(layout_, set_.grid, f.diameter, layout_.spacing),
                                   f.diameter, set_.fluid.density, set_.fluid.viscosity, ctx.effects));
    dem_->fibreAxes(axes_);
    vfReport_ = coupler_->voidFraction(couple::viewOf(dem_->particles(), &axes_), *medium_);
  } catch (const std::invalid_argument &e) {
    sys::petscCheck(VecDestroy(&savedMedium), "VecDestroy");
    throw InputError(e.what());
  }
  if (savedMedium) { // porosity and its previous level as the interrupted run had them
    sys::petscCheck(VecCopy(savedMedium, medium_->global()), "VecCopy");
    sys::petscCheck(VecDestroy(&savedMedium), "VecDestroy");
  }
}

// Fluid step: the CFL bound with the interstitial velocity the densest cell would see
// (U / n_min), and a twentieth of the fibres' first bending period in whole DEM steps.
void BendingScene::chooseFluidStep(RunContext &ctx) {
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
}

SCENE_STYLE(bending, BendingScene,
            "fibre bundle, bottom ends clamped, transient coupled flow: tip displacement (seed Fig. 4-5)")
} // namespace app
