#include "io/ParticleFile.h"
#include "io/TextFile.h"
#include "sys/PetscError.h"
#include <stdexcept>

namespace io {

std::vector<XdmfArray> writeColumns(RankZeroH5 &f, const std::string &group, long long n,
                                    const std::vector<Column> &columns) {
  std::vector<XdmfArray> a;
  std::vector<double> zeros;
  for (const auto &c : columns) {
    const double *data = c.data;
    if (!data) {
      zeros.assign((size_t)n * c.width, 0.0);
      data = zeros.data();
    }
    f.rows(group + "/" + c.name, data, n, c.width);
    if (c.name != "position") a.push_back({c.name, c.width});
  }
  return a;
}

void writeParticleFile(MPI_Comm comm, const std::string &dir, const std::string &stem, long long n,
                       const std::vector<Column> &columns) {
  bool hasPosition = false;
  for (const auto &c : columns) hasPosition = hasPosition || (c.name == "position" && c.width == 3);
  if (!hasPosition) throw std::logic_error("writeParticleFile: no position column");
  long long total = 0;
  sys::petscCheck(MPI_Allreduce(&n, &total, 1, MPI_LONG_LONG, MPI_SUM, comm), "MPI_Allreduce");
  std::vector<XdmfArray> a;
  {
    RankZeroH5 f(comm, dir + "/" + stem + ".h5");
    a = writeColumns(f, "", n, columns);
    f.close();
  }
  writeTextFile(comm, dir + "/" + stem + ".xmf", xdmfFile(xdmfPointGrid(stem + ".h5", "", total, a)));
}

} // namespace io
