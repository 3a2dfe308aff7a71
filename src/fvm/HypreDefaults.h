#pragma once
// The tuned defaults of a hypre preconditioner (BoomerAMG, PFMG) for one options
// prefix, in the options database only for the lifetime of this object, around the one
// KSPSetFromOptions call that reads them. PETSc 3.18 sets hypre's parameters only from
// the options database (PCSetFromOptions_HYPRE has no C setters), so this is the one
// place fibreperm writes solver defaults there; every other default is set in code
// before the solver's SetFromOptions. An option the user gave wins and is kept; the
// unused-option check and a second solver in the process never see the defaults.
#include <petscsys.h>
#include <string>
#include <vector>

namespace fvm {

class HypreDefaults {
public:
  // prefix such as "-velocity_"; pcType: the PC type the KSP under that prefix will
  // have (defaults only for hypre, and for pfmg under -pressure_, so no other PC
  // leaves them unused).
  HypreDefaults(const std::string &prefix, const std::string &pcType);
  ~HypreDefaults();
  HypreDefaults(const HypreDefaults &) = delete;
  HypreDefaults &operator=(const HypreDefaults &) = delete;

private:
  PetscErrorCode set(const std::string &name, const char *value);
  void clear();
  std::vector<std::string> inserted_;
};

} // namespace fvm
