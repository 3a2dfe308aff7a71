// porous_slab: a prescribed Darcy zone (porosity and permeability given) in a
// channel; the fluid-only check of the solver and bench case C.
#include "app/scenes/ZoneFlow.h"

namespace app {
namespace {

class PorousSlabScene : public ZoneFlow {
public:
  std::vector<std::string> defaultEffects() const override { return {"flow"}; }
  std::vector<std::string> supportedEffects() const override { return {"flow"}; }
  std::vector<std::string> requiredEffects() const override { return {"flow"}; }
  void readOptions(OptionReader &opt) override {
    mesh::GridSpec def;
    def.length = {0.02, 0.004, 0.004};
    def.cells = {80, 16, 16};
    readCommon(opt, def);
    opt.group("porous_slab scene");
    n_ = opt.real("-zone_porosity", 0.65, "", "porosity of the zone", 0.0, 1.0, true);
    K_ = opt.real("-zone_permeability", 1e-9, "m^2", "Darcy permeability of the zone", 0.0, 1e300, true);
    thickness_ = opt.real("-zone_thickness", 0.005, "m", "zone extent along x, centred", 0.0, 1e300, true);
  }
  void zoneCell(double &n, double &beta) const override {
    n = n_;
    beta = set_.fluid.viscosity * n_ * n_ / K_; // Model A: n grad p = -beta u, so K = mu n^2 / beta
  }
  void results(Json &s, double dp) const override {
    const double darcy = set_.fluid.viscosity * set_.inletVelocity * thickness_ / K_;
    s.set("zone_porosity", n_).set("zone_permeability_m2", K_).set("zone_thickness", thickness_);
    s.set("darcy_pressure_drop_Pa", darcy).set("darcy_relative_error", (dp - darcy) / darcy);
    s.set("permeability_m2", set_.inletVelocity * set_.fluid.viscosity * thickness_ / dp);
  }

private:
  double n_ = 0.65, K_ = 1e-9;
};

} // namespace
SCENE_STYLE(porous_slab, PorousSlabScene, "prescribed Darcy zone in a channel (fluid check, bench case C)")
} // namespace app
