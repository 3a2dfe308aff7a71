#include "io/RankZeroH5.h"
#include "sys/PetscError.h"
#include <hdf5.h>
#include <petscdmda.h>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <functional>
#include <unistd.h>
#include <vector>

namespace io {
namespace {

// The innermost HDF5 error message (the first one recorded, where it was detected).
herr_t innermost(unsigned n, const H5E_error2_t *e, void *out) {
  if (n == 0 && e->desc) *static_cast<std::string *>(out) = e->desc;
  return 0;
}

hid_t hdf5Int() { return sizeof(PetscInt) == 8 ? H5T_NATIVE_LLONG : H5T_NATIVE_INT; }

// Rows go to rank 0 in pieces of at most this many rows (an MPI count is an int).
const long long kPieceRows = 1 << 22;

} // namespace

std::string lastSystemError() {
  std::string stack;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &stack);
  // The sec2 driver's message carries the system's own: "..., error message = 'No space left on device', ...".
  const std::string tag = "error message = '";
  const size_t at = stack.find(tag);
  if (at != std::string::npos) {
    const size_t end = stack.find('\'', at + tag.size());
    return stack.substr(at + tag.size(), end == std::string::npos ? std::string::npos : end - at - tag.size());
  }
  if (errno) return std::strerror(errno);
  return stack.empty() ? "unknown error" : stack;
}

RankZeroH5::RankZeroH5(MPI_Comm comm, const std::string &path, Mode mode) : comm_(comm), path_(path) {
  sys::petscCheck(MPI_Comm_rank(comm, &rank_), "MPI_Comm_rank");
  sys::petscCheck(MPI_Comm_size(comm, &size_), "MPI_Comm_size");
  bool ok = true;
  if (rank_ == 0) {
    errorsOff_.emplace();
    errno = 0;
    if (mode == Mode::Append && access(path.c_str(), F_OK) == 0)
      file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    else
      file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ok = note(file_ >= 0);
  }
  try {
    agree(ok, mode == Mode::Append ? "cannot open it" : "cannot create it");
  } catch (...) { // no destructor runs for a constructor that throws
    release();
    throw;
  }
}

RankZeroH5::~RankZeroH5() { release(); }

void RankZeroH5::release() {
  if (rank_ != 0) return;
  if (file_ >= 0) H5Fclose((hid_t)file_);
  file_ = -1;
  errorsOff_.reset();
}

bool RankZeroH5::note(bool ok) {
  // HDF5 clears its error stack at every call: the reason is taken at the failure.
  if (!ok && why_.empty()) why_ = lastSystemError();
  return ok;
}

long long RankZeroH5::createDataset(const std::string &name, int rank, const unsigned long long *dims,
                                    long long &space, long long type) {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1); // parents such as /fluid are made on the way
  std::vector<hsize_t> d(dims, dims + rank);
  space = H5Screate_simple(rank, d.data(), nullptr);
  const hid_t set = H5Dcreate2((hid_t)file_, name.c_str(), (hid_t)type, (hid_t)space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  note(set >= 0);
  return set;
}

bool RankZeroH5::writeSlab(long long set, long long space, int rank, const unsigned long long *start,
                           const unsigned long long *count, const void *data, long long type) {
  std::vector<hsize_t> s0(start, start + rank), n(count, count + rank);
  const hid_t mem = H5Screate_simple(rank, n.data(), nullptr);
  const bool ok = note(H5Sselect_hyperslab((hid_t)space, H5S_SELECT_SET, s0.data(), nullptr, n.data(), nullptr) >= 0) &&
                  note(H5Dwrite((hid_t)set, (hid_t)type, mem, (hid_t)space, H5P_DEFAULT, data) >= 0);
  H5Sclose(mem);
  return ok;
}

bool RankZeroH5::closeDataset(long long set, long long space) {
  const bool ok = set < 0 || note(H5Dclose((hid_t)set) >= 0);
  H5Sclose((hid_t)space);
  return ok;
}

void RankZeroH5::agree(bool ok, const std::string &what) {
  note(ok);
  int good = ok ? 1 : 0;
  sys::petscCheck(MPI_Bcast(&good, 1, MPI_INT, 0, comm_), "MPI_Bcast");
  if (good) return;
  std::string msg;
  if (rank_ == 0) msg = "cannot write " + path_ + " (" + what + "): " + why_;
  int len = (int)msg.size();
  sys::petscCheck(MPI_Bcast(&len, 1, MPI_INT, 0, comm_), "MPI_Bcast");
  msg.resize((size_t)len);
  sys::petscCheck(MPI_Bcast(&msg[0], len, MPI_CHAR, 0, comm_), "MPI_Bcast");
  throw IoError(msg);
}

void RankZeroH5::group(const std::string &name) {
  bool ok = true;
  if (rank_ == 0) {
    errno = 0;
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t g = H5Gcreate2((hid_t)file_, name.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
    ok = note(g >= 0) && note(H5Gclose(g) >= 0);
    H5Pclose(lcpl);
  }
  agree(ok, "group " + name);
}

namespace {
bool writeAttribute(const std::function<bool(bool)> &note, hid_t file, const std::string &parent, const std::string &name, hid_t type, const void *value) {
  const hid_t obj = H5Oopen(file, parent.c_str(), H5P_DEFAULT);
  if (!note(obj >= 0)) return false;
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = note(a >= 0) && note(H5Awrite(a, type, value) >= 0);
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  H5Oclose(obj);
  return ok;
}
} // namespace

void RankZeroH5::attribute(const std::string &parent, const std::string &name, double value) {
  errno = 0;
  agree(rank_ != 0 || writeAttribute([this](bool ok) { return note(ok); }, (hid_t)file_, parent, name, H5T_NATIVE_DOUBLE, &value), "attribute " + name);
}

void RankZeroH5::attribute(const std::string &parent, const std::string &name, int value) {
  const PetscInt v = value;
  errno = 0;
  agree(rank_ != 0 || writeAttribute([this](bool ok) { return note(ok); }, (hid_t)file_, parent, name, hdf5Int(), &v), "attribute " + name);
}

void RankZeroH5::attribute(const std::string &parent, const std::string &name, const std::string &value) {
  bool ok = true;
  if (rank_ == 0) {
    errno = 0;
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size() + 1);
    ok = writeAttribute([this](bool ok) { return note(ok); }, (hid_t)file_, parent, name, type, value.c_str());
    H5Tclose(type);
  }
  agree(ok, "attribute " + name);
}

void RankZeroH5::dmda(const std::string &name, DM dm, Vec v) {
  PetscInt M, N, P, dof;
  sys::petscCheck(DMDAGetInfo(dm, nullptr, &M, &N, &P, nullptr, nullptr, nullptr, &dof, nullptr, nullptr, nullptr,
                              nullptr, nullptr),
                  "DMDAGetInfo");
  PetscInt c[6]; // corner and extent of this rank's box: x y z, then xm ym zm
  sys::petscCheck(DMDAGetCorners(dm, &c[0], &c[1], &c[2], &c[3], &c[4], &c[5]), "DMDAGetCorners");
  const PetscScalar *a;
  // The owned box, x fastest, dof innermost: the dataset's order.
  sys::petscCheck(VecGetArrayRead(v, &a), "VecGetArrayRead");
  bool ok = true;
  if (rank_ != 0) {
    sys::petscCheck(MPI_Send(c, 6, MPIU_INT, 0, 0, comm_), "MPI_Send");
    sys::petscCheck(MPI_Send(a, (int)(c[3] * c[4] * c[5] * dof), MPI_DOUBLE, 0, 1, comm_), "MPI_Send");
  } else {
    errno = 0;
    const unsigned long long dims[4] = {(unsigned long long)P, (unsigned long long)N, (unsigned long long)M,
                                        (unsigned long long)dof};
    const int nd = dof > 1 ? 4 : 3;
    long long space = -1;
    const long long set = createDataset(name, nd, dims, space, H5T_NATIVE_DOUBLE);
    ok = set >= 0;
    std::vector<PetscScalar> box;
    // Every rank's box is received even after a failure, so no rank is left sending.
    for (int r = 0; r < size_; ++r) {
      PetscInt b[6];
      const PetscScalar *data = a;
      if (r != 0) {
        sys::petscCheck(MPI_Recv(b, 6, MPIU_INT, r, 0, comm_, MPI_STATUS_IGNORE), "MPI_Recv");
        box.resize((size_t)(b[3] * b[4] * b[5] * dof));
        sys::petscCheck(MPI_Recv(box.data(), (int)box.size(), MPI_DOUBLE, r, 1, comm_, MPI_STATUS_IGNORE), "MPI_Recv");
        data = box.data();
      } else
        std::copy(c, c + 6, b);
      const unsigned long long start[4] = {(unsigned long long)b[2], (unsigned long long)b[1],
                                           (unsigned long long)b[0], 0},
                               count[4] = {(unsigned long long)b[5], (unsigned long long)b[4],
                                           (unsigned long long)b[3], (unsigned long long)dof};
      if (!ok || !count[0] || !count[1] || !count[2]) continue;
      ok = writeSlab(set, space, nd, start, count, data, H5T_NATIVE_DOUBLE);
    }
    ok = closeDataset(set, space) && ok;
  }
  sys::petscCheck(VecRestoreArrayRead(v, &a), "VecRestoreArrayRead");
  agree(ok, "dataset " + name);
}

void RankZeroH5::rows(const std::string &name, const double *data, long long rows, int columns) {
  rowsOf(name, data, rows, columns, sizeof(double), MPI_DOUBLE, H5T_NATIVE_DOUBLE);
}

void RankZeroH5::rows(const std::string &name, const long long *data, long long rows, int columns) {
  rowsOf(name, data, rows, columns, sizeof(long long), MPI_LONG_LONG, H5T_NATIVE_LLONG);
}

void RankZeroH5::rowsOf(const std::string &name, const void *data, long long rows, int columns, size_t bytes,
                        MPI_Datatype mpi, long long type) {
  std::vector<long long> counts(rank_ == 0 ? size_ : 0);
  sys::petscCheck(MPI_Gather(&rows, 1, MPI_LONG_LONG, counts.data(), 1, MPI_LONG_LONG, 0, comm_), "MPI_Gather");
  long long total = 0;
  for (long long n : counts) total += n;
  sys::petscCheck(MPI_Bcast(&total, 1, MPI_LONG_LONG, 0, comm_), "MPI_Bcast");
  const char *mine = static_cast<const char *>(data);
  bool ok = true;
  if (rank_ != 0) {
    const long long piece = kPieceRows * columns;
    for (long long at = 0, words = rows * columns; at < words; at += piece)
      sys::petscCheck(MPI_Send(mine + at * bytes, (int)std::min(piece, words - at), mpi, 0, 2, comm_), "MPI_Send");
  } else {
    errno = 0;
    const unsigned long long dims[2] = {(unsigned long long)total, (unsigned long long)columns};
    const int nd = columns > 1 ? 2 : 1;
    long long space = -1;
    const long long set = createDataset(name, nd, dims, space, type);
    ok = set >= 0;
    std::vector<char> buffer;
    const long long piece = kPieceRows * columns; // whole rows
    long long row0 = 0; // first row of the rank being written
    for (int r = 0; r < size_; ++r) {
      const long long words = counts[r] * columns;
      for (long long at = 0; at < words; at += piece) {
        const long long n = std::min(piece, words - at);
        const char *src = mine + at * bytes;
        if (r != 0) {
          buffer.resize((size_t)n * bytes);
          sys::petscCheck(MPI_Recv(buffer.data(), (int)n, mpi, r, 2, comm_, MPI_STATUS_IGNORE), "MPI_Recv");
          src = buffer.data();
        }
        if (!ok) continue;
        const unsigned long long start[2] = {(unsigned long long)(row0 + at / columns), 0},
                                 count[2] = {(unsigned long long)(n / columns), (unsigned long long)columns};
        ok = writeSlab(set, space, nd, start, count, src, type);
      }
      row0 += counts[r];
    }
    ok = closeDataset(set, space) && ok; // with no rows anywhere: an empty dataset
  }
  agree(ok, "dataset " + name);
}

void RankZeroH5::remove(const std::string &name) {
  bool ok = true;
  if (rank_ == 0 && H5Lexists((hid_t)file_, name.c_str(), H5P_DEFAULT) > 0) {
    errno = 0;
    ok = note(H5Ldelete((hid_t)file_, name.c_str(), H5P_DEFAULT) >= 0);
  }
  agree(ok, "removing " + name);
}

void RankZeroH5::close() {
  bool ok = true;
  if (rank_ == 0) {
    errno = 0;
    ok = note(H5Fclose((hid_t)file_) >= 0);
    file_ = -1;
  }
  agree(ok, "closing it");
}

} // namespace io
