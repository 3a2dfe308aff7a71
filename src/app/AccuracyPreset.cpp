#include "app/AccuracyPreset.h"
#include "app/BundleOptions.h"
#include "app/Scene.h"
#include "sys/PetscError.h"
#include <petscsys.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace app {

const std::vector<std::string> &accuracyChoices() {
  static const std::vector<std::string> c = {"none", "fast", "balanced", "accurate"};
  return c;
}

std::string readAccuracyOption(OptionReader &opt) {
  return opt.text("-accuracy", "none",
                  "preset of accuracy knobs from the measured Pareto front, see docs/accuracy.md; explicit options "
                  "override it; none: the scene's defaults",
                  accuracyChoices());
}

using Values = std::vector<std::pair<std::string, std::string>>;

namespace {

// A preset's grid rule: every fluid cell at least k fibre spacings a = d sqrt(pi / (4 (1 - n)))
// wide (the study: with smaller cells the Di Felice drag sees an unaveraged porosity and K
// falls without converging; cells of >= 2 spacings reach the closed-form uniform bed).
// x: alignT puts the faces of the bundle as built on cell faces (h_x = T/m, T the
// layout's thickness); dirs: which of x, y, z it sets.
struct GridRule {
  double k = 0;
  bool alignT = false;
  bool dirs[3] = {false, false, false};
};

struct Preset {
  GridRule grid;
  Values values;
};

Preset presetFor(const std::string &scene, const std::string &preset) {
  if (scene == "permeability") {
    if (preset == "fast") return {{5.0, true, {true, true, true}}, {{"-flow_picard_rtol", "1e-3"}}};
    if (preset == "balanced") return {{2.5, true, {true, true, true}}, {{"-flow_picard_rtol", "1e-6"}}};
    if (preset == "accurate")
      return {{2.5, true, {true, true, true}}, {{"-flow_picard_rtol", "1e-10"}, {"-flow_linear_rtol", "1e-10"}}};
  }
  if (scene == "bending") {
    // The grid is the same for all three (at >= 1.6 spacings per cell the void fraction is
    // cheap and the DEM dominates); they differ in the DEM step and the fluid step
    // (-couple_interval DEM steps: 4.7e-5, 1.2e-5, 1.2e-5 s for the fibres of input/bending.opts;
    // on this grid a fluid step costs little next to the DEM steps between two of them).
    const GridRule g{1.6, false, {true, true, false}};
    if (preset == "fast") return {g, {{"-dem_dt_safety", "0.8"}, {"-couple_interval", "400"}}};
    if (preset == "balanced") return {g, {{"-dem_dt_safety", "0.8"}, {"-couple_interval", "100"}}};
    if (preset == "accurate") return {g, {{"-dem_dt_safety", "0.4"}, {"-couple_interval", "200"}}};
  }
  return {};
}

// A real option: the database's value, else the scene's declared default.
std::string sceneDefault(const std::string &scene, const char *name) {
  OptionReader help(true);
  makeScene(scene)->readOptions(help);
  for (auto &o : help.catalog())
    if (o.name == name) return o.defaultText;
  return "";
}

double realValue(const std::string &scene, const char *name) {
  PetscReal v = 0;
  PetscBool set = PETSC_FALSE;
  // A malformed value is left to the scene's OptionReader, which reports it as an InputError.
  (void)PetscOptionsGetReal(nullptr, nullptr, name, &v, &set);
  if (set) return v;
  return std::stod(sceneDefault(scene, name));
}

std::string textValue(const std::string &scene, const char *name) {
  char buf[256] = "";
  PetscBool set = PETSC_FALSE;
  (void)PetscOptionsGetString(nullptr, nullptr, name, buf, sizeof buf, &set); // as in realValue
  return set ? std::string(buf) : sceneDefault(scene, name);
}

std::array<double, 3> domainValue(const std::string &scene) {
  PetscReal v[3];
  PetscInt n = 3;
  PetscBool set = PETSC_FALSE;
  (void)PetscOptionsGetRealArray(nullptr, nullptr, "-domain_size", v, &n, &set); // as in realValue
  if (set && n == 3) return {v[0], v[1], v[2]};
  std::array<double, 3> d{};
  std::string t = sceneDefault(scene, "-domain_size");
  std::sscanf(t.c_str(), "%lf,%lf,%lf", &d[0], &d[1], &d[2]);
  return d;
}

// The thickness of the bundle the scene will build (the layout holds a whole number of
// fibres at the porosity asked, so it is not -bundle_thickness); the thickness asked if
// the options do not make a bundle (the scene reports why).
double builtThickness(const std::string &scene, const std::array<double, 3> &L, double asked) {
  try {
    dem::FibreSpec f;
    f.diameter = realValue(scene, "-fibre_diameter");
    f.length = realValue(scene, "-fibre_length");
    if (f.length <= 0) f.length = L[2]; // readFibreLength's contract
    f.spacingRatio = realValue(scene, "-fibre_sphere_spacing");
    BundleSetup b;
    b.porosity = realValue(scene, "-fibre_porosity");
    b.thickness = asked;
    b.arrangement = textValue(scene, "-fibre_arrangement");
    b.seed = (int)realValue(scene, "-fibre_seed");
    mesh::GridSpec g;
    g.length = L;
    g.sideY = textValue(scene, "-boundary_y") == "periodic" ? mesh::SideKind::Periodic : mesh::SideKind::Wall;
    const double T = b.layout(f, g, 0.0).thickness;
    return T > 0 ? T : asked;
  } catch (const std::exception &) {
    return asked;
  }
}

} // namespace

std::vector<std::pair<std::string, std::string>> accuracyPresetValues(const std::string &scene,
                                                                      const std::string &preset) {
  if (preset == "none") return {};
  Preset p = presetFor(scene, preset);
  Values out;
  if (p.grid.k > 0) {
    // Bad values of these options are reported by the scene itself; the rule only needs them positive.
    const double d = realValue(scene, "-fibre_diameter"), n = realValue(scene, "-fibre_porosity");
    const std::array<double, 3> L = domainValue(scene);
    if (d > 0 && n > 0 && n < 1 && L[0] > 0 && L[1] > 0 && L[2] > 0) {
      const double a = d * std::sqrt(M_PI / (4.0 * (1.0 - n))), hmin = p.grid.k * a;
      static const char *names[3] = {"-da_grid_x", "-da_grid_y", "-da_grid_z"};
      for (int i = 0; i < 3; ++i) {
        if (!p.grid.dirs[i]) continue;
        double h = hmin;
        if (i == 0 && p.grid.alignT) {
          const double T = builtThickness(scene, L, realValue(scene, "-bundle_thickness"));
          if (T > 0) h = T / std::max(1.0, std::floor(T / hmin));
        }
        const long cells = std::max(1L, (long)std::floor(L[i] / h + 1e-9));
        out.emplace_back(names[i], std::to_string(cells));
      }
    }
  }
  for (auto &v : p.values) out.push_back(v);
  return out;
}

PresetOutcome applyAccuracyPreset(const std::string &scene, const std::string &preset) {
  PresetOutcome out;
  out.preset = preset;
  for (auto &[name, value] : accuracyPresetValues(scene, preset)) {
    PetscBool has = PETSC_FALSE;
    sys::petscCheck(PetscOptionsHasName(nullptr, nullptr, name.c_str(), &has), "PetscOptionsHasName");
    if (has) {
      out.kept.push_back(name);
      continue;
    }
    if (PetscOptionsSetValue(nullptr, name.c_str(), value.c_str()))
      throw InputError("-accuracy " + preset + ": could not set " + name);
    out.applied.emplace_back(name, value);
  }
  return out;
}

} // namespace app
