#pragma once
// What the one-fibre DEM tests without fluid (tension, cantilever) share: the fibre and
// bond they are built from, the DEM step and damping, the chain those give, and the
// DEM system's configuration and decomposition (the fibre along z, split over the ranks).
#include "dem/FibreBuilder.h"
#include "dem/Params.h"
#include "mesh/Decomposition.h"
#include <mpi.h>

namespace app {

struct FibreTestParams {
  dem::FibreSpec fibre;   // geometry and density (fibre.ends is ignored)
  dem::BondParams bond;   // stiffness, lambda, strengths
  bool damping = true;    // local damping (quasi-static pull, static equilibrium)
  double dampingCoefficient = 0.7;
  double dt = 0;          // <= 0: dtSafety * critical
  double dtSafety = 0.2;
};

// The chain of a test fibre: the ranks it is split over, its spheres, those held at an
// end (at least one), its diameter, sphere spacing and bond radius ratio lambda.
struct FibreChain {
  int ranks = 1, spheres = 0, held = 1;
  double d = 0, spacing = 0, lambda = 1;
  // The box (the fibre along z) split along z over the ranks.
  mesh::Decomposition decomposition(MPI_Comm comm, const mesh::Vec3 &box) const;
};
FibreChain fibreChain(MPI_Comm comm, const FibreTestParams &p, int held);

// Bonds, the damping asked, the bond parameters and the step's safety factor.
dem::DemConfig fibreTestConfig(const FibreTestParams &p);

} // namespace app
