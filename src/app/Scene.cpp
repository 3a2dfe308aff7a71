#include "app/Scene.h"
#include <cstdarg>
#include <cstdio>

namespace app {

SceneEntry permeabilityScene();
SceneEntry porousSlabScene();
SceneEntry tensionScene();
SceneEntry cantileverScene();
SceneEntry bendingScene();

const std::vector<SceneEntry> &sceneCatalog() {
  static const std::vector<SceneEntry> c = {permeabilityScene(), porousSlabScene(), tensionScene(), cantileverScene(),
                                             bendingScene()};
  return c;
}

std::unique_ptr<Scene> makeScene(const std::string &name) {
  std::string names;
  for (auto &e : sceneCatalog()) {
    if (e.name == name) return e.make();
    names += (names.empty() ? "" : ", ") + e.name;
  }
  throw InputError("-scene: unknown scene '" + name + "' (available: " + names + ")");
}

void RunContext::say(const char *fmt, ...) const {
  int r;
  MPI_Comm_rank(comm, &r);
  if (r) return;
  va_list ap;
  va_start(ap, fmt);
  std::vprintf(fmt, ap);
  va_end(ap);
  std::fflush(stdout);
}

} // namespace app
