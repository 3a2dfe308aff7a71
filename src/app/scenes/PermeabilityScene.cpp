// permeability: transverse flow through a bundle of parallel fibres, both ends
// fixed (seed Fig. 2-3). The fibres are chains of spheres along z; with both
// ends fixed and no `motion` they are fixed geometry: the void fraction is
// computed once, the drag coefficients follow the flow inside the steady
// (Picard) solve, and no DEM integration runs.
//   -bundle_model particles   (default) spheres, exact void fraction (seed eq. 5), Di Felice drag per sphere
//   -bundle_model homogeneous a uniform bed with the same sphere number density (no particles)
//   -balance particles        DMDA ownership ranges weighted by cells + spheres per rank (docs/scaling.md)
#include "app/BundleOptions.h"
#include "app/scenes/ZoneFlow.h"
#include "couple/DiFelice.h"
#include "couple/Exchange.h"
#include "couple/FluidForces.h"
#include "couple/Interpolation.h"
#include "couple/VoidFraction.h"
#include "dem/FibreBuilder.h"
#include <cmath>

namespace app {
namespace {

const double kPi = 3.14159265358979323846;
// -balance_particle_weight default: the measured work of one sphere per Picard
// iteration (drag stage) over that of one fluid cell (flow stage), docs/scaling.md.
const double kParticleWeight = 0.02;

class PermeabilityScene : public ZoneFlow {
public:
  std::vector<std::string> defaultEffects() const override { return {"flow", "drag"}; }
  void readOptions(OptionReader &opt) override {
    mesh::GridSpec def;
    def.length = {0.015, 0.0008, 0.0008};
    def.cells = {96, 4, 4};
    def.sideY = mesh::SideKind::Periodic;
    def.sideZ = mesh::SideKind::Slip;
    readCommon(opt, def);
    opt.group("Fibres and bundle");
    d_ = opt.real("-fibre_diameter", 80e-6, "m", "fibre (sphere) diameter d", 0.0, 1e300, true);
    s_ = opt.real("-fibre_sphere_spacing", 1.0, "", "sphere centre distance over d", 0.5, 1e300, false);
    bundle_.readBundle(opt);
    n_ = bundle_.porosity;
    thickness_ = bundle_.thickness;
    model_ = opt.text("-bundle_model", "particles", "fibres as spheres, or a homogeneous bed of the same spheres",
                      {"particles", "homogeneous"});
    if (model_ == "particles" || opt.helpOnly()) {
      length_ = opt.real("-fibre_length", 0.0, "m", "fibre length along z; 0: the domain height Lz", 0.0);
      bundle_.readLayout(opt);
      bundle_.readVoidFraction(opt);
      bundle_.readBalance(opt, kParticleWeight);
    }
    if (opt.helpOnly()) return;
    numberDensity_ = 4.0 * (1.0 - n_) / (kPi * d_ * d_ * d_ * s_);
    fluidPorosity_ = 1.0 - numberDensity_ * kPi * d_ * d_ * d_ / 6.0;
    if (fluidPorosity_ <= 0) throw InputError("-fibre_sphere_spacing too small for -fibre_porosity: spheres overfill the bundle");
    if (model_ == "particles") {
      if (length_ == 0) length_ = set_.grid.length[2];
      bundle_.checkFits(set_.grid, length_);
    }
  }
  void setup(RunContext &ctx) override {
    if (model_ == "particles") {
      // The decomposition (balanced or PETSc's) is fixed before the grid is built.
      set_.grid = bundle_.balancedGrid(ctx.comm, set_.grid, fibreSpec(), zBase());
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
  // Homogeneous model (also the zone ZoneFlow would build).
  void zoneCell(double &n, double &beta) const override {
    n = fluidPorosity_;
    beta = zoneBeta(fluidPorosity_, 0.0);
  }
  bool velocityDependent() const override { return true; }
  double zoneBeta(double n, double slip) const override {
    return numberDensity_ * couple::DiFelice::coefficient(d_, n, slip, set_.fluid.density, set_.fluid.viscosity);
  }
  void buildMedium(RunContext &ctx) override {
    if (model_ == "homogeneous") return ZoneFlow::buildMedium(ctx);
    buildParticles(ctx);
  }
  void results(Json &s, double dp) const override {
    const double K = set_.inletVelocity * set_.fluid.viscosity * thickness_ / dp;
    s.set("porosity", n_)
        .set("fibre_diameter", d_)
        .set("bundle_thickness", thickness_)
        .set("bundle_model", model_)
        .set("permeability_m2", K)
        .set("dimensionless_permeability", K / (d_ * d_));
    if (model_ == "homogeneous") s.set("fluid_porosity", fluidPorosity_);
  }
  void finishRun(RunContext &ctx, Json &s) override {
    if (model_ != "particles") return;
    writeParticles(ctx.comm, ctx.out.path(), "particles", (int)r_.size(), x_.data(), r_.data(), nullptr, nullptr);
    s.set("fibres", (int)layout_.centres.size())
        .set("spheres", (int)globalSpheres_)
        .set("achieved_porosity", layout_.porosity)
        .set("fibre_arrangement", bundle_.arrangement)
        .set("voidfraction_method", bundle_.voidFractionMethod)
        .set("porosity_floor_hits", (int)vfReport_.floorHits)
        .set("min_cell_porosity", vfReport_.minPorosity)
        .set("solid_volume_error", vfReport_.solidVolume / vfReport_.particleVolume - 1);
    // Load per rank (the cost model of -balance) and the measured drag work per rank.
    const mesh::Int3 c = grid_->ownedCount();
    const mesh::RankLoad load =
        mesh::rankLoad(ctx.comm, (long)c[0] * c[1] * c[2], (long)r_.size(), bundle_.partitionCost());
    double t[2] = {particleTime_, particleTime_};
    MPI_Allreduce(MPI_IN_PLACE, &t[0], 1, MPI_DOUBLE, MPI_MAX, ctx.comm);
    MPI_Allreduce(MPI_IN_PLACE, &t[1], 1, MPI_DOUBLE, MPI_SUM, ctx.comm);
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
  dem::FibreSpec fibreSpec() const {
    dem::FibreSpec f;
    f.diameter = d_;
    f.length = length_;
    f.spacingRatio = s_;
    f.ends = dem::EndCondition::BothFixed;
    return f;
  }
  double zBase() const { return 0.5 * (set_.grid.length[2] - length_); } // fibres centred in z
  void buildParticles(RunContext &ctx) {
    // Layout of the fibre axes, then the spheres this rank owns.
    layout_ = bundle_.layout(fibreSpec(), *grid_, 0.0);
    const mesh::Decomposition &dec = grid_->decomposition();
    const double r = 0.5 * d_;
    const std::vector<double> all = sphereCentres(fibreSpec(), layout_, zBase());
    x_.clear();
    r_.clear();
    for (size_t i = 0; i < all.size(); i += 3) {
      if (dec.ownerOf(&all[i]) != dec.rank()) continue;
      x_.insert(x_.end(), &all[i], &all[i] + 3);
      r_.push_back(r);
    }
    long mine = (long)r_.size();
    MPI_Allreduce(&mine, &globalSpheres_, 1, MPI_LONG, MPI_SUM, ctx.comm);
    ctx.say("  bundle: %zu fibres of %d spheres (%ld spheres), %s, porosity %.4f (target %.4f), void fraction %s\n",
            layout_.centres.size(), layout_.spheresPerFibre, globalSpheres_, bundle_.arrangement.c_str(), layout_.porosity,
            n_, bundle_.voidFractionMethod.c_str());
    vf_ = std::make_unique<couple::VoidFraction>(*grid_, bundle_.voidFraction());
    vfReport_ = vf_->compute(x_.data(), r_.data(), (int)r_.size(), *medium_);
    if (!ctx.effects.has("drag")) return; // fixed geometry without drag: porosity only
    interp_ = std::make_unique<couple::Interpolation>(*grid_, set_.fluid.viscosity);
    exchange_ = std::make_unique<couple::ExchangeDeposition>(*grid_);
    couple::FluidForceParams fp;
    fp.density = set_.fluid.density;
    fp.viscosity = set_.fluid.viscosity;
    forces_ = std::make_unique<couple::FluidForces>(fp);
    const int n = (int)r_.size();
    up_.assign(3 * n, 0.0); // fixed fibres
    uf_.assign(3 * n, 0.0);
    nf_.assign(n, 1.0);
    // Drag per sphere from the flow the sphere sees (footprint-weighted, the
    // adjoint of the deposition, so fluid and particle momenta cancel exactly).
    solver_->setMediumUpdate([this, n, &ctx](Vec state, fvm::Medium &m) {
      PetscLogStagePush(ctx.effects.stage("drag"));
      cells_->fill(solver_->assembler(), *grid_, m, state);
      interp_->update(cells_->velocity, cells_->pressure, &m);
      // The per-sphere part (no communication): timed for the load-balance report.
      const double t0 = MPI_Wtime();
      interp_->sampleFootprint(vf_->footprints(), uf_.data(), nf_.data());
      forces_->compute(n, r_.data(), up_.data(), uf_.data(), nf_.data(), nullptr, nullptr, pf_);
      particleTime_ += MPI_Wtime() - t0;
      exchange_->deposit(vf_->footprints(), pf_.coefficient.data(), up_.data(), nullptr, m);
      PetscLogStagePop();
    });
  }

  double d_ = 80e-6, n_ = 0.65, s_ = 1.0, length_ = 0;
  double numberDensity_ = 0, fluidPorosity_ = 1;
  std::string model_ = "particles";
  BundleSetup bundle_;
  dem::BundleLayout layout_;
  long globalSpheres_ = 0;
  double particleTime_ = 0; // s this rank spent in the per-sphere drag work
  std::vector<double> x_, r_, up_, uf_, nf_;
  std::unique_ptr<couple::VoidFraction> vf_;
  couple::VoidFractionReport vfReport_;
  std::unique_ptr<couple::Interpolation> interp_;
  std::unique_ptr<couple::ExchangeDeposition> exchange_;
  std::unique_ptr<couple::FluidForces> forces_;
  couple::ParticleForces pf_;
};

} // namespace
SceneEntry permeabilityScene() {
  return {"permeability", "fibre bundle, both ends fixed, transverse flow: pressure drop and K (seed Fig. 2-3)",
          [] { return std::unique_ptr<Scene>(new PermeabilityScene); }};
}
} // namespace app
