#include "app/Options.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace app {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void OptionReader::record(const char *name, const char *unit, const std::string &def, const char *help) {
  for (auto &o : info_)
    if (o.name == name) return;
  info_.push_back({name, unit ? unit : "", def, help, group_});
}

bool OptionReader::given(const char *name) const {
  PetscBool has = PETSC_FALSE;
  sys::petscCheck(PetscOptionsHasName(nullptr, nullptr, name, &has), "PetscOptionsHasName");
  return has;
}

namespace {
// An option that takes a value, given without one, is refused (PETSc would keep the
// default silently).
void requireValue(const char *name) {
  PetscBool has = PETSC_FALSE;
  sys::petscCheck(PetscOptionsHasName(nullptr, nullptr, name, &has), "PetscOptionsHasName");
  if (!has) return;
  char buf[8] = "";
  PetscBool set = PETSC_FALSE;
  sys::petscCheck(PetscOptionsGetString(nullptr, nullptr, name, buf, sizeof buf, &set), "PetscOptionsGetString");
  if (!set || !buf[0]) throw InputError(std::string(name) + " needs a value (see -help)");
}
// A malformed value makes PETSc's option getters print a traceback before they return
// the error; the caller turns it into one InputError line, so keep PETSc quiet.
template <class Get> PetscErrorCode quietly(Get get) {
  sys::petscCheck(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
  const PetscErrorCode ierr = get();
  sys::petscCheck(PetscPopErrorHandler(), "PetscPopErrorHandler");
  return ierr;
}
} // namespace

double OptionReader::real(const char *name, double def, const char *unit, const char *help, double lo, double hi,
                          bool loOpen) {
  record(name, unit, fmt(def), help);
  if (helpOnly_) return def;
  requireValue(name);
  PetscReal v = def;
  PetscBool set = PETSC_FALSE;
  if (quietly([&] { return PetscOptionsGetReal(nullptr, nullptr, name, &v, &set); }))
    throw InputError(std::string(name) + ": expected a number");
  if (!std::isfinite(v)) throw InputError(std::string(name) + ": value must be finite");
  if ((loOpen ? v <= lo : v < lo) || v > hi) {
    std::string lim = (loOpen ? "> " : ">= ") + fmt(lo);
    if (hi < 1e300) lim += " and <= " + fmt(hi);
    throw InputError(std::string(name) + " = " + fmt(v) + " is out of range: it must be " + lim +
                     (unit && *unit ? std::string(" (") + unit + ")" : ""));
  }
  return v;
}

int OptionReader::integer(const char *name, int def, const char *help, int lo, int hi) {
  record(name, "", std::to_string(def), help);
  if (helpOnly_) return def;
  requireValue(name);
  PetscInt v = def;
  PetscBool set;
  if (quietly([&] { return PetscOptionsGetInt(nullptr, nullptr, name, &v, &set); })) throw InputError(std::string(name) + ": expected an integer");
  if (v < lo || v > hi)
    throw InputError(std::string(name) + " = " + std::to_string(v) + " is out of range: it must be >= " +
                     std::to_string(lo) + (hi < 2147483647 ? " and <= " + std::to_string(hi) : ""));
  return (int)v;
}

bool OptionReader::flag(const char *name, bool def, const char *help) {
  record(name, "", def ? "true" : "false", help);
  if (helpOnly_) return def;
  PetscBool v = def ? PETSC_TRUE : PETSC_FALSE, set;
  if (quietly([&] { return PetscOptionsGetBool(nullptr, nullptr, name, &v, &set); }))
    throw InputError(std::string(name) + ": expected true or false");
  return v;
}

std::string OptionReader::text(const char *name, const std::string &def, const char *help,
                               const std::vector<std::string> &choices) {
  std::string h = help, list;
  for (size_t i = 0; i < choices.size(); ++i) list += (i ? "|" : "") + choices[i];
  if (!choices.empty()) h += " (" + list + ")";
  record(name, "", def, h.c_str());
  if (helpOnly_) return def;
  requireValue(name);
  char buf[PETSC_MAX_PATH_LEN] = "";
  PetscBool set = PETSC_FALSE;
  sys::petscCheck(PetscOptionsGetString(nullptr, nullptr, name, buf, sizeof buf, &set), "PetscOptionsGetString");
  std::string v = set ? buf : def;
  if (!choices.empty() && std::find(choices.begin(), choices.end(), v) == choices.end())
    throw InputError(std::string(name) + " = '" + v + "' is not one of: " + list);
  return v;
}

std::array<double, 3> OptionReader::real3(const char *name, std::array<double, 3> def, const char *unit,
                                          const char *help, double lo, bool loOpen) {
  record(name, unit, fmt(def[0]) + "," + fmt(def[1]) + "," + fmt(def[2]), help);
  if (helpOnly_) return def;
  requireValue(name);
  PetscReal v[3] = {def[0], def[1], def[2]};
  PetscInt n = 3;
  PetscBool set = PETSC_FALSE;
  if (quietly([&] { return PetscOptionsGetRealArray(nullptr, nullptr, name, v, &n, &set); }))
    throw InputError(std::string(name) + ": expected three comma-separated numbers Lx,Ly,Lz");
  if (set && n != 3) throw InputError(std::string(name) + ": expected three comma-separated numbers Lx,Ly,Lz");
  for (double x : v)
    if (!std::isfinite(x) || (loOpen ? x <= lo : x < lo))
      throw InputError(std::string(name) + ": every entry must be " + (loOpen ? "> " : ">= ") + fmt(lo) + " " + unit);
  return {v[0], v[1], v[2]};
}

std::vector<std::string> OptionReader::list(const char *name, const char *help) {
  record(name, "", "", help);
  std::vector<std::string> out;
  if (helpOnly_) return out;
  requireValue(name);
  char buf[4096] = "";
  PetscBool set = PETSC_FALSE;
  sys::petscCheck(PetscOptionsGetString(nullptr, nullptr, name, buf, sizeof buf, &set), "PetscOptionsGetString");
  if (!set) return out;
  std::stringstream ss(buf);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

void OptionReader::printHelp(FILE *out) const {
  std::string g;
  for (auto &o : info_) {
    if (o.group != g) {
      g = o.group;
      std::fprintf(out, "\n%s:\n", g.c_str());
    }
    std::string lhs = "  " + o.name + " <" + o.defaultText + ">";
    if (!o.unit.empty()) lhs += " [" + o.unit + "]";
    std::fprintf(out, "%-48s %s\n", lhs.c_str(), o.help.c_str());
  }
  std::fprintf(out, "\nPETSc solver options: -flow_ksp_* (saddle point), -velocity_* (velocity block),\n"
                    "-pressure_* (Schur inner solve, e.g. -pressure_pc_type mg -pressure_pc_mg_levels 3),\n"
                    "-log_view (cost per stage and effect).\n");
}

void rejectUnusedOptions() {
  PetscInt n;
  char **names, **values;
  sys::petscCheck(PetscOptionsLeftGet(nullptr, &n, &names, &values), "PetscOptionsLeftGet");
  // Options PETSc reads only at finalize, or that steer PETSc itself.
  static const char *petscOwned[] = {"log_view", "options_left", "memory_view", "malloc_debug", "malloc_dump",
                                     "options_file", "help", "log_view_memory", "info", "fp_trap", "on_error_abort",
                                     "check_pointer_intensity", "malloc", "objects_dump", "history"};
  // Viewers a KSP reads only when its solve ends (KSPSolve: KSPConvergedReasonViewFromOptions,
  // KSPViewFromOptions, ...), on the solvers' prefixes; matched whole, so a misspelling is still caught.
  static const char *solverPrefixes[] = {"flow_", "velocity_", "pressure_", "schur_", "darcy_"};
  static const char *atSolve[] = {"ksp_converged_reason", "ksp_view", "ksp_view_final_residual",
                                  "ksp_view_eigenvalues", "ksp_view_singularvalues", "ksp_view_mat",
                                  "ksp_view_rhs", "ksp_view_solution"};
  std::string bad;
  for (PetscInt i = 0; i < n; ++i) {
    bool owned = false;
    for (const char *p : petscOwned)
      if (!std::strncmp(names[i], p, std::strlen(p))) owned = true;
    for (const char *p : solverPrefixes)
      for (const char *v : atSolve)
        if (std::string(names[i]) == std::string(p) + v) owned = true;
    if (!owned) bad += (bad.empty() ? "-" : ", -") + std::string(names[i]);
  }
  sys::petscCheck(PetscOptionsLeftRestore(nullptr, &n, &names, &values), "PetscOptionsLeftRestore");
  if (!bad.empty())
    throw InputError("unknown or unused option " + bad + " (misspelled, or not read by this scene; see -help)");
}

} // namespace app
