#include "io/Series.h"
#include "io/TextFile.h"
#include "io/Xdmf.h"
#include "sys/PetscError.h"
#include <hdf5.h>
#include <algorithm>
#include <cstdio>
#include <map>
#include <sys/stat.h>

namespace io {
namespace {

struct Step {
  double time = 0;
  std::string grid;
};

// A group's scalar double and string attributes, read on rank 0; false if absent.
bool readStep(hid_t file, const std::string &name, Step &s) {
  const hid_t g = H5Gopen2(file, name.c_str(), H5P_DEFAULT);
  if (g < 0) return false;
  bool ok = false;
  if (H5Aexists(g, "time") > 0 && H5Aexists(g, "xdmf") > 0) {
    const hid_t t = H5Aopen(g, "time", H5P_DEFAULT), x = H5Aopen(g, "xdmf", H5P_DEFAULT);
    const hid_t type = H5Aget_type(x);
    std::string text(H5Tget_size(type), '\0');
    ok = H5Aread(t, H5T_NATIVE_DOUBLE, &s.time) >= 0 && H5Aread(x, type, &text[0]) >= 0;
    s.grid = text.c_str();
    H5Tclose(type);
    H5Aclose(t);
    H5Aclose(x);
  }
  H5Gclose(g);
  return ok;
}

herr_t collect(hid_t, const char *name, const H5L_info_t *, void *out) {
  int k;
  char tail;
  if (std::sscanf(name, "step_%d%c", &k, &tail) == 1) static_cast<std::map<int, std::string> *>(out)->emplace(k, name);
  return 0;
}

} // namespace

Series::Series(MPI_Comm comm, const std::string &dir, const std::string &stem, double keepUntil)
    : comm_(comm), dir_(dir), stem_(stem), h5_(dir + "/" + stem + ".h5") {
  int rank;
  sys::petscCheck(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  RankZeroH5 f(comm, h5_, keepUntil >= 0 ? RankZeroH5::Mode::Append : RankZeroH5::Mode::Create);
  // Rank 0 reads the steps the file holds; the ones after keepUntil go.
  std::vector<std::string> drop;
  int listed = 1;
  if (rank == 0 && keepUntil >= 0) {
    std::map<int, std::string> names;
    listed = H5Literate((hid_t)f.handle(), H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, collect, &names) >= 0;
    for (const auto &kv : names) {
      Step s;
      // A step the crashed run did not finish (no attributes yet) goes as well.
      if (readStep((hid_t)f.handle(), kv.second, s) && s.time <= keepUntil * (1 + 1e-9) + 1e-300) {
        times_.push_back(s.time);
        grids_.push_back(s.grid);
        next_ = kv.first + 1;
      } else
        drop.push_back(kv.second);
    }
  }
  sys::petscCheck(MPI_Bcast(&listed, 1, MPI_INT, 0, comm), "MPI_Bcast");
  if (!listed) // a partial listing would keep steps it did not see next to new ones
    throw IoError("cannot list the steps of " + h5_ + " (damaged): move it away to start a new series");
  int n = (int)drop.size();
  sys::petscCheck(MPI_Bcast(&n, 1, MPI_INT, 0, comm), "MPI_Bcast");
  for (int i = 0; i < n; ++i) {
    std::string name = rank == 0 ? drop[i] : std::string();
    int len = (int)name.size();
    sys::petscCheck(MPI_Bcast(&len, 1, MPI_INT, 0, comm), "MPI_Bcast");
    name.resize((size_t)len);
    sys::petscCheck(MPI_Bcast(&name[0], len, MPI_CHAR, 0, comm), "MPI_Bcast");
    f.remove(name);
  }
  int counts[2] = {(int)times_.size(), next_};
  sys::petscCheck(MPI_Bcast(counts, 2, MPI_INT, 0, comm), "MPI_Bcast");
  times_.resize((size_t)counts[0]);
  sys::petscCheck(MPI_Bcast(times_.data(), counts[0], MPI_DOUBLE, 0, comm), "MPI_Bcast");
  next_ = counts[1];
  kept_ = counts[0];
  f.close();
  writeIndex();
}

void Series::add(double time, const StepWriter &write) {
  const double t0 = MPI_Wtime();
  char name[32];
  std::snprintf(name, sizeof name, "/step_%06d", next_);
  std::string grid;
  {
    RankZeroH5 f(comm_, h5_, RankZeroH5::Mode::Append);
    f.group(name);
    grid = write(f, stem_ + ".h5", name);
    // The attributes last: a step without them is one a crash interrupted.
    f.attribute(name, "time", time);
    f.attribute(name, "xdmf", grid);
    f.close();
  }
  ++next_;
  times_.push_back(time);
  grids_.push_back(grid);
  writeIndex();
  seconds_ += MPI_Wtime() - t0;
}

long long Series::bytes() const {
  long long b = 0;
  struct stat st;
  for (const std::string &p : {h5_, dir_ + "/" + stem_ + ".xmf"})
    if (stat(p.c_str(), &st) == 0) b += (long long)st.st_size;
  return b;
}

void Series::writeIndex() const { writeTextFile(comm_, dir_ + "/" + stem_ + ".xmf", xdmfTemporalFile(stem_, grids_)); }

} // namespace io
