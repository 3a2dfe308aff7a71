#include "app/Effects.h"
#include "app/Options.h"
#include "sys/PetscError.h"
#include <algorithm>

namespace app {

const std::vector<EffectInfo> &effectCatalog() {
  static const std::vector<EffectInfo> c = {
      {"flow", {}, "volume-averaged Navier-Stokes solve for the fluid"},
      {"motion", {}, "DEM integration of particle translation and rotation"},
      {"bonds", {}, "parallel bonds between neighbouring spheres of a fibre"},
      {"breakage", {"bonds"}, "bond removal at the tensile or shear strength"},
      {"contacts", {"motion"}, "particle-particle and particle-wall contacts"},
      {"gravity", {"motion"}, "gravity on particles"},
      {"damping", {"motion"}, "local non-viscous damping (quasi-static loading)"},
      {"drag", {"flow"}, "fluid-particle drag (the closure of -drag_closure)"},
      {"pressure_gradient_force", {"flow"}, "pressure-gradient force on particles (seed eq. 10)"},
      {"buoyancy", {"flow", "gravity"}, "buoyancy on particles (seed eq. 11; against gravity)"},
      {"viscous_force", {"flow"}, "viscous-stress divergence force on particles (seed eq. 12)"},
  };
  return c;
}

EffectSet::EffectSet(const std::vector<std::string> &defaults, const std::vector<std::string> &add,
                     const std::vector<std::string> &remove) {
  auto known = [](const std::string &e) {
    for (auto &i : effectCatalog())
      if (i.name == e) return true;
    return false;
  };
  for (auto *v : {&defaults, &add, &remove})
    for (auto &e : *v)
      if (!known(e)) {
        std::string names;
        for (auto &i : effectCatalog()) names += (names.empty() ? "" : ", ") + i.name;
        throw InputError("-effects/-effects_off: unknown effect '" + e + "' (known: " + names + ")");
      }
  active_.insert(defaults.begin(), defaults.end());
  active_.insert(add.begin(), add.end());
  for (auto &e : remove) active_.erase(e);
  for (auto &i : effectCatalog())
    if (active_.count(i.name))
      for (auto &r : i.requires)
        if (!active_.count(r))
          throw InputError("effect '" + i.name + "' needs effect '" + r + "', which is not active (add it with -effects " +
                           r + ")");
}

void EffectSet::checkScene(const std::string &scene, const std::vector<std::string> &supported,
                           const std::vector<std::string> &required) const {
  std::string runs;
  for (auto &e : supported) runs += (runs.empty() ? "" : ", ") + e;
  for (auto &i : effectCatalog())
    if (active_.count(i.name) && std::find(supported.begin(), supported.end(), i.name) == supported.end())
      throw InputError("the " + scene + " scene does not run effect '" + i.name + "' (it runs only: " + runs +
                       "); remove it from -effects");
  for (auto &e : required)
    if (!active_.count(e))
      throw InputError("the " + scene + " scene needs effect '" + e + "' to give its result; add it with -effects " + e);
}

std::vector<std::string> EffectSet::list() const {
  std::vector<std::string> out;
  for (auto &i : effectCatalog())
    if (active_.count(i.name)) out.push_back(i.name);
  return out;
}

PetscLogStage EffectSet::stage(const std::string &e) {
  auto it = stages_.find(e);
  if (it != stages_.end()) return it->second;
  PetscLogStage s;
  sys::petscCheck(PetscLogStageRegister(e.c_str(), &s), "PetscLogStageRegister");
  stages_[e] = s;
  return s;
}

StageScope::StageScope(EffectSet &effects, const std::string &e) {
  sys::petscCheck(PetscLogStagePush(effects.stage(e)), "PetscLogStagePush");
}
StageScope::~StageScope() { (void)PetscLogStagePop(); } // a destructor cannot throw

} // namespace app
