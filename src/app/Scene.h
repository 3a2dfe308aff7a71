#pragma once
// A scene is an experiment template: it reads its typed parameters, builds
// only what its active effects need, runs, and fills the summary. Scenes are
// registered by name (LAMMPS-style) and chosen with -scene.
#include "app/Effects.h"
#include "app/Options.h"
#include "app/Output.h"
#include <functional>
#include <memory>

namespace app {

struct RunContext {
  MPI_Comm comm;
  EffectSet &effects;
  OutputDir &out;
  int ranks;
  void say(const char *fmt, ...) const __attribute__((format(printf, 2, 3)));
};

class Scene {
public:
  virtual ~Scene() = default;
  virtual std::vector<std::string> defaultEffects() const = 0;
  // Every effect the scene runs (any other is refused at start), and those its result
  // needs (refused if switched off).
  virtual std::vector<std::string> supportedEffects() const = 0;
  virtual std::vector<std::string> requiredEffects() const = 0;
  // Reads (or, in help mode, declares) every option this scene uses.
  virtual void readOptions(OptionReader &opt) = 0;
  // Builds solvers and fields for the active effects; validates against the
  // effects (e.g. a scene that needs `flow`). No heavy work here.
  virtual void setup(RunContext &ctx) = 0;
  // Runs; returns whether it converged. Fills scene-specific summary keys.
  virtual bool run(RunContext &ctx, Json &summary, std::string &failure) = 0;
  virtual std::vector<int> grid() const = 0;
  // How the fluid is solved, for the start-up line.
  virtual std::string fluidMode() const { return "steady solve (no time stepping)"; }
};

using SceneFactory = std::function<std::unique_ptr<Scene>()>;
struct SceneEntry {
  std::string name, what;
  SceneFactory make;
};
// A scene registers itself with one line in its source, in namespace app (LAMMPS-style):
//   SCENE_STYLE(name, Class, "one-line description")
// The build collects the style lines of the scene sources src/app/CMakeLists.txt lists
// (generated app/SceneStyles.h, in that order), so a new scene is its source file and its
// line in that list; -scene NAME picks it.
#define SCENE_STYLE(name, Class, what)                                                                                 \
  SceneEntry name##_scene() {                                                                                          \
    return {#name, what, [] { return std::unique_ptr<Scene>(new Class); }};                                            \
  }
// Every registered scene, in the order of the scene sources.
const std::vector<SceneEntry> &sceneCatalog();
std::unique_ptr<Scene> makeScene(const std::string &name); // throws InputError listing the known scenes

} // namespace app
