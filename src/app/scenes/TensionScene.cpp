// tension (seed Fig. 1): one fibre pulled apart at a constant strain rate, no fluid.
#include "app/DemOptions.h"
#include "app/Scene.h"
#include "app/scenes/TensionTest.h"

namespace app {
namespace {

class TensionScene : public Scene {
public:
  std::vector<std::string> defaultEffects() const override { return {"motion", "bonds", "breakage", "damping"}; }
  std::vector<std::string> supportedEffects() const override { return {"motion", "bonds", "breakage", "damping"}; }
  std::vector<std::string> requiredEffects() const override { return {"motion", "bonds"}; }
  std::vector<int> grid() const override { return {}; }
  void readOptions(OptionReader &opt) override {
    fibre_.read(opt, 1.6e-3, "1.6 mm");
    opt.group("tension scene");
    p_.strainRate = opt.real("-tension_strain_rate", 0.0, "1/s", "pull rate; 0: quasi-static (200 axial wave transits to break)", 0.0);
    p_.gripSpheres = opt.integer("-tension_grip_spheres", 1, "spheres held at each end", 1);
    p_.dampingCoefficient = readDampingCoefficient(opt);
  }
  void setup(RunContext &ctx) override {
    fibre_.applyEffects(ctx.effects);
    p_.fibre = fibre_.fibre;
    p_.bond = fibre_.bond;
    p_.dt = fibre_.dt;
    p_.dtSafety = fibre_.dtSafety;
    p_.damping = ctx.effects.has("damping");
  }
  bool run(RunContext &ctx, Json &s, std::string &failure) override {
    PetscLogStagePush(ctx.effects.stage("bonds"));
    app::TensionResult r = app::runTension(ctx.comm, p_);
    PetscLogStagePop();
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
        .set("gauge_length_m", r.gaugeLength)
        .set("steps", (int)r.steps)
        .set("dem_dt_s", r.dt)
        .set("critical_dt_s", r.criticalDt)
        .set("strain_rate_per_s", r.strainRate);
    return true;
  }

private:
  FibreSetup fibre_;
  app::TensionParams p_;
};

} // namespace
SCENE_STYLE(tension, TensionScene, "one fibre pulled at constant strain rate, no fluid (seed Fig. 1)")
} // namespace app
