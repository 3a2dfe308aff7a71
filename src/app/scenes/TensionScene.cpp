// tension (seed Fig. 1): one fibre pulled apart at a constant strain rate, no fluid.
#include "app/scenes/FibreTestScene.h"
#include "app/scenes/TensionTest.h"
#include <cmath>

namespace app {
namespace {

class TensionScene : public FibreTestScene<TensionParams> {
public:
  std::vector<std::string> defaultEffects() const override { return {"motion", "bonds", "breakage", "damping"}; }
  std::vector<std::string> supportedEffects() const override { return {"motion", "bonds", "breakage", "damping"}; }
  std::vector<std::string> requiredEffects() const override { return {"motion", "bonds"}; }
  void readOptions(OptionReader &opt) override {
    readFibre(opt, "tension scene");
    p_.strainRate = opt.real("-tension_strain_rate", 0.0, "1/s", "pull rate; 0: quasi-static (200 axial wave transits to break)", 0.0);
    p_.gripSpheres = opt.integer("-tension_grip_spheres", 1, "spheres held at each end", 1);
    p_.dampingCoefficient = readDampingCoefficient(opt);
  }
  bool run(RunContext &ctx, Json &s, std::string &) override {
    const TensionResult r = [&] {
      StageScope stage(ctx.effects, "bonds");
      return runTension(ctx.comm, p_);
    }();
    ctx.say("  DEM time step %.4g s (critical %.4g s), strain rate %.4g 1/s, %ld steps\n", r.dt, r.criticalDt,
            r.strainRate, r.steps);
    History h(ctx.comm, ctx.out.file("history.csv"), {"strain", "stress_Pa"});
    for (auto &c : r.curve) h.row({c.strain, c.stress});
    s.set("youngs_modulus_Pa", r.youngsModulus)
        .set("tensile_strength_Pa", r.tensileStrength)
        .set("expected_strength_Pa", r.expectedStrength)
        .set("strain_at_break", r.broke ? r.strainAtBreak : std::nan(""))
        .set("broke", r.broke)
        .set("expected_modulus_Pa", r.expectedModulus)
        .set("modulus_relative_error", r.youngsModulus / r.expectedModulus - 1)
        .set("stress_after_break_Pa", r.stressAfterBreak)
        .set("gauge_length_m", r.gaugeLength);
    demSummary(s, r);
    s.set("strain_rate_per_s", r.strainRate);
    return true;
  }
};

} // namespace
SCENE_STYLE(tension, TensionScene, "one fibre pulled at constant strain rate, no fluid (seed Fig. 1)")
} // namespace app
