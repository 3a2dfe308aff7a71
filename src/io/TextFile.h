#pragma once
// Small text files (XDMF indexes, summaries) written by rank 0 of a communicator.
#include <mpi.h>
#include <string>

namespace io {

// Collective: rank 0 writes `text` to path.tmp and renames it to path, so a reader
// (or a crash) sees the old file or the new one, never half of one. A failure throws
// io::IoError on every rank, naming the file and the system's reason.
void writeTextFile(MPI_Comm comm, const std::string &path, const std::string &text);
// Collective: rank 0's reason (empty: none) for a failed write of `path`, shared;
// throws io::IoError on every rank when there is one, so no rank runs on alone.
void shareFailure(MPI_Comm comm, std::string why, const std::string &path);

} // namespace io
