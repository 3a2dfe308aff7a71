#include "app/BundleOptions.h"
#include <algorithm>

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
  return layout(f, grid.spec(), zBase);
}

dem::BundleLayout BundleSetup::layout(const dem::FibreSpec &f, const mesh::GridSpec &grid, double zBase) const {
  dem::BundleSpec b;
  const auto &L = grid.length;
  b.domain = {L[0], L[1], L[2]};
  b.porosity = porosity;
  b.thickness = thickness;
  b.arrangement = arrangement == "square"      ? dem::Arrangement::Square
                  : arrangement == "hexagonal" ? dem::Arrangement::Hexagonal
                                               : dem::Arrangement::Random;
  b.seed = (uint64_t)seed;
  b.periodicY = grid.sideY == mesh::SideKind::Periodic;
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

void BundleSetup::readBalance(OptionReader &opt, double defaultParticleWeight) {
  opt.group("Load balance");
  balance = opt.text("-balance", "none",
                     "rank decomposition: none = PETSc's even split of cells, particles = DMDA ownership ranges "
                     "that balance cells + -balance_particle_weight x spheres per rank",
                     {"none", "particles"});
  balanceParticleWeight = opt.real("-balance_particle_weight", defaultParticleWeight, "cells",
                                   "-balance particles: work of one sphere counted in fluid cells", 0.0, 1e6, false);
  balanceMinWidth = opt.real("-balance_min_width", 0.0, "m",
                             "-balance particles: narrowest rank box along any direction (0: one cell)", 0.0);
}

mesh::GridSpec BundleSetup::balancedGrid(MPI_Comm comm, const mesh::GridSpec &spec, const dem::FibreSpec &f,
                                         double zBase, double minWidth) const {
  if (balance == "none") return spec;
  for (int d = 0; d < 3; ++d)
    if (!spec.ownership[d].empty()) throw InputError("-balance particles sets the ownership ranges itself");
  const dem::BundleLayout lay = layout(f, spec, zBase);
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  // Every rank knows the layout; each contributes every size-th fibre (counts are summed).
  const std::vector<double> x = sphereCentres(f, lay, zBase, rank, size);
  try {
    mesh::PartitionCost cost = partitionCost();
    cost.minWidth = std::max(cost.minWidth, minWidth);
    return mesh::weightedOwnership(comm, spec, x.data(), (int)(x.size() / 3), cost);
  } catch (const std::invalid_argument &e) {
    throw InputError(std::string("-balance particles: ") + e.what() + " (-balance_min_width, -da_grid_*, ranks)");
  }
}

std::vector<double> sphereCentres(const dem::FibreSpec &f, const dem::BundleLayout &layout, double zBase, int offset,
                                  int stride) {
  std::vector<double> x;
  for (size_t i = offset; i < layout.centres.size(); i += stride)
    for (int k = 0; k < layout.spheresPerFibre; ++k) {
      const dem::V3 p = dem::sphereCentre(f, layout.centres[i][0], layout.centres[i][1], zBase, k);
      x.insert(x.end(), {p[0], p[1], p[2]});
    }
  return x;
}

} // namespace app
