#include "app/BundleOptions.h"

namespace app {

void BundleSetup::readBundle(OptionReader &opt) {
  porosity = opt.real("-fibre_porosity", 0.65, "", "bundle porosity, fibre volume counted as cylinders", 0.0, 1.0, true);
  thickness = opt.real("-bundle_thickness", 0.005, "m", "bundle extent along the flow, centred in x", 0.0, 1e300, true);
  if (!opt.helpOnly() && porosity >= 1.0) throw InputError("-fibre_porosity = 1 leaves no fibres: it must be < 1");
}

void BundleSetup::readLayout(OptionReader &opt) {
  arrangement = opt.text("-fibre_arrangement", "square", "fibre layout in the bundle", {"square", "hexagonal", "random"});
  seed = opt.integer("-fibre_seed", 1, "seed of the random arrangement", 0);
}

void BundleSetup::readVoidFraction(OptionReader &opt) {
  voidFractionMethod =
      opt.text("-couple_voidfraction", "exact", "void fraction: sphere-cell volumes", {"exact", "centre", "divided"});
  porosityFloor = opt.real("-couple_porosity_floor", 0.05, "", "lowest porosity a cell may take (hits are counted)", 0.0,
                           1.0, true);
}

void BundleSetup::checkFits(const mesh::GridSpec &g, double fibreLength) const {
  if (fibreLength > g.length[2] * (1 + 1e-12))
    throw InputError("-fibre_length " + fmt(fibreLength) + " m does not fit in -domain_size Lz = " + fmt(g.length[2]) +
                     " m");
  if (thickness > g.length[0])
    throw InputError("-bundle_thickness " + fmt(thickness) + " m does not fit in -domain_size Lx = " +
                     fmt(g.length[0]) + " m");
}

dem::BundleLayout BundleSetup::layout(const dem::FibreSpec &f, const mesh::Grid &grid, double zBase) const {
  dem::BundleSpec b;
  const auto &L = grid.spec().length;
  b.domain = {L[0], L[1], L[2]};
  b.porosity = porosity;
  b.thickness = thickness;
  b.arrangement = arrangement == "square"      ? dem::Arrangement::Square
                  : arrangement == "hexagonal" ? dem::Arrangement::Hexagonal
                                               : dem::Arrangement::Random;
  b.seed = (uint64_t)seed;
  b.periodicY = grid.periodic(1);
  b.zBase = zBase;
  try {
    return dem::layoutBundle(f, b);
  } catch (const std::invalid_argument &e) {
    throw InputError(std::string("-fibre_porosity/-fibre_arrangement: ") + e.what());
  }
}

couple::VoidFractionParams BundleSetup::voidFraction() const {
  couple::VoidFractionParams vp;
  vp.method = couple::parseVoidFractionMethod(voidFractionMethod); // validated by readVoidFraction
  vp.porosityFloor = porosityFloor;
  return vp;
}

} // namespace app
