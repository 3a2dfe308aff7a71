#pragma once
// One HDF5 file written by rank 0 with HDF5's serial driver, the other ranks sending
// their part: every call is collective and ends with rank 0's status shared, so a
// failed write (a full disk, a quota) throws IoError on every rank at the same call
// instead of leaving the others waiting in MPI-IO. The datasets are laid out as
// PETSc's HDF5 viewer lays them out (VecLoad reads them back):
//   a DMDA vector      [z][y][x], with a last dimension dof when dof > 1
//   per-rank rows      [N] or [N][columns], the ranks' rows in rank order
// Attributes are scalars (double, int) or fixed-length strings, as
// PetscViewerHDF5WriteAttribute writes them.
#include "sys/Hdf5ErrorsOff.h"
#include <petscdm.h>
#include <petscvec.h>
#include <optional>
#include <stdexcept>
#include <string>

namespace io {

// An output file could not be written: the message names the file and the system's error.
class IoError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// The system's reason for the last failed call ("No space left on device"), from errno
// or, failing that, the innermost message on HDF5's error stack.
std::string lastSystemError();

class RankZeroH5 {
public:
  enum class Mode { Create, Append };
  // Collective: rank 0 creates (truncates) `path`, or with Append opens it for
  // writing (creating it if it does not exist).
  RankZeroH5(MPI_Comm comm, const std::string &path, Mode mode = Mode::Create);
  // Closes the file if close() was not reached (after an error); never throws.
  ~RankZeroH5();
  RankZeroH5(const RankZeroH5 &) = delete;
  RankZeroH5 &operator=(const RankZeroH5 &) = delete;

  // Collective. A group (and its parents) for the datasets named below it.
  void group(const std::string &name);
  // Collective; the value is rank 0's. Attributes of the object `parent` ("/" for the file).
  void attribute(const std::string &parent, const std::string &name, double value);
  void attribute(const std::string &parent, const std::string &name, int value);
  void attribute(const std::string &parent, const std::string &name, const std::string &value);
  // Collective. The DMDA global vector v as dataset `name` (a path such as /fluid/state).
  void dmda(const std::string &name, DM dm, Vec v);
  // Collective. Each rank's `rows` rows of `columns` doubles, concatenated in rank
  // order; `columns` == 1 gives a one-dimensional dataset (of no rows when all are empty).
  void rows(const std::string &name, const double *data, long long rows, int columns);
  // Collective. The same with 64-bit integers (connectivity, ids).
  void rows(const std::string &name, const long long *data, long long rows, int columns);
  // Collective. Removes the link `name` (a group or dataset) if it exists.
  void remove(const std::string &name);
  // Rank 0's file handle (hid_t; -1 elsewhere), for reading what the file holds.
  long long handle() const { return file_; }
  // Collective. Closes the file (HDF5 flushes here: a full disk often shows only now).
  void close();
  const std::string &path() const { return path_; }
  MPI_Comm comm() const { return comm_; }

private:
  // Collective: rank 0's ok shared; throws IoError naming the file and `what` if false.
  void agree(bool ok, const std::string &what);
  // Rank 0's dataset pieces (hid_t as long long, so the header needs no hdf5.h): a
  // dataset of doubles with its file space, one hyperslab of it written, and both closed.
  long long createDataset(const std::string &name, int rank, const unsigned long long *dims, long long &space,
                          long long type);
  bool writeSlab(long long set, long long space, int rank, const unsigned long long *start,
                 const unsigned long long *count, const void *data, long long type);
  // rows() for either element type: MPI and HDF5 types given as handles.
  void rowsOf(const std::string &name, const void *data, long long rows, int columns, size_t bytes, MPI_Datatype mpi,
              long long type);
  bool closeDataset(long long set, long long space);
  // Closes the file and gives HDF5 its error printing back (rank 0); idempotent.
  void release();
  // Keeps the system's reason for the first failure (rank 0); returns ok.
  bool note(bool ok);
  std::string why_;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::string path_;
  long long file_ = -1; // hid_t on rank 0
  // HDF5's automatic error printing, off while this file is open on rank 0.
  std::optional<sys::Hdf5ErrorsOff> errorsOff_;
};

} // namespace io
