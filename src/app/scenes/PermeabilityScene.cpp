// permeability: transverse flow through a bundle of parallel fibres, both ends
// fixed (seed Fig. 2-3). The fibres are chains of spheres along z, each sphere
// standing for the fibre segment around it (-fibre_volume); with both ends fixed
// they are fixed geometry: the void fraction is computed once, the drag of the
// registered closure (-drag_closure) follows the flow inside the steady (Picard)
// solve through the coupled step (couple::Coupler), and no DEM integration runs.
//   -bundle_model particles   (default) the spheres, void fraction by -couple_voidfraction
//   -bundle_model homogeneous a uniform bed of the same fibres (no particles): one
//                             bed element per cell through the same coupled step
//   -balance particles        DMDA ownership ranges weighted by cells + spheres per rank (docs/scaling.md)
#include "app/BundleOptions.h"
#include "app/DemOptions.h"
#include "app/ParticleOutput.h"
#include "app/scenes/ZoneFlow.h"
#include "couple/Coupler.h"
#include "couple/SphereBox.h"
#include "dem/FibreBuilder.h"
#include "sys/PetscError.h"
#include <cmath>

namespace app {
namespace {

// -balance_particle_weight default: the measured work of one sphere per Picard
// iteration (drag stage) over that of one fluid cell (flow stage), docs/scaling.md.
const double kParticleWeight = 0.02;

class PermeabilityScene : public ZoneFlow {
public:
  std::vector<std::string> defaultEffects() const override { return {"flow", "drag", "pressure_gradient_force"}; }
  // Fixed fibres: nothing moves, so only the forces of the fluid on them run.
  std::vector<std::string> supportedEffects() const override {
    return {"flow", "drag", "pressure_gradient_force", "viscous_force"};
  }
  std::vector<std::string> requiredEffects() const override { return {"flow", "drag"}; }
  void readOptions(OptionReader &opt) override {
    mesh::GridSpec def;
    def.length = {0.015, 0.0008, 0.0008};
    def.cells = {96, 4, 4};
    def.sideY = mesh::SideKind::Periodic;
    def.sideZ = mesh::SideKind::Slip;
    readCommon(opt, def);
    opt.group("Fibres and bundle");
    fibre_.diameter = opt.real("-fibre_diameter", 80e-6, "m", "fibre (sphere) diameter d", 0.0, 1e300, true);
    fibre_.spacingRatio = opt.real("-fibre_sphere_spacing", 1.0, "",
                                   "largest sphere centre distance over d (the chain covers the fibre exactly)", 0.5,
                                   2.0);
    fibre_.volume = readFibreVolume(opt);
    fibre_.ends = dem::EndCondition::BothFixed;
    bundle_.readBundle(opt);
    thickness_ = bundle_.thickness;
    model_ = opt.text("-bundle_model", "particles", "fibres as spheres, or a homogeneous bed of the same fibres",
                      {"particles", "homogeneous"});
    fibre_.length = readFibreLength(opt, set_.grid.length[2], "the domain height Lz");
    bundle_.readLayout(opt);
    if (model_ == "particles" || opt.helpOnly()) {
      bundle_.readVoidFraction(opt);
      bundle_.readBalance(opt, kParticleWeight);
    }
    coupling_.readCoupling(opt);
    if (opt.helpOnly()) return;
    bundle_.checkFits(set_.grid, fibre_.length);
    if (fibre_.diameter > std::min(set_.grid.length[1], thickness_))
      throw InputError("-fibre_diameter " + fmt(fibre_.diameter) + " m does not fit in the bundle (-bundle_thickness " +
                       fmt(thickness_) + " m, -domain_size Ly " + fmt(set_.grid.length[1]) + " m)");
    // Fibres the bundle holds: more than a run can build is refused before any work.
    const double fibres = bedFibres();
    if (model_ == "particles" && !(fibres <= 1e7))
      throw InputError("-fibre_diameter " + fmt(fibre_.diameter) + " m gives " + fmt(fibres) +
                       " fibres in the bundle (-fibre_porosity, -bundle_thickness, -domain_size Ly): at most 1e7");
    try {
      spheresPerFibre_ = dem::spheresPerFibre(fibre_);
    } catch (const std::invalid_argument &e) {
      throw InputError(e.what());
    }
  }
  void setup(RunContext &ctx) override {
    if (model_ == "particles") {
      // The decomposition (balanced or PETSc's) is fixed before the grid is built.
      set_.grid = bundle_.balancedGrid(ctx.comm, set_.grid, fibre_, zBase());
    }
    ZoneFlow::setup(ctx);
    if (model_ == "particles") {
      const mesh::Decomposition &dec = grid_->decomposition();
      std::string own[3];
      for (int d = 0; d < 3; ++d)
        for (int n : cellsPerRank(d)) own[d] += (own[d].empty() ? "" : ",") + std::to_string(n);
      ctx.say("  decomposition (-balance %s): %d x %d x %d ranks, cells per rank x [%s] y [%s] z [%s]\n",
              bundle_.balance.c_str(), dec.procs()[0], dec.procs()[1], dec.procs()[2], own[0].c_str(), own[1].c_str(),
              own[2].c_str());
    }
  }
  // Not used: the medium is the coupled step's (buildMedium).
  void zoneCell(double &n, double &beta) const override {
    n = 1;
    beta = 0;
  }
  void buildMedium(RunContext &ctx) override {
    couple::VoidFractionParams vf;
    if (model_ == "homogeneous") {
      // The zone's cells are the bed: one element per cell, all of it in its own cell,
      // so a uniform bed has no fibre-scale structure for a filter to remove.
      vf.method = couple::VoidFractionMethod::Centre;
      buildBed();
    } else {
      buildParticles(ctx);
      vf = bundle_.voidFraction(layout_, set_.grid, fibre_.diameter, dem::chainSpacing(fibre_));
    }
    const couple::CouplerSettings cs =
        coupling_.settings(bundle_, vf, fibre_.diameter, set_.fluid.density, set_.fluid.viscosity, ctx.effects);
    try {
      coupler_ = std::make_unique<couple::Coupler>(*grid_, cs);
    } catch (const std::invalid_argument &e) {
      throw InputError(e.what());
    }
    if (model_ == "particles")
      ctx.say("  bundle: %zu fibres of %d spheres (%ld spheres), %s, porosity %.4f (target %.4f), each sphere a %s, "
              "void fraction %s\n",
              layout_.centres.size(), layout_.spheresPerFibre, globalSpheres_, bundle_.arrangement.c_str(),
              layout_.porosity, bundle_.porosity,
              fibre_.volume == dem::FibreVolume::Cylinder ? "fibre segment" : "sphere",
              bundle_.voidFractionMethod.c_str());
    ctx.say("%s", CouplingSetup::describe(*coupler_).c_str());
    try {
      vfReport_ = coupler_->voidFraction(view_, *medium_);
    } catch (const std::invalid_argument &e) {
      throw InputError(e.what());
    }
    coupler_->attachSteady(*solver_, view_, ctx.effects.stage("drag"));
  }
  void results(Json &s, double dp) const override {
    const double U = set_.inletVelocity, mu = set_.fluid.viscosity, d = fibre_.diameter;
    const double K = U * mu * thickness_ / dp;
    // The uniform bed's closed form at the porosity the fluid sees in the bundle.
    const double Kclosed =
        couple::uniformBedPermeability(*coupler_->closure(), coupler_->settings().closureParams, fluidPorosity(), U);
    s.set("porosity", bundle_.porosity)
        .set("fibre_diameter", d)
        .set("bundle_thickness", thickness_)
        .set("bundle_thickness_requested", bundle_.thickness)
        .set("bundle_model", model_)
        .set("permeability_m2", K)
        .set("dimensionless_permeability", K / (d * d))
        .set("reynolds_number", set_.fluid.density * U * d / mu)
        .set("drag_closure", coupler_->settings().closure)
        .set("drag_closure_arrangement", couple::fibreArrangementName(coupler_->settings().closureParams.arrangement))
        .set("closure_permeability_m2", Kclosed)
        .set("closure_dimensionless_permeability", Kclosed / (d * d))
        .set("closure_relative_error", K / Kclosed - 1)
        .set("fibre_volume", fibre_.volume == dem::FibreVolume::Cylinder ? "cylinder" : "sphere")
        .set("fluid_porosity", fluidPorosity())
        .set("spheres_per_fibre", spheresPerFibre_)
        .set("sphere_spacing_m", dem::chainSpacing(fibre_))
        .set("solid_volume_error", vfReport_.solidVolume / cylinderVolume() - 1)
        .set("filter_width_m", 2 * coupler_->settings().voidFraction.kernel.halfWidth[0])
        .set("filter_reach_cells", coupler_->voidFractionObject().reach());
  }
  void finishRun(RunContext &ctx, Json &s, double dp) override {
    // The forces of the converged flow on the fibres, and the mixture's balance:
    // in Model A the drag and the pressure-gradient force together carry the drop.
    const couple::ParticleForces &f = coupler_->sampleForces(view_, *solver_, *medium_);
    double F[3] = {0, 0, 0}; // drag, pressure gradient, viscous (x)
    for (int i = 0; i < view_.n; ++i) {
      F[0] += f.drag[3 * i];
      F[1] += f.pressureGradient[3 * i];
      F[2] += f.viscous[3 * i];
    }
    sys::petscCheck(MPI_Allreduce(MPI_IN_PLACE, F, 3, MPI_DOUBLE, MPI_SUM, ctx.comm), "MPI_Allreduce");
    const double area = set_.grid.length[1] * set_.grid.length[2];
    s.set("drag_force_N", F[0])
        .set("pressure_gradient_force_N", F[1])
        .set("viscous_force_N", F[2])
        .set("momentum_balance_error", (F[0] + F[1] + F[2]) / (dp * area) - 1);
    if (model_ != "particles") return;
    std::vector<io::Column> columns = {{"position", 3, x_.data()}, {"radius", 1, r_.data()}, {"velocity", 3, nullptr},
                                       {"id", 1, nullptr}};
    addFluidForceColumns(f, coupler_->settings().forces, columns);
    io::writeParticleFile(ctx.comm, ctx.out.path(), "particles", view_.n, columns);
    s.set("fibres", (int)layout_.centres.size())
        .set("spheres", (int)globalSpheres_)
        .set("achieved_porosity", layout_.porosity)
        .set("fibre_arrangement", bundle_.arrangement)
        .set("voidfraction_method", bundle_.voidFractionMethod)
        .set("porosity_floor_hits", (int)vfReport_.floorHits)
        .set("min_cell_porosity", vfReport_.minPorosity);
    // Load per rank (the cost model of -balance) and the measured drag work per rank.
    const mesh::Int3 c = grid_->ownedCount();
    const mesh::RankLoad load =
        mesh::rankLoad(ctx.comm, (long)c[0] * c[1] * c[2], (long)r_.size(), bundle_.partitionCost());
    double t[2] = {coupler_->particleSeconds(), coupler_->particleSeconds()};
    sys::petscCheck(MPI_Allreduce(MPI_IN_PLACE, &t[0], 1, MPI_DOUBLE, MPI_MAX, ctx.comm), "MPI_Allreduce");
    sys::petscCheck(MPI_Allreduce(MPI_IN_PLACE, &t[1], 1, MPI_DOUBLE, MPI_SUM, ctx.comm), "MPI_Allreduce");
    const double tMean = t[1] / ctx.ranks;
    const mesh::Decomposition &dec = grid_->decomposition();
    std::vector<int> own[3] = {cellsPerRank(0), cellsPerRank(1), cellsPerRank(2)};
    s.set("balance", bundle_.balance)
        .set("balance_particle_weight", bundle_.balanceParticleWeight)
        .set("procs", std::vector<int>{dec.procs()[0], dec.procs()[1], dec.procs()[2]})
        .set("ownership_x", own[0])
        .set("ownership_y", own[1])
        .set("ownership_z", own[2])
        .set("cells_per_rank_max", (int)load.cellsMax)
        .set("cells_per_rank_mean", load.cellsMean)
        .set("particles_per_rank_max", (int)load.particlesMax)
        .set("particles_per_rank_mean", load.particlesMean)
        .set("particle_imbalance", load.particleImbalance())
        .set("work_imbalance", load.workImbalance())
        .set("particle_time_max_s", t[0])
        .set("particle_time_mean_s", tMean)
        .set("particle_time_imbalance", tMean > 0 ? t[0] / tMean : 1.0);
  }

private:
  // Cells each rank slab holds along direction d (the DMDA ownership ranges).
  std::vector<int> cellsPerRank(int d) const {
    const auto &cuts = grid_->decomposition().cuts(d);
    std::vector<int> n;
    for (size_t p = 0; p + 1 < cuts.size(); ++p) n.push_back((int)std::llround((cuts[p + 1] - cuts[p]) / grid_->h(d)));
    return n;
  }
  double zBase() const { return 0.5 * (set_.grid.length[2] - fibre_.length); } // fibres centred in z
  // Solid volume of the bundle's fibres as cylinders, and the porosity the fluid sees
  // in the bundle (1 - deposited solid / bundle volume).
  double cylinderVolume() const {
    const double fibres = model_ == "particles" ? (double)layout_.centres.size() : bedFibres();
    return fibres * 0.25 * M_PI * fibre_.diameter * fibre_.diameter * fibre_.length;
  }
  // The (fractional) number of fibres a bundle of the current thickness holds at the porosity asked.
  double bedFibres() const {
    return (1 - bundle_.porosity) * thickness_ * set_.grid.length[1] / (0.25 * M_PI * fibre_.diameter * fibre_.diameter);
  }
  double fluidPorosity() const {
    return 1 - vfReport_.solidVolume / (thickness_ * set_.grid.length[1] * fibre_.length);
  }
  void buildParticles(RunContext &ctx) {
    layout_ = bundle_.layout(fibre_, *grid_, 0.0);
    thickness_ = layout_.thickness; // holds the whole fibres at the porosity asked
    const mesh::Decomposition &dec = grid_->decomposition();
    const int nsf = layout_.spheresPerFibre;
    const std::vector<double> all = sphereCentres(fibre_, layout_, zBase());
    for (auto *v : {&x_, &r_, &vol_, &seg_, &axis_}) v->clear();
    for (size_t i = 0; i < all.size(); i += 3) {
      if (dec.ownerOf(&all[i]) != dec.rank()) continue;
      const int k = (int)((i / 3) % nsf);
      x_.insert(x_.end(), &all[i], &all[i] + 3);
      r_.push_back(0.5 * fibre_.diameter);
      vol_.push_back(dem::segmentVolume(fibre_, k));
      seg_.push_back(dem::segmentLength(fibre_, k));
      axis_.insert(axis_.end(), {0.0, 0.0, 1.0});
    }
    long mine = (long)r_.size();
    sys::petscCheck(MPI_Allreduce(&mine, &globalSpheres_, 1, MPI_LONG, MPI_SUM, ctx.comm), "MPI_Allreduce");
    fillView();
  }
  // The homogeneous bed: in each owned cell of the zone, one element carrying the
  // fibre length (1 - n) f V_cell / (pi d^2/4) of the cell's share f of the zone.
  void buildBed() {
    const auto s = grid_->ownedStart(), c = grid_->ownedCount();
    const double d = fibre_.diameter, section = 0.25 * M_PI * d * d, vc = grid_->cellVolume();
    // Solid per fibre length: the cylinder's, or the chain's spheres (one per spacing).
    const double solidPerLength =
        fibre_.volume == dem::FibreVolume::Cylinder ? section : M_PI * d * d * d / 6 / dem::chainSpacing(fibre_);
    for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
      for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
        for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) {
          const double f = zoneFraction(i);
          if (f <= 0) continue;
          const double length = (1 - bundle_.porosity) * f * vc / section;
          x_.insert(x_.end(), {grid_->centre(0, i), grid_->centre(1, j), grid_->centre(2, k)});
          r_.push_back(0.25 * std::min({grid_->h(0), grid_->h(1), grid_->h(2)}));
          vol_.push_back(length * solidPerLength);
          seg_.push_back(length);
          axis_.insert(axis_.end(), {0.0, 0.0, 1.0});
        }
    fillView();
  }
  void fillView() {
    view_ = couple::ParticleView{};
    view_.n = (int)r_.size();
    view_.x = x_.data();
    view_.r = r_.data();
    view_.volume = vol_.data();
    view_.segment = seg_.data();
    view_.axis = axis_.data();
  }

  dem::FibreSpec fibre_;
  int spheresPerFibre_ = 0;
  std::string model_ = "particles";
  BundleSetup bundle_;
  CouplingSetup coupling_;
  dem::BundleLayout layout_;
  long globalSpheres_ = 0;
  std::vector<double> x_, r_, vol_, seg_, axis_;
  couple::ParticleView view_;
  std::unique_ptr<couple::Coupler> coupler_;
  couple::VoidFractionReport vfReport_;
};

} // namespace
SCENE_STYLE(permeability, PermeabilityScene,
            "fibre bundle, both ends fixed, transverse flow: pressure drop and K (seed Fig. 2-3)")
} // namespace app
