#pragma once
// What a scene writes per particle and per bond: the columns of particles.h5 (and of
// every particles_series step) and the line segments of bonds.h5.
#include "couple/FluidForces.h"
#include "dem/DemSystem.h"
#include "io/ParticleFile.h"
#include "mesh/Grid.h"
#include <functional>
#include <string>
#include <vector>

namespace app {

// The fluid forces of the last coupling update, one column per force whose effect
// ran: force_drag, force_pressure_gradient, force_buoyancy, force_viscous.
void addFluidForceColumns(const couple::ParticleForces &f, const couple::FluidForceParams &p,
                          std::vector<io::Column> &columns);

// A DEM system's owned particles: position, radius, velocity, id, fibre_id,
// displacement from `initial` (the position a particle started from, given its gid;
// the periodic directions of `grid` taken by the nearest image), and force_bond and
// force_contact when the system ran them and recorded them in its last step.
class DemColumns {
public:
  // Collective.
  DemColumns(const dem::DemSystem &dem, const mesh::Grid &grid, const std::function<dem::V3(int64_t)> &initial);
  std::vector<io::Column> columns() const;

private:
  const dem::DemSystem &dem_;
  std::vector<double> id_, fibre_, displacement_;
  bool recorded_ = false;
};

// The system's bonds as line segments from the lower-gid end (the other end by the
// nearest image): position (2 per bond), and per bond broken, normal_stress,
// shear_stress (Pa, at the bond's edge) and their ratios to the strengths
// (normal_stress_ratio, shear_stress_ratio: breakage at 1). Broken bonds (from the
// system's broken-bond events) carry broken = 1 and no stress.
struct BondLines {
  long long lines = 0; // this rank's
  std::vector<double> position, broken, normal, shear, normalRatio, shearRatio;
};
// Collective.
BondLines bondLines(const dem::DemSystem &dem, const mesh::Grid &grid);
// Collective: the segments as datasets under `group` of f; returns the XDMF grid.
std::string writeBondLines(io::RankZeroH5 &f, const std::string &h5, const std::string &group, const BondLines &b,
                           double time = NAN);

} // namespace app
