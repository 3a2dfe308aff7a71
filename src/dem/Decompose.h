#pragma once
// A particle-only Decomposition (no fluid DMDA kept). Same split as
// mesh::Decomposition::balanced, but the Decomposition keeps the caller's
// communicator: balanced() currently stores the DMDA's inner PETSc
// communicator, which DMDestroy frees (reported to the mesh owner).
#include "mesh/Decomposition.h"

namespace dem {

mesh::Decomposition decompose(MPI_Comm comm, const mesh::Vec3 &length, const std::array<bool, 3> &periodic,
                              const mesh::Int3 &cells,
                              mesh::Int3 procs = {PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE});

} // namespace dem
