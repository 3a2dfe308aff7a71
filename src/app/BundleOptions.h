#pragma once
// Options and set-up shared by the scenes with a fibre bundle in a flow
// (permeability, bending): porosity, thickness, layout, void fraction.
#include "app/Options.h"
#include "couple/VoidFraction.h"
#include "dem/FibreBuilder.h"
#include "mesh/Grid.h"

namespace app {

struct BundleSetup {
  double porosity = 0.65;  // cylinder-counted
  double thickness = 0.005; // m, along x, centred
  std::string arrangement = "square";
  int seed = 1;
  std::string voidFractionMethod = "exact";
  double porosityFloor = 0.05;

  void readBundle(OptionReader &opt);       // -fibre_porosity, -bundle_thickness
  void readLayout(OptionReader &opt);       // -fibre_arrangement, -fibre_seed
  void readVoidFraction(OptionReader &opt); // -couple_voidfraction, -couple_porosity_floor
  // Refuses fibres or a bundle that do not fit in the box.
  void checkFits(const mesh::GridSpec &g, double fibreLength) const;
  // Fibre axes in the box (InputError if the arrangement cannot reach the porosity).
  dem::BundleLayout layout(const dem::FibreSpec &f, const mesh::Grid &grid, double zBase) const;
  couple::VoidFractionParams voidFraction() const;
};

} // namespace app
