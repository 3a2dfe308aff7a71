#pragma once
// Options shared by the scenes with bonded fibres: fibre geometry, parallel
// bonds, DEM time step. Filled into src/dem's typed structs.
#include "app/Effects.h"
#include "app/Options.h"
#include "dem/FibreBuilder.h"
#include "dem/Params.h"

namespace app {

// -fibre_volume: the solid (and mass) each sphere of a fibre stands for.
dem::FibreVolume readFibreVolume(OptionReader &opt);
// -fibre_length, one contract in every scene: the length in m, or 0 (the default) for
// the scene's own, sceneLength (described by `what`, e.g. "the domain height Lz").
double readFibreLength(OptionReader &opt, double sceneLength, const std::string &what);
// -damping_coefficient: the local damping alpha of effect `damping`.
double readDampingCoefficient(OptionReader &opt);

// The contact options (effect `contacts`): -contact_model, a name of dem's contact model
// registry, and the parameters of the models, with dem::ContactParams's defaults.
// InputError for a linear spring-dashpot without -contact_normal_stiffness.
dem::ContactParams readContactParams(OptionReader &opt);

struct FibreSetup {
  dem::FibreSpec fibre;
  dem::BondParams bond;
  double dt = 0;        // requested DEM step (0: from the critical step)
  double dtSafety = 0.2;
  // lengthWhat describes defaultLength for -help (readFibreLength).
  void read(OptionReader &opt, double defaultLength, const std::string &lengthWhat);
  // Strengths count only with `breakage` active.
  void applyEffects(const EffectSet &fx);
};

} // namespace app
