#include "mesh/Decomposition.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mesh {

Decomposition Decomposition::fromOwnership(MPI_Comm comm, const Vec3 &length, const std::array<bool, 3> &periodic,
                                           const Int3 &cells, const std::array<std::vector<PetscInt>, 3> &ownership) {
  Decomposition d;
  d.comm_ = comm;
  sys::petscCheck(MPI_Comm_rank(comm, &d.rank_), "MPI_Comm_rank");
  sys::petscCheck(MPI_Comm_size(comm, &d.size_), "MPI_Comm_size");
  d.length_ = length;
  d.periodic_ = periodic;
  d.cells_ = cells;
  for (int k = 0; k < 3; ++k) {
    d.procs_[k] = (int)ownership[k].size();
    d.cuts_[k].assign(d.procs_[k] + 1, 0.0);
    PetscInt sum = 0;
    for (int p = 0; p < d.procs_[k]; ++p) {
      sum += ownership[k][p];
      // Cut positions from integer cell counts so every rank computes identical doubles.
      d.cuts_[k][p + 1] = length[k] * (double)sum / (double)cells[k];
    }
    if (sum != cells[k]) throw std::invalid_argument("ownership ranges do not sum to the cell count");
    d.cuts_[k][d.procs_[k]] = length[k];
  }
  if (d.procs_[0] * d.procs_[1] * d.procs_[2] != d.size_)
    throw std::invalid_argument("ownership ranges do not match the communicator size");
  d.coord_ = d.coordOf(d.rank_);
  return d;
}

Decomposition Decomposition::fromDMDA(MPI_Comm comm, DM da, const Vec3 &length, const std::array<bool, 3> &periodic) {
  PetscInt M, N, P, m, n, p;
  sys::petscCheck(
      DMDAGetInfo(da, nullptr, &M, &N, &P, &m, &n, &p, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr),
      "DMDAGetInfo");
  const PetscInt *lx, *ly, *lz;
  sys::petscCheck(DMDAGetOwnershipRanges(da, &lx, &ly, &lz), "DMDAGetOwnershipRanges");
  std::array<std::vector<PetscInt>, 3> own{std::vector<PetscInt>(lx, lx + m), std::vector<PetscInt>(ly, ly + n),
                                           std::vector<PetscInt>(lz, lz + p)};
  return fromOwnership(comm, length, periodic, {(int)M, (int)N, (int)P}, own);
}

Decomposition Decomposition::balanced(MPI_Comm comm, const Vec3 &length, const std::array<bool, 3> &periodic,
                                      const Int3 &cells, Int3 procs) {
  // Let PETSc pick the split exactly as it would for the fluid grid, then drop the DMDA.
  DM da;
  DMBoundaryType bt[3];
  for (int k = 0; k < 3; ++k) bt[k] = periodic[k] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE;
  sys::petscCheck(DMDACreate3d(comm, bt[0], bt[1], bt[2], DMDA_STENCIL_BOX, cells[0], cells[1], cells[2], procs[0],
                               procs[1], procs[2], 1, 1, nullptr, nullptr, nullptr, &da),
                  "DMDACreate3d");
  sys::petscCheck(DMSetUp(da), "DMSetUp");
  Decomposition d = fromDMDA(comm, da, length, periodic);
  sys::petscCheck(DMDestroy(&da), "DMDestroy");
  return d;
}

Int3 Decomposition::coordOf(int r) const {
  return {r % procs_[0], (r / procs_[0]) % procs_[1], r / (procs_[0] * procs_[1])};
}

void Decomposition::wrap(double x[3]) const {
  for (int d = 0; d < 3; ++d) {
    if (!periodic_[d]) continue;
    const double L = length_[d];
    if (x[d] < 0 || x[d] >= L) {
      x[d] -= L * std::floor(x[d] / L);
      if (x[d] >= L) x[d] -= L; // floor round-off at the top edge
    }
  }
}

int Decomposition::ownerOf(const double xin[3]) const {
  double x[3] = {xin[0], xin[1], xin[2]};
  wrap(x);
  Int3 c;
  for (int d = 0; d < 3; ++d) {
    const auto &cut = cuts_[d];
    // First cut strictly greater than x: the owner is the interval before it.
    auto it = std::upper_bound(cut.begin() + 1, cut.end() - 1, x[d]);
    c[d] = (int)(it - (cut.begin() + 1));
  }
  return rankOf(c);
}

Box Decomposition::boxOf(const Int3 &c) const {
  Box b;
  for (int d = 0; d < 3; ++d) {
    b.lo[d] = cuts_[d][c[d]];
    b.hi[d] = cuts_[d][c[d] + 1];
  }
  return b;
}

int Decomposition::neighbour(const Int3 &off) const {
  Int3 c;
  for (int d = 0; d < 3; ++d) {
    c[d] = coord_[d] + off[d];
    if (c[d] < 0 || c[d] >= procs_[d]) {
      if (!periodic_[d]) return -1;
      c[d] = (c[d] + procs_[d]) % procs_[d];
    }
  }
  return rankOf(c);
}

} // namespace mesh
