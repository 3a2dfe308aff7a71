#include "app/Output.h"
#include "app/Options.h"
#include "io/RankZeroH5.h"
#include "io/TextFile.h"
#include "sys/PetscError.h"
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <sstream>
#include <sys/stat.h>

namespace app {

namespace {
std::string quote(const std::string &s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}
std::string num(double v) {
  if (!std::isfinite(v)) return "null"; // JSON has no NaN; a script sees null, never a fake number
  char b[64];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}
int rankOf(MPI_Comm c) {
  int r;
  sys::petscCheck(MPI_Comm_rank(c, &r), "MPI_Comm_rank");
  return r;
}
std::string systemError() { return std::strerror(errno ? errno : EIO); }
void mkdirs(const std::string &p) {
  std::string cur;
  std::stringstream ss(p);
  std::string part;
  if (!p.empty() && p[0] == '/') cur = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    cur += part + "/";
    mkdir(cur.c_str(), 0755);
  }
}
} // namespace

Json &Json::raw(const std::string &k, const std::string &v) {
  items_.emplace_back(k, v);
  return *this;
}
Json &Json::set(const std::string &k, double v) { return raw(k, num(v)); }
Json &Json::set(const std::string &k, int v) { return raw(k, std::to_string(v)); }
Json &Json::set(const std::string &k, bool v) { return raw(k, v ? "true" : "false"); }
Json &Json::set(const std::string &k, const std::string &v) { return raw(k, quote(v)); }
Json &Json::set(const std::string &k, const std::vector<std::string> &v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quote(v[i]);
  return raw(k, s + "]");
}
Json &Json::set(const std::string &k, const std::vector<int> &v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return raw(k, s + "]");
}
std::string Json::str() const {
  std::string s = "{\n";
  for (size_t i = 0; i < items_.size(); ++i)
    s += "  " + quote(items_[i].first) + ": " + items_[i].second + (i + 1 < items_.size() ? ",\n" : "\n");
  return s + "}\n";
}

OutputDir::OutputDir(MPI_Comm comm, const std::string &dir) : comm_(comm), dir_(dir) {
  int ok = 1;
  if (rankOf(comm) == 0) {
    mkdirs(dir);
    struct stat st;
    ok = stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
    std::remove(file("summary.json").c_str()); // a failed run must not leave an old success behind
  }
  sys::petscCheck(MPI_Bcast(&ok, 1, MPI_INT, 0, comm), "MPI_Bcast");
  if (!ok) throw InputError("-output_dir: cannot create directory '" + dir + "'");
}

void OutputDir::writeSummary(const Json &j) const { io::writeTextFile(comm_, file("summary.json"), j.str()); }

History::History(MPI_Comm comm, const std::string &path, const std::vector<std::string> &cols, double keepUntil)
    : comm_(comm), path_(path), ncol_(cols.size()) {
  std::string header;
  for (size_t i = 0; i < cols.size(); ++i) header += (i ? "," : "") + cols[i];
  int kept = 0;
  std::string why;
  if (rankOf(comm) == 0) {
    std::vector<std::string> rows;
    if (keepUntil >= 0) {
      // Rows up to the restart time; rows a crashed run wrote after it are dropped.
      if (FILE *old = std::fopen(path.c_str(), "r")) {
        char line[4096];
        bool same = std::fgets(line, sizeof line, old) && std::string(line) == header + "\n";
        while (same && std::fgets(line, sizeof line, old))
          if (std::strtod(line, nullptr) <= keepUntil * (1 + 1e-9) + 1e-300) rows.push_back(line); // rows carry 10 digits
        std::fclose(old);
        kept = same ? 1 : 0;
      }
    }
    errno = 0;
    f_ = std::fopen(path.c_str(), "w");
    bool ok = f_ && std::fprintf(f_, "%s\n", header.c_str()) >= 0;
    for (const auto &r : rows) ok = ok && std::fputs(r.c_str(), f_) >= 0;
    if (!(ok && std::fflush(f_) == 0)) why = systemError();
  }
  sys::petscCheck(MPI_Bcast(&kept, 1, MPI_INT, 0, comm), "MPI_Bcast");
  io::shareFailure(comm, why, path);
  continued_ = kept != 0;
}
History::~History() {
  if (f_) std::fclose(f_);
}
void History::row(const std::vector<double> &v) {
  std::string why;
  if (f_) {
    errno = 0;
    bool ok = true;
    for (size_t i = 0; i < v.size() && i < ncol_; ++i) ok = ok && std::fprintf(f_, "%s%.10g", i ? "," : "", v[i]) >= 0;
    // Flushed: a crash later keeps every row already written; a full disk shows here.
    if (!(ok && std::fprintf(f_, "\n") >= 0 && std::fflush(f_) == 0)) why = systemError();
  }
  io::shareFailure(comm_, why, path_);
}

} // namespace app
