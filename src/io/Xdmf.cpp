#include "io/Xdmf.h"
#include <cstdio>

namespace io {
namespace {

std::string path(const std::string &h5, const std::string &group, const std::string &name) {
  return h5 + ":" + group + "/" + name;
}
std::string dataItem(const std::string &dims, const std::string &where, const char *type = "Float") {
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"8\" Format=\"HDF\">" + where +
         "</DataItem>";
}
std::string timeTag(double time) {
  if (std::isnan(time)) return "";
  char b[64];
  std::snprintf(b, sizeof b, "   <Time Value=\"%.17g\"/>\n", time);
  return b;
}
std::string attributes(const std::string &h5, const std::string &group, const std::string &rows,
                       const std::vector<XdmfArray> &a, const char *center) {
  std::string s;
  for (const auto &x : a)
    s += "   <Attribute Name=\"" + x.name + "\" AttributeType=\"" + (x.width == 3 ? "Vector" : "Scalar") +
         "\" Center=\"" + center + "\">\n    " +
         dataItem(rows + (x.width > 1 ? " " + std::to_string(x.width) : ""), path(h5, group, x.name)) +
         "\n   </Attribute>\n";
  return s;
}
std::string grid(const std::string &name, double time, const std::string &body) {
  return "  <Grid Name=\"" + name + "\" GridType=\"Uniform\">\n" + timeTag(time) + body + "  </Grid>\n";
}

} // namespace

std::string xdmfPointGrid(const std::string &h5, const std::string &group, long long n,
                          const std::vector<XdmfArray> &a, double time) {
  const std::string N = std::to_string(n);
  return grid("particles", time,
              "   <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + N + "\"/>\n" +
                  "   <Geometry GeometryType=\"XYZ\">\n    " + dataItem(N + " 3", path(h5, group, "position")) +
                  "\n   </Geometry>\n" + attributes(h5, group, N, a, "Node"));
}

std::string xdmfCellGrid(const std::string &h5, const std::string &group, const double L[3], const int N[3],
                         const std::vector<XdmfArray> &a, double time) {
  char b[512];
  std::snprintf(b, sizeof b,
                "   <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"%d %d %d\"/>\n"
                "   <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
                "    <DataItem Dimensions=\"3\" Format=\"XML\">0 0 0</DataItem>\n"
                "    <DataItem Dimensions=\"3\" Format=\"XML\">%.12g %.12g %.12g</DataItem>\n   </Geometry>\n",
                N[2] + 1, N[1] + 1, N[0] + 1, L[2] / N[2], L[1] / N[1], L[0] / N[0]);
  const std::string cells = std::to_string(N[2]) + " " + std::to_string(N[1]) + " " + std::to_string(N[0]);
  return grid("fluid", time, b + attributes(h5, group, cells, a, "Cell"));
}

std::string xdmfPolylineGrid(const std::string &h5, const std::string &group, long long nodes, long long lines,
                             const std::vector<XdmfArray> &a, double time) {
  const std::string M = std::to_string(lines), N = std::to_string(nodes);
  return grid("bonds", time,
              "   <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"" + M + "\">\n    " +
                  dataItem(M + " 2", path(h5, group, "connectivity"), "Int") + "\n   </Topology>\n" +
                  "   <Geometry GeometryType=\"XYZ\">\n    " + dataItem(N + " 3", path(h5, group, "position")) +
                  "\n   </Geometry>\n" + attributes(h5, group, M, a, "Cell"));
}

std::string xdmfFile(const std::string &grid) {
  return "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n" + grid + " </Domain>\n</Xdmf>\n";
}

std::string xdmfTemporalFile(const std::string &name, const std::vector<std::string> &grids) {
  std::string s = "  <Grid Name=\"" + name + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto &g : grids) s += g;
  return xdmfFile(s + "  </Grid>\n");
}

} // namespace io
