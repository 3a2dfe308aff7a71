#include "io/FieldFile.h"
#include "io/TextFile.h"
#include "sys/PetscError.h"

namespace io {

std::vector<XdmfArray> writeFieldSets(RankZeroH5 &f, const std::string &group, const std::vector<FieldSet> &fields) {
  std::vector<XdmfArray> a;
  for (const auto &fs : fields) {
    PetscInt dof;
    sys::petscCheck(DMDAGetInfo(fs.dm, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &dof, nullptr,
                                nullptr, nullptr, nullptr, nullptr),
                    "DMDAGetInfo");
    f.dmda(group + "/" + fs.name, fs.dm, fs.v);
    a.push_back({fs.name, (int)dof});
  }
  return a;
}

void writeFields(MPI_Comm comm, const std::string &dir, const std::string &stem, const std::vector<FieldSet> &fields,
                 const double L[3], const int N[3]) {
  std::vector<XdmfArray> a;
  {
    RankZeroH5 f(comm, dir + "/" + stem + ".h5");
    a = writeFieldSets(f, "", fields);
    f.close();
  }
  writeTextFile(comm, dir + "/" + stem + ".xmf", xdmfFile(xdmfCellGrid(stem + ".h5", "", L, N, a)));
}

} // namespace io
