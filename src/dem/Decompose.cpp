#include "dem/Decompose.h"

namespace dem {

mesh::Decomposition decompose(MPI_Comm comm, const mesh::Vec3 &length, const std::array<bool, 3> &periodic,
                              const mesh::Int3 &cells, mesh::Int3 procs) {
  DM da;
  DMBoundaryType bt[3];
  for (int k = 0; k < 3; ++k) bt[k] = periodic[k] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE;
  DMDACreate3d(comm, bt[0], bt[1], bt[2], DMDA_STENCIL_BOX, cells[0], cells[1], cells[2], procs[0], procs[1], procs[2], 1,
               1, nullptr, nullptr, nullptr, &da);
  DMSetUp(da);
  PetscInt m, n, p;
  DMDAGetInfo(da, nullptr, nullptr, nullptr, nullptr, &m, &n, &p, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr);
  const PetscInt *lx, *ly, *lz;
  DMDAGetOwnershipRanges(da, &lx, &ly, &lz);
  std::array<std::vector<PetscInt>, 3> own{std::vector<PetscInt>(lx, lx + m), std::vector<PetscInt>(ly, ly + n),
                                           std::vector<PetscInt>(lz, lz + p)};
  DMDestroy(&da);
  return mesh::Decomposition::fromOwnership(comm, length, periodic, cells, own);
}

} // namespace dem
