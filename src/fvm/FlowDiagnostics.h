#pragma once
// Read-only views of a flow state: cell-centred fields, cross-section means,
// the discrete divergence of n U computed independently of the assembler.
#include "fvm/Medium.h"
#include "fvm/StaggeredAssembler.h"
#include <vector>

namespace fvm {

// Mean pressure over each cross-section x = const (cell centres), on every rank.
std::vector<double> planeMeanPressure(const mesh::Grid &grid, Vec state);
// Pressure at the inlet face extrapolated from the first two cross-section means.
double inletPressure(const std::vector<double> &planeMean);
// Largest |div(n U) - q| over all cells (1/s), the continuity defect.
double maxDivergence(const StaggeredAssembler &asmb, const mesh::Grid &grid, const Medium &medium, Vec state);
// Superficial flux through each x-face plane (m^3/s), faces 0..Nx, on every rank.
std::vector<double> planeFlux(const StaggeredAssembler &asmb, const mesh::Grid &grid, const Medium &medium, Vec state);

// Cell-centred interstitial velocity (dof 3), pressure, porosity on DMDAs
// compatible with the grid; used for output and comparisons.
struct CellFields {
  DM dm3 = nullptr, dm1 = nullptr;
  Vec velocity = nullptr, pressure = nullptr, porosity = nullptr;
  explicit CellFields(const mesh::Grid &grid);
  ~CellFields();
  CellFields(const CellFields &) = delete;
  CellFields &operator=(const CellFields &) = delete;
  void fill(const StaggeredAssembler &asmb, const mesh::Grid &grid, const Medium &medium, Vec state);
};

// One component of a DMDA vector in natural (i fastest) order on rank 0 (empty elsewhere).
std::vector<double> gatherNatural(DM dm, Vec v, int comp);

} // namespace fvm
