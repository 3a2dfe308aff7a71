#include "app/ParticleOutput.h"
#include "dem/Bond.h"
#include <cmath>

namespace app {
namespace {

// The nearest image of a separation in the grid's periodic directions.
dem::V3 nearest(dem::V3 d, const mesh::Grid &grid) {
  for (int k = 0; k < 3; ++k)
    if (grid.periodic(k)) d[k] -= grid.spec().length[k] * std::round(d[k] / grid.spec().length[k]);
  return d;
}
const double *first(const std::vector<dem::V3> &v) { return v.empty() ? nullptr : &v[0].x; }

} // namespace

void addFluidForceColumns(const couple::ParticleForces &f, const couple::FluidForceParams &p,
                          std::vector<io::Column> &c) {
  auto add = [&](bool on, const char *name, const std::vector<double> &v) {
    if (on) c.push_back({name, 3, v.empty() ? nullptr : v.data()});
  };
  add(p.drag, "force_drag", f.drag);
  add(p.pressureGradient, "force_pressure_gradient", f.pressureGradient);
  add(p.buoyancy, "force_buoyancy", f.buoyancy);
  add(p.viscous, "force_viscous", f.viscous);
}

DemColumns::DemColumns(const dem::DemSystem &dem, const mesh::Grid &grid,
                       const std::function<dem::V3(int64_t)> &initial)
    : dem_(dem) {
  const dem::Particles &P = dem.particles();
  for (int i = 0; i < P.nlocal; ++i) {
    id_.push_back((double)P.gid[i]);
    fibre_.push_back((double)P.fibre[i]);
    const dem::V3 d = nearest(P.x[i] - initial(P.gid[i]), grid);
    displacement_.insert(displacement_.end(), {d.x, d.y, d.z});
  }
}

std::vector<io::Column> DemColumns::columns() const {
  const dem::Particles &P = dem_.particles();
  std::vector<io::Column> c = {{"position", 3, first(P.x)},
                               {"radius", 1, P.r.data()},
                               {"velocity", 3, first(P.v)},
                               {"id", 1, id_.data()},
                               {"fibre_id", 1, fibre_.data()},
                               {"displacement", 3, displacement_.data()}};
  const auto &cfg = dem_.config();
  const size_t n = (size_t)P.nlocal;
  if (cfg.bonds && dem_.bondForces().size() == n) c.push_back({"force_bond", 3, first(dem_.bondForces())});
  if (cfg.contacts && dem_.contactForces().size() == n)
    c.push_back({"force_contact", 3, first(dem_.contactForces())});
  return c;
}

BondLines bondLines(MPI_Comm, const dem::DemSystem &dem, const mesh::Grid &grid) {
  const dem::Particles &P = dem.particles();
  const dem::BondParams &bp = dem.config().bond;
  BondLines b;
  for (const dem::Bond &bond : dem.bonds()) {
    if (bond.ia < 0 || bond.ia >= P.nlocal || bond.ib < 0) continue; // another rank writes it
    const dem::V3 a = P.x[bond.ia], e = a + nearest(P.x[bond.ib] - a, grid);
    b.position.insert(b.position.end(), {a.x, a.y, a.z, e.x, e.y, e.z});
    double sigma = 0, tau = 0;
    if (!bond.broken) dem::bondStresses(bond, sigma, tau);
    b.broken.push_back(bond.broken ? 1.0 : 0.0);
    b.normal.push_back(sigma);
    b.shear.push_back(tau);
    b.normalRatio.push_back(sigma / bp.tensileStrength);
    b.shearRatio.push_back(tau / bp.shearStrength);
    ++b.lines;
  }
  return b;
}

std::string writeBondLines(io::RankZeroH5 &f, const std::string &h5, const std::string &group, const BondLines &b,
                           double time) {
  MPI_Comm comm = f.comm();
  long long offset = 0, total = 0;
  MPI_Exscan(&b.lines, &offset, 1, MPI_LONG_LONG, MPI_SUM, comm);
  int rank;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) offset = 0;
  MPI_Allreduce(&b.lines, &total, 1, MPI_LONG_LONG, MPI_SUM, comm);
  // Bond k of the file joins its own two points, 2k and 2k + 1.
  std::vector<long long> conn(2 * (size_t)b.lines);
  for (long long k = 0; k < 2 * b.lines; ++k) conn[k] = 2 * offset + k;
  f.rows(group + "/position", b.position.data(), 2 * b.lines, 3);
  f.rows(group + "/connectivity", conn.data(), b.lines, 2);
  const std::vector<io::Column> cells = {{"broken", 1, b.broken.data()},
                                         {"normal_stress", 1, b.normal.data()},
                                         {"shear_stress", 1, b.shear.data()},
                                         {"normal_stress_ratio", 1, b.normalRatio.data()},
                                         {"shear_stress_ratio", 1, b.shearRatio.data()}};
  const std::vector<io::XdmfArray> a = io::writeColumns(f, group, b.lines, cells);
  return io::xdmfPolylineGrid(h5, group, 2 * total, total, a, time);
}

} // namespace app
