#pragma once
// Cell fields of one DMDA grid in HDF5 (the layout of PETSc's DMDA viewer, so VecLoad
// reads them back) with an XDMF index for ParaView.
#include "io/RankZeroH5.h"
#include "io/Xdmf.h"
#include <petscdmda.h>
#include <string>
#include <vector>

namespace io {

struct FieldSet {
  std::string name;
  DM dm;
  Vec v; // dof 1 (scalar) or 3 (vector)
};

// Collective: each field as dataset group/name of f; returns them as XDMF attributes.
std::vector<XdmfArray> writeFieldSets(RankZeroH5 &f, const std::string &group, const std::vector<FieldSet> &fields);
// Collective: DIR/<stem>.h5 with DIR/<stem>.xmf. A failed write throws io::IoError on
// every rank, naming the file and the reason.
void writeFields(MPI_Comm comm, const std::string &dir, const std::string &stem, const std::vector<FieldSet> &fields,
                 const double length[3], const int cells[3]);

} // namespace io
