#pragma once
// Results a script can read: summary.json (one object) and history.csv (one row
// per output step). Fields, particles and series in HDF5: src/io.
#include <mpi.h>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace app {

// Ordered JSON object of scalars, strings, booleans and small arrays.
class Json {
public:
  Json &set(const std::string &k, double v);
  Json &set(const std::string &k, int v);
  Json &set(const std::string &k, bool v);
  Json &set(const std::string &k, const std::string &v);
  Json &set(const std::string &k, const char *v) { return set(k, std::string(v)); }
  Json &set(const std::string &k, const std::vector<std::string> &v);
  Json &set(const std::string &k, const std::vector<int> &v);
  std::string str() const;

private:
  Json &raw(const std::string &k, const std::string &v);
  std::vector<std::pair<std::string, std::string>> items_;
};

class OutputDir {
public:
  OutputDir(MPI_Comm comm, const std::string &dir); // creates it; removes a stale summary.json
  const std::string &path() const { return dir_; }
  std::string file(const std::string &name) const { return dir_ + "/" + name; }
  // Written atomically (temporary file, then rename) by rank 0; collective: a failure
  // throws io::IoError on every rank.
  void writeSummary(const Json &j) const;

private:
  MPI_Comm comm_;
  std::string dir_;
};

class History {
public:
  // A new file with a header row; with keepUntil >= 0 (a restart at that time)
  // an existing file with the same header keeps its rows up to keepUntil and
  // the run appends after them. Collective, as is row(): rank 0 writes and a failure
  // throws io::IoError on every rank.
  History(MPI_Comm comm, const std::string &path, const std::vector<std::string> &columns, double keepUntil = -1);
  ~History();
  // Whether the rows before keepUntil were kept from an existing file.
  bool continued() const { return continued_; }
  void row(const std::vector<double> &values);

private:
  MPI_Comm comm_;
  std::string path_;
  FILE *f_ = nullptr; // rank 0's
  size_t ncol_;
  bool continued_ = false;
};

} // namespace app
