#include "fvm/HypreDefaults.h"
#include "sys/PetscError.h"
#include <petscpc.h>

namespace fvm {

// 3D-tuned BoomerAMG (HMIS coarsening, ext+i interpolation, aggressive first level):
// hypre's defaults are tuned for 2D and cost more per cycle in 3D. The pressure
// (Laplacian-like) block also gets Chebyshev smoothing, cheaper per cycle at the same
// iteration counts; PFMG gets symmetric red/black Gauss-Seidel, the same cycle count as
// its default weighted Jacobi at half the set-up (docs/fluid.md, "Solver choices").
HypreDefaults::HypreDefaults(const std::string &prefix, const std::string &pcType) {
  PetscErrorCode ierr = 0;
  if (pcType == PCHYPRE) {
    const char *kv[][2] = {{"strong_threshold", "0.5"}, {"coarsen_type", "HMIS"}, {"interp_type", "ext+i"},
                           {"P_max", "4"}, {"agg_nl", "1"}};
    for (auto &e : kv)
      if (!ierr) ierr = set(prefix + "pc_hypre_boomeramg_" + e[0], e[1]);
    if (!ierr && prefix == "-pressure_") ierr = set(prefix + "pc_hypre_boomeramg_relax_type_all", "Chebyshev");
  } else if (pcType == PCPFMG && prefix == "-pressure_")
    ierr = set(prefix + "pc_pfmg_relax_type", "symmetric-red/black-gauss-seidel");
  if (ierr) clear(); // a throwing constructor runs no destructor
  sys::petscCheck(ierr, "fvm::HypreDefaults");
}

HypreDefaults::~HypreDefaults() { clear(); }

void HypreDefaults::clear() {
  for (const std::string &name : inserted_) PetscOptionsClearValue(nullptr, name.c_str());
  inserted_.clear();
}

PetscErrorCode HypreDefaults::set(const std::string &name, const char *value) {
  PetscBool given = PETSC_FALSE;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, name.c_str(), &given));
  if (given) PetscFunctionReturn(0);
  PetscCall(PetscOptionsSetValue(nullptr, name.c_str(), value));
  inserted_.push_back(name);
  PetscFunctionReturn(0);
}

} // namespace fvm
