#include "io/TextFile.h"
#include "io/RankZeroH5.h"
#include "sys/PetscError.h"
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace io {

void writeTextFile(MPI_Comm comm, const std::string &path, const std::string &text) {
  int rank;
  sys::petscCheck(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  std::string why;
  if (rank == 0) {
    const std::string tmp = path + ".tmp";
    errno = 0;
    FILE *f = std::fopen(tmp.c_str(), "w");
    bool ok = f && std::fputs(text.c_str(), f) >= 0 && std::fflush(f) == 0;
    if (!ok) why = std::strerror(errno ? errno : EIO);
    if (f && std::fclose(f) != 0 && ok) why = std::strerror(errno ? errno : EIO);
    if (why.empty() && std::rename(tmp.c_str(), path.c_str()) != 0) why = std::strerror(errno ? errno : EIO);
    if (!why.empty()) std::remove(tmp.c_str());
  }
  shareFailure(comm, why, path);
}

void shareFailure(MPI_Comm comm, std::string why, const std::string &path) {
  int len = (int)why.size();
  sys::petscCheck(MPI_Bcast(&len, 1, MPI_INT, 0, comm), "MPI_Bcast");
  if (!len) return;
  why.resize((size_t)len);
  sys::petscCheck(MPI_Bcast(&why[0], len, MPI_CHAR, 0, comm), "MPI_Bcast");
  throw IoError("cannot write " + path + ": " + why);
}

} // namespace io
