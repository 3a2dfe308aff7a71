#include "mesh/Grid.h"
#include "sys/PetscError.h"
#include <stdexcept>

namespace mesh {

SideKind parseSideKind(const std::string &s) {
  if (s == "periodic") return SideKind::Periodic;
  if (s == "slip") return SideKind::Slip;
  if (s == "wall") return SideKind::Wall;
  throw std::invalid_argument("'" + s + "' is not a boundary kind (periodic, slip, wall)");
}

const char *sideKindName(SideKind k) {
  switch (k) {
  case SideKind::Periodic: return "periodic";
  case SideKind::Slip: return "slip";
  case SideKind::Wall: return "wall";
  }
  return "?";
}

bool Grid::periodic(int d) const { return d == 0 ? false : side(d) == SideKind::Periodic; }

Grid::Grid(MPI_Comm comm, const GridSpec &spec, PetscInt dof) : spec_(spec) {
  DMBoundaryType bt[3];
  for (int d = 0; d < 3; ++d) bt[d] = periodic(d) ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE;
  const PetscInt *l[3] = {nullptr, nullptr, nullptr};
  for (int d = 0; d < 3; ++d)
    if (!spec.ownership[d].empty()) l[d] = spec.ownership[d].data();
  PetscErrorCode ierr = DMDACreate3d(comm, bt[0], bt[1], bt[2], DMDA_STENCIL_BOX, spec.cells[0], spec.cells[1],
                                     spec.cells[2], spec.procs[0], spec.procs[1], spec.procs[2], dof, 1, l[0], l[1],
                                     l[2], &da_);
  if (!ierr) ierr = DMSetUp(da_);
  if (ierr) throw std::runtime_error("could not create the fluid DMDA (check -da_grid_* against -da_processors_*)");
  // No DMDA coordinates: nothing reads them (cell centres come from the spec, the XDMF
  // file gives origin and spacing), and they cost a dof-3 DMDA and vector (7 MB and
  // 5-8 ms on bench C).
  PetscInt xs, ys, zs, xm, ym, zm;
  sys::petscCheck(DMDAGetCorners(da_, &xs, &ys, &zs, &xm, &ym, &zm), "DMDAGetCorners");
  start_ = {(int)xs, (int)ys, (int)zs};
  count_ = {(int)xm, (int)ym, (int)zm};
  decomp_ = Decomposition::fromDMDA(comm, da_, spec.length, {periodic(0), periodic(1), periodic(2)});
}

Grid::~Grid() { DMDestroy(&da_); }

DM Grid::createCompatible(PetscInt dof, PetscInt stencilWidth) const {
  DM other;
  if (stencilWidth <= 1) {
    sys::petscCheck(DMDACreateCompatibleDMDA(da_, dof, &other), "DMDACreateCompatibleDMDA");
    return other;
  }
  MPI_Comm comm = PetscObjectComm((PetscObject)da_);
  PetscInt m, n, p;
  const PetscInt *l[3];
  sys::petscCheck(DMDAGetInfo(da_, nullptr, nullptr, nullptr, nullptr, &m, &n, &p, nullptr, nullptr, nullptr, nullptr,
                              nullptr, nullptr),
                  "DMDAGetInfo");
  sys::petscCheck(DMDAGetOwnershipRanges(da_, &l[0], &l[1], &l[2]), "DMDAGetOwnershipRanges");
  const PetscInt procs[3] = {m, n, p};
  for (int d = 0; d < 3; ++d)
    for (PetscInt r = 0; r < procs[d]; ++r)
      if (l[d][r] < stencilWidth)
        throw std::invalid_argument(std::string("a rank owns ") + std::to_string(l[d][r]) + " cells along " + "xyz"[d] +
                                    ", fewer than the " + std::to_string(stencilWidth) + "-cell ghost layer needed");
  DMBoundaryType bt[3];
  for (int d = 0; d < 3; ++d) bt[d] = periodic(d) ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE;
  sys::petscCheck(DMDACreate3d(comm, bt[0], bt[1], bt[2], DMDA_STENCIL_BOX, spec_.cells[0], spec_.cells[1],
                               spec_.cells[2], m, n, p, dof, stencilWidth, l[0], l[1], l[2], &other),
                  "DMDACreate3d");
  sys::petscCheck(DMSetUp(other), "DMSetUp");
  return other;
}

} // namespace mesh
