#pragma once
// -accuracy fast|balanced|accurate: named points on the measured accuracy/time
// Pareto front (docs/accuracy.md). A preset writes option values into the PETSc
// options database, per scene, only for options the user did not give (command
// line or options file), so explicit options always win. Called by main.cpp after
// -scene is read and before the scene reads its options.
#include "app/Options.h"
#include <string>
#include <utility>
#include <vector>

namespace app {

struct PresetOutcome {
  std::string preset;                                        // "none" when no preset is active
  std::vector<std::pair<std::string, std::string>> applied;  // option, value written by the preset
  std::vector<std::string> kept;                             // preset options the user gave (kept as given)
};

// The choices of -accuracy, default first.
const std::vector<std::string> &accuracyChoices();

// Declares -accuracy on opt (for -help and validation); returns its value.
// An unknown value is an InputError naming -accuracy and its choices.
std::string readAccuracyOption(OptionReader &opt);

// The preset's (option, value) list for a scene (empty for "none" or a scene the
// preset does not touch).
std::vector<std::pair<std::string, std::string>> accuracyPresetValues(const std::string &scene,
                                                                      const std::string &preset);

// Writes the preset's values for options not already in the database.
PresetOutcome applyAccuracyPreset(const std::string &scene, const std::string &preset);

} // namespace app
