#pragma once
// Effects: named pieces of physics a scene runs. Each scene has a default list;
// -effects adds, -effects_off removes; a missing requirement is an error
// before any work. Each active effect gets its own PetscLogStage.
#include <petsclog.h>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace app {

struct EffectInfo {
  std::string name;
  std::vector<std::string> requires;
  std::string what;
};

const std::vector<EffectInfo> &effectCatalog();

class EffectSet {
public:
  // Resolves the scene's defaults with the user's additions and removals;
  // throws InputError on an unknown effect or a missing requirement.
  EffectSet(const std::vector<std::string> &defaults, const std::vector<std::string> &add,
            const std::vector<std::string> &remove);
  bool has(const std::string &e) const { return active_.count(e) > 0; }
  // InputError (one line) if an active effect is not among those the scene runs, or
  // an effect its result needs is not active.
  void checkScene(const std::string &scene, const std::vector<std::string> &supported,
                  const std::vector<std::string> &required) const;
  std::vector<std::string> list() const; // in catalogue order
  // The log stage of an active effect (registered on first use).
  PetscLogStage stage(const std::string &e);

private:
  std::set<std::string> active_;
  std::map<std::string, PetscLogStage> stages_;
};

// An effect's log stage over one scope (-log_view): pushed on entry and popped on every
// way out, an exception's included.
class StageScope {
public:
  StageScope(EffectSet &effects, const std::string &e);
  ~StageScope();
  StageScope(const StageScope &) = delete;
  StageScope &operator=(const StageScope &) = delete;
};

} // namespace app
