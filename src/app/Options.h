#pragma once
// Typed, validated access to the PETSc options database. Every option a run
// may read is declared through an OptionReader with its unit, default and
// limits; the same declarations produce -help. Bad values raise InputError
// naming the option and the limit.
#include <petscsys.h>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace app {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct OptionInfo {
  std::string name, unit, defaultText, help, group;
};

class OptionReader {
public:
  // helpOnly: record declarations for -help, do not read or validate.
  explicit OptionReader(bool helpOnly = false) : helpOnly_(helpOnly) {}
  void group(const std::string &g) { group_ = g; }

  double real(const char *name, double def, const char *unit, const char *help, double lo = -1e300, double hi = 1e300,
              bool loOpen = false);
  int integer(const char *name, int def, const char *help, int lo = -2147483647, int hi = 2147483647);
  bool flag(const char *name, bool def, const char *help);
  std::string text(const char *name, const std::string &def, const char *help,
                   const std::vector<std::string> &choices = {});
  std::array<double, 3> real3(const char *name, std::array<double, 3> def, const char *unit, const char *help,
                              double lo, bool loOpen);
  std::vector<std::string> list(const char *name, const char *help); // comma separated
  bool given(const char *name) const;

  const std::vector<OptionInfo> &catalog() const { return info_; }
  void printHelp(FILE *out) const;
  bool helpOnly() const { return helpOnly_; }

private:
  void record(const char *name, const char *unit, const std::string &def, const char *help);
  bool helpOnly_;
  std::string group_;
  std::vector<OptionInfo> info_;
};

// Options given but never read (misspellings): throws InputError naming them.
void rejectUnusedOptions();
std::string fmt(double v);

} // namespace app
