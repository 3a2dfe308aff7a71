#pragma once
// Per-particle data in HDF5, one dataset per column ([N] or [N][width], the ranks'
// rows in rank order), with an XDMF index (Polyvertex) for ParaView.
#include "io/RankZeroH5.h"
#include "io/Xdmf.h"
#include <string>
#include <vector>

namespace io {

// n x width doubles of this rank's particles; null data writes zeros.
struct Column {
  std::string name;
  int width = 1;
  const double *data = nullptr;
};

// Collective: each column as dataset group/name of f, n rows from this rank; returns
// the columns other than "position" as XDMF attributes.
std::vector<XdmfArray> writeColumns(RankZeroH5 &f, const std::string &group, long long n,
                                    const std::vector<Column> &columns);
// Collective: DIR/<stem>.h5 and DIR/<stem>.xmf; the columns must hold "position" (3).
// A failed write throws io::IoError on every rank.
void writeParticleFile(MPI_Comm comm, const std::string &dir, const std::string &stem, long long n,
                       const std::vector<Column> &columns);

} // namespace io
