#include "app/ParticleOutput.h"
#include "dem/Bond.h"
#include "sys/PetscError.h"
#include <cmath>
#include <unordered_map>
#include <unordered_set>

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
  // The force parts are columns only where every rank recorded them in its last step
  // (a restart's first state has none): every rank writes the same datasets.
  int mine = dem.forcePartsRecorded() ? 1 : 0, all = 0;
  sys::petscCheck(MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, dem.decomposition().comm()), "MPI_Allreduce");
  recorded_ = all != 0;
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
  if (recorded_ && cfg.bonds) c.push_back({"force_bond", 3, first(dem_.bondForces())});
  if (recorded_ && cfg.contacts) c.push_back({"force_contact", 3, first(dem_.contactForces())});
  return c;
}

namespace {

// Every rank's items, concatenated in rank order, on every rank.
template <class T> std::vector<T> allGather(MPI_Comm comm, const std::vector<T> &mine) {
  int size;
  sys::petscCheck(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  int n = (int)(mine.size() * sizeof(T));
  std::vector<int> counts(size), offsets(size, 0);
  sys::petscCheck(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm), "MPI_Allgather");
  for (int r = 1; r < size; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<T> all((size_t)(offsets[size - 1] + counts[size - 1]) / sizeof(T));
  sys::petscCheck(MPI_Allgatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, comm),
                  "MPI_Allgatherv");
  return all;
}

struct EndPoint {
  int64_t gid;
  dem::V3 x;
};

} // namespace

BondLines bondLines(const dem::DemSystem &dem, const mesh::Grid &grid) {
  const dem::Particles &P = dem.particles();
  const dem::BondParams &bp = dem.config().bond;
  BondLines b;
  auto add = [&](const dem::V3 &a, const dem::V3 &other, bool broken, double sigma, double tau) {
    const dem::V3 e = a + nearest(other - a, grid);
    b.position.insert(b.position.end(), {a.x, a.y, a.z, e.x, e.y, e.z});
    b.broken.push_back(broken ? 1.0 : 0.0);
    b.normal.push_back(sigma);
    b.shear.push_back(tau);
    b.normalRatio.push_back(sigma / bp.tensileStrength);
    b.shearRatio.push_back(tau / bp.shearStrength);
    ++b.lines;
  };
  for (const dem::Bond &bond : dem.bonds()) {
    // Intact bonds from the owner of their lower-gid end; broken ones below.
    if (bond.broken || bond.ia < 0 || bond.ia >= P.nlocal || bond.ib < 0) continue;
    double sigma = 0, tau = 0;
    dem::bondStresses(bond, sigma, tau);
    add(P.x[bond.ia], P.x[bond.ib], false, sigma, tau);
  }
  // Broken bonds leave the bond lists at the next rebuild, their events stay: every
  // rank learns the events and the positions of their ends, and rank 0 draws them.
  MPI_Comm comm = dem.decomposition().comm();
  std::vector<int64_t> mine;
  for (const auto &e : dem.brokenBonds()) mine.insert(mine.end(), {e.ga, e.gb});
  const std::vector<int64_t> pairs = allGather(comm, mine);
  if (pairs.empty()) return b;
  std::unordered_set<int64_t> ends(pairs.begin(), pairs.end());
  std::vector<EndPoint> owned;
  for (int i = 0; i < P.nlocal; ++i)
    if (ends.count(P.gid[i])) owned.push_back({P.gid[i], P.x[i]});
  std::unordered_map<int64_t, dem::V3> at;
  for (const EndPoint &e : allGather(comm, owned)) at[e.gid] = e.x;
  int rank;
  sys::petscCheck(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  for (size_t k = 0; rank == 0 && k + 1 < pairs.size(); k += 2)
    if (at.count(pairs[k]) && at.count(pairs[k + 1])) add(at[pairs[k]], at[pairs[k + 1]], true, 0, 0);
  return b;
}

std::string writeBondLines(io::RankZeroH5 &f, const std::string &h5, const std::string &group, const BondLines &b,
                           double time) {
  MPI_Comm comm = f.comm();
  long long offset = 0, total = 0;
  sys::petscCheck(MPI_Exscan(&b.lines, &offset, 1, MPI_LONG_LONG, MPI_SUM, comm), "MPI_Exscan");
  int rank;
  sys::petscCheck(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  if (rank == 0) offset = 0;
  sys::petscCheck(MPI_Allreduce(&b.lines, &total, 1, MPI_LONG_LONG, MPI_SUM, comm), "MPI_Allreduce");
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
