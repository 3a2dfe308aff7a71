#include "app/scenes/FibreTest.h"
#include "sys/PetscError.h"
#include <algorithm>

namespace app {

mesh::Decomposition FibreChain::decomposition(MPI_Comm comm, const mesh::Vec3 &box) const {
  return mesh::Decomposition::balanced(comm, box, {false, false, false}, {4, 4, std::max(spheres, 4 * ranks)},
                                       {1, 1, ranks});
}

FibreChain fibreChain(MPI_Comm comm, const FibreTestParams &p, int held) {
  FibreChain c;
  sys::petscCheck(MPI_Comm_size(comm, &c.ranks), "MPI_Comm_size");
  c.spheres = dem::spheresPerFibre(p.fibre);
  c.held = std::max(1, held);
  c.d = p.fibre.diameter;
  c.spacing = dem::chainSpacing(p.fibre);
  c.lambda = p.bond.radiusRatio;
  return c;
}

dem::DemConfig fibreTestConfig(const FibreTestParams &p) {
  dem::DemConfig cfg;
  cfg.bonds = true;
  cfg.damping = p.damping;
  cfg.dampingCoefficient = p.dampingCoefficient;
  cfg.bond = p.bond;
  cfg.dtSafety = p.dtSafety;
  return cfg;
}

} // namespace app
