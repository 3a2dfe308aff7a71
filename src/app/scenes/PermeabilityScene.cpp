// permeability: transverse flow through a bundle of parallel fibres (seed Fig. 2-3).
// Until the particle coupling lands, the bundle is a homogeneous bed of the
// fibres' spheres: its number density follows from the cylinder porosity, and
// its drag from the Di Felice closure evaluated per cell (velocity dependent).
#include "app/scenes/ZoneFlow.h"
#include "couple/DiFelice.h"

namespace app {
namespace {

class PermeabilityScene : public ZoneFlow {
public:
  std::vector<std::string> defaultEffects() const override { return {"flow", "drag"}; }
  void readOptions(OptionReader &opt) override {
    mesh::GridSpec def;
    def.length = {0.015, 0.0008, 0.0008};
    def.cells = {96, 4, 4};
    def.sideY = def.sideZ = mesh::SideKind::Slip;
    readCommon(opt, def);
    opt.group("Fibres and bundle");
    d_ = opt.real("-fibre_diameter", 80e-6, "m", "fibre (sphere) diameter d", 0.0, 1e300, true);
    n_ = opt.real("-fibre_porosity", 0.65, "", "bundle porosity, fibre volume counted as cylinders", 0.0, 1.0, true);
    s_ = opt.real("-fibre_sphere_spacing", 1.0, "", "sphere centre distance over d", 0.5, 1e300, false);
    thickness_ = opt.real("-bundle_thickness", 0.005, "m", "bundle extent along the flow, centred in x", 0.0, 1e300, true);
    if (opt.helpOnly()) return;
    if (n_ >= 1.0) throw InputError("-fibre_porosity = 1 leaves no fibres: it must be < 1");
    // Spheres per volume and the porosity the fluid sees (sphere volume, not cylinder).
    numberDensity_ = 4.0 * (1.0 - n_) / (3.14159265358979323846 * d_ * d_ * d_ * s_);
    fluidPorosity_ = 1.0 - numberDensity_ * 3.14159265358979323846 * d_ * d_ * d_ / 6.0;
    if (fluidPorosity_ <= 0) throw InputError("-fibre_sphere_spacing too small for -fibre_porosity: spheres overfill the bundle");
  }
  void zoneCell(double &n, double &beta) const override {
    n = fluidPorosity_;
    beta = zoneBeta(fluidPorosity_, 0.0);
  }
  bool velocityDependent() const override { return true; }
  double zoneBeta(double n, double slip) const override {
    return numberDensity_ * couple::DiFelice::coefficient(d_, n, slip, set_.fluid.density, set_.fluid.viscosity);
  }
  void results(Json &s, double dp) const override {
    const double K = set_.inletVelocity * set_.fluid.viscosity * thickness_ / dp;
    s.set("porosity", n_)
        .set("fluid_porosity", fluidPorosity_)
        .set("fibre_diameter", d_)
        .set("bundle_thickness", thickness_)
        .set("bundle_model", "homogeneous Di Felice bed (particle coupling pending)")
        .set("permeability_m2", K)
        .set("dimensionless_permeability", K / (d_ * d_));
  }

private:
  double d_ = 80e-6, n_ = 0.65, s_ = 1.0, numberDensity_ = 0, fluidPorosity_ = 1;
};

} // namespace
SceneEntry permeabilityScene() {
  return {"permeability", "fibre bundle, both ends fixed, transverse flow: pressure drop and K (seed Fig. 2-3)",
          [] { return std::unique_ptr<Scene>(new PermeabilityScene); }};
}
} // namespace app
