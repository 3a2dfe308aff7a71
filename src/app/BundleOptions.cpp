#include "app/BundleOptions.h"
#include "app/Effects.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>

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
  voidFractionMethod = opt.text("-couple_voidfraction", "kernel",
                                "void fraction and exchange footprints: kernel = each sphere's solid spread over a hat "
                                "(the coupling filter, -couple_filter_width); exact = the sphere-cell volumes (seed eq. "
                                "5); centre; divided",
                                {"kernel", "exact", "centre", "divided"});
  porosityFloor = opt.real("-couple_porosity_floor", 0.05, "", "lowest porosity a cell may take (hits are counted)", 0.0,
                           1.0, true);
  filterWidth = opt.real("-couple_filter_width", -1.0, "m",
                         "-couple_voidfraction kernel: width across the fibres the fluid and the closures average "
                         "over (the hat's support); <= 0: two lattice pitches (random: two mean spacings "
                         "d sqrt(pi/(4(1-n))))");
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

couple::VoidFractionParams BundleSetup::voidFraction(const dem::BundleLayout &layout, const mesh::GridSpec &grid,
                                                     double d, double lb) const {
  couple::VoidFractionParams vp;
  vp.method = couple::parseVoidFractionMethod(voidFractionMethod); // validated by readVoidFraction
  vp.porosityFloor = porosityFloor;
  if (vp.method != couple::VoidFractionMethod::Kernel) return vp;
  const double a = CouplingSetup::fibreSpacing(d, porosity);
  const double T = layout.thickness;
  double wx = layout.rows > 0 ? T / layout.rows : a, wy = layout.columns > 0 ? grid.length[1] / layout.columns : a;
  if (filterWidth > 0) wx = wy = 0.5 * filterWidth;
  vp.kernel.halfWidth = {wx, wy, lb};
  vp.kernel.planes[0] = {0.5 * (grid.length[0] - T), 0.5 * (grid.length[0] + T)};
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
  sys::petscCheck(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  sys::petscCheck(MPI_Comm_size(comm, &size), "MPI_Comm_size");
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

void CouplingSetup::readCoupling(OptionReader &opt) {
  opt.group("Fluid-particle coupling");
  closure = opt.text("-drag_closure", "difelice", "drag closure (docs/closures.md)",
                     [] {
                       std::vector<std::string> v;
                       for (const auto &s : couple::dragClosureStyles()) v.push_back(s.name);
                       return v;
                     }());
  closureArrangement = opt.text("-drag_closure_arrangement", "bundle",
                                "array law fibre_array uses: bundle = the -fibre_arrangement",
                                {"bundle", "square", "hexagonal", "random"});
  closureInertia = opt.flag("-drag_closure_inertia", true,
                            "fibre_array: Forchheimer's moderate-Re correction of the transverse drag (Ward 1964)");
}

double CouplingSetup::fibreSpacing(double d, double n) { return d * std::sqrt(M_PI / (4 * (1 - n))); }

couple::CouplerSettings CouplingSetup::settings(const BundleSetup &bundle, const couple::VoidFractionParams &vf,
                                                double d, double rho, double mu, const EffectSet &fx) const {
  couple::CouplerSettings c;
  c.voidFraction = vf;
  c.forces.drag = fx.has("drag");
  c.forces.pressureGradient = fx.has("pressure_gradient_force");
  c.forces.buoyancy = fx.has("buoyancy");
  c.forces.viscous = fx.has("viscous_force");
  c.forces.density = rho;
  c.forces.viscosity = mu;
  c.forces.gravity[2] = -9.81;
  c.closure = closure;
  c.closureParams.diameter = d;
  c.closureParams.density = rho;
  c.closureParams.viscosity = mu;
  c.closureParams.arrangement =
      couple::parseFibreArrangement(closureArrangement == "bundle" ? bundle.arrangement : closureArrangement);
  c.closureParams.inertia = closureInertia;
  return c;
}

std::string CouplingSetup::describe(const couple::Coupler &c) {
  const couple::VoidFractionParams &v = c.settings().voidFraction;
  std::string line = "  drag closure " + c.settings().closure + " (" +
                     couple::fibreArrangementName(c.settings().closureParams.arrangement) + "), void fraction " +
                     couple::voidFractionMethodName(v.method);
  if (v.method == couple::VoidFractionMethod::Kernel)
    line += " (coupling filter: a hat " + fmt(2 * v.kernel.halfWidth[0]) + " x " + fmt(2 * v.kernel.halfWidth[1]) +
            " x " + fmt(2 * v.kernel.halfWidth[2]) + " m wide, reaching " + std::to_string(c.voidFractionObject().reach()) +
            " cells)";
  return line + "\n";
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
