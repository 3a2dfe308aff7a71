// cantilever: one fibre, base clamped, uniform lateral load per length, no fluid.
#include "app/scenes/CantileverTest.h"
#include "app/scenes/FibreTestScene.h"

namespace app {
namespace {

class CantileverScene : public FibreTestScene<CantileverParams> {
public:
  std::vector<std::string> defaultEffects() const override { return {"motion", "bonds", "damping"}; }
  std::vector<std::string> supportedEffects() const override { return {"motion", "bonds", "damping"}; }
  std::vector<std::string> requiredEffects() const override { return {"motion", "bonds", "damping"}; }
  void readOptions(OptionReader &opt) override {
    readFibre(opt, "cantilever scene");
    p_.loadPerLength = opt.real("-load_per_length", 1e-4, "N/m", "uniform lateral load q along +x", 0.0, 1e300, true);
    p_.clampedSpheres = opt.integer("-cantilever_clamped_spheres", 1, "spheres clamped at the base", 1);
    p_.tolerance = opt.real("-cantilever_tolerance", 1e-6, "", "equilibrium: unbalanced force over load", 0.0, 1.0, true);
    p_.maxSteps = opt.integer("-cantilever_max_steps", 20000000, "step cap to reach equilibrium", 1);
    p_.dampingCoefficient = readDampingCoefficient(opt);
  }
  bool run(RunContext &ctx, Json &s, std::string &failure) override {
    const CantileverResult r = [&] {
      StageScope stage(ctx.effects, "bonds");
      return runCantilever(ctx.comm, p_);
    }();
    ctx.say("  DEM time step %.4g s (critical %.4g s), %ld steps\n", r.dt, r.criticalDt, r.steps);
    if (!r.converged) {
      failure = "cantilever did not reach static equilibrium within -cantilever_max_steps " +
                std::to_string(p_.maxSteps) + " (raise it or -cantilever_tolerance)";
      return false;
    }
    History h(ctx.comm, ctx.out.file("history.csv"), {"steps", "tip_deflection_m", "beam_theory_deflection_m"});
    h.row({(double)r.steps, r.tipDeflection, r.beamTheoryDeflection});
    s.set("tip_deflection_m", r.tipDeflection)
        .set("beam_theory_deflection_m", r.beamTheoryDeflection)
        .set("relative_error", r.relativeError)
        .set("beam_length_m", r.length)
        .set("youngs_modulus_Pa", r.E)
        .set("second_moment_m4", r.I)
        .set("bending_stiffness_N_m2", r.E * r.I)
        .set("load_per_length_N_per_m", r.loadPerLength);
    demSummary(s, r);
    return true;
  }
};

} // namespace
SCENE_STYLE(cantilever, CantileverScene, "one fibre, base clamped, uniform lateral load; tip deflection vs beam theory")
} // namespace app
