#pragma once
// The scenes of one fibre without fluid (tension, cantilever): the fibre options and the
// damping coefficient, the DEM parameters taken from them at set-up, and the summary keys
// of the DEM run every such test reports.
#include "app/DemOptions.h"
#include "app/Scene.h"
#include "app/scenes/FibreTest.h"

namespace app {

template <class Params> class FibreTestScene : public Scene {
public:
  std::vector<int> grid() const override { return {}; }
  void setup(RunContext &ctx) override {
    fibre_.applyEffects(ctx.effects);
    p_.fibre = fibre_.fibre;
    p_.bond = fibre_.bond;
    p_.dt = fibre_.dt;
    p_.dtSafety = fibre_.dtSafety;
    p_.damping = ctx.effects.has("damping");
  }

protected:
  // The fibre (1.6 mm long by default), then the scene's own options in its group.
  void readFibre(OptionReader &opt, const char *group) {
    fibre_.read(opt, 1.6e-3, "1.6 mm");
    opt.group(group);
  }
  // steps, dem_dt_s, critical_dt_s.
  template <class Result> static void demSummary(Json &s, const Result &r) {
    s.set("steps", (int)r.steps).set("dem_dt_s", r.dt).set("critical_dt_s", r.criticalDt);
  }
  FibreSetup fibre_;
  Params p_;
};

} // namespace app
