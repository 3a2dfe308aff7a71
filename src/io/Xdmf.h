#pragma once
// XDMF 3 text for the HDF5 files fibreperm writes, as ParaView's XDMF reader opens
// them: one uniform grid per file, or a temporal collection of grids (one per step,
// each with its <Time>) that ParaView plays as an animation.
#include <cmath>
#include <string>
#include <vector>

namespace io {

// A dataset `group/name` shown as an attribute: width 1 a scalar, 3 a vector.
struct XdmfArray {
  std::string name;
  int width = 1;
};

// Points at `group/position` (n x 3) with node attributes.
std::string xdmfPointGrid(const std::string &h5, const std::string &group, long long n,
                          const std::vector<XdmfArray> &attributes, double time = NAN);
// The cells of a box L[0] x L[1] x L[2] on N cells ([z][y][x] datasets), cell attributes.
std::string xdmfCellGrid(const std::string &h5, const std::string &group, const double L[3], const int N[3],
                         const std::vector<XdmfArray> &attributes, double time = NAN);
// Line segments: `group/position` (nodes x 3) and `group/connectivity` (lines x 2
// node indices), with one value per segment for each attribute.
std::string xdmfPolylineGrid(const std::string &h5, const std::string &group, long long nodes, long long lines,
                             const std::vector<XdmfArray> &attributes, double time = NAN);
// A whole file around one grid, or around the grids of a temporal collection.
std::string xdmfFile(const std::string &grid);
std::string xdmfTemporalFile(const std::string &name, const std::vector<std::string> &grids);

} // namespace io
