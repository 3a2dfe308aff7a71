#include "couple/Footprint.h"
#include "couple/SphereBox.h"
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace couple {

VoidFractionMethod parseVoidFractionMethod(const std::string &s) {
  if (s == "exact") return VoidFractionMethod::Exact;
  if (s == "centre") return VoidFractionMethod::Centre;
  if (s == "divided") return VoidFractionMethod::Divided;
  throw std::invalid_argument("-couple_voidfraction: '" + s + "' is not a method (exact, centre, divided)");
}

const char *voidFractionMethodName(VoidFractionMethod m) {
  switch (m) {
  case VoidFractionMethod::Exact: return "exact";
  case VoidFractionMethod::Centre: return "centre";
  case VoidFractionMethod::Divided: return "divided";
  }
  return "?";
}

FootprintBuilder::FootprintBuilder(const mesh::Grid &grid, VoidFractionMethod method) : grid_(grid), method_(method) {
  if (method_ == VoidFractionMethod::Divided) {
    // 2 radial shells x 4 polar bands x 8 sectors of equal volume; each point at
    // the shell's median radius, the band's mid cos(theta), the sector's mid angle.
    const int nr = 2, nt = 4, np = 8;
    const double pi = 3.14159265358979323846;
    for (int a = 0; a < nr; ++a) {
      const double rr = std::cbrt((a + 0.5) / nr);
      for (int b = 0; b < nt; ++b) {
        const double ct = -1 + (2.0 * b + 1) / nt, st = std::sqrt(1 - ct * ct);
        for (int c = 0; c < np; ++c) {
          const double ph = 2 * pi * (c + 0.5 + 0.5 * b) / np; // stagger bands
          divided_.push_back({rr * st * std::cos(ph), rr * st * std::sin(ph), rr * ct});
        }
      }
    }
  }
}

PetscInt FootprintBuilder::fold(int d, PetscInt i) const {
  if (grid_.periodic(d)) return i;
  const PetscInt n = grid_.cells()[d];
  return i < 0 ? 0 : (i >= n ? n - 1 : i);
}

PetscInt FootprintBuilder::cellOf(int d, double x) const { return (PetscInt)std::floor(x / grid_.h(d)); }

void FootprintBuilder::checkRadius(MPI_Comm comm, const double *rad, int n) const {
  if (method_ == VoidFractionMethod::Centre) return;
  double rl = 0, r = 0;
  for (int p = 0; p < n; ++p) rl = std::max(rl, rad[p]);
  MPI_Allreduce(&rl, &r, 1, MPI_DOUBLE, MPI_MAX, comm);
  static const char *opt[3] = {"-da_grid_x", "-da_grid_y", "-da_grid_z"};
  for (int d = 0; d < 3; ++d)
    if (r > grid_.h(d)) {
      std::ostringstream s;
      s << "void fraction '" << voidFractionMethodName(method_) << "': particle radius " << r << " m exceeds the cell size "
        << grid_.h(d) << " m along " << "xyz"[d] << " (a particle may reach only one ghost cell); use " << opt[d]
        << " <= " << (long)std::floor(grid_.spec().length[d] / r) << " or -couple_voidfraction centre";
      throw std::invalid_argument(s.str());
    }
}

void FootprintBuilder::build(const double *x, const double *r, int n, Footprints &out) const {
  out.offset.assign(1, 0);
  out.cells.clear();
  out.volume.resize(n);
  for (int p = 0; p < n; ++p) {
    const double *c = x + 3 * p;
    const double vp = sphereVolume(r[p]);
    out.volume[p] = vp;
    switch (method_) {
    case VoidFractionMethod::Centre:
      out.cells.push_back({fold(0, cellOf(0, c[0])), fold(1, cellOf(1, c[1])), fold(2, cellOf(2, c[2])), 1.0});
      break;
    case VoidFractionMethod::Divided: {
      const double w = 1.0 / divided_.size();
      for (const auto &u : divided_)
        out.cells.push_back({fold(0, cellOf(0, c[0] + r[p] * u[0])), fold(1, cellOf(1, c[1] + r[p] * u[1])),
                             fold(2, cellOf(2, c[2] + r[p] * u[2])), w});
      break;
    }
    case VoidFractionMethod::Exact: {
      PetscInt lo[3], hi[3];
      for (int d = 0; d < 3; ++d) {
        lo[d] = cellOf(d, c[d] - r[p]);
        hi[d] = cellOf(d, c[d] + r[p]);
      }
      for (PetscInt k = lo[2]; k <= hi[2]; ++k)
        for (PetscInt j = lo[1]; j <= hi[1]; ++j)
          for (PetscInt i = lo[0]; i <= hi[0]; ++i) {
            const double blo[3] = {i * grid_.h(0), j * grid_.h(1), k * grid_.h(2)};
            const double bhi[3] = {(i + 1) * grid_.h(0), (j + 1) * grid_.h(1), (k + 1) * grid_.h(2)};
            const double v = sphereBoxVolume(c, r[p], blo, bhi);
            if (v > 0) out.cells.push_back({fold(0, i), fold(1, j), fold(2, k), v / vp});
          }
      break;
    }
    }
    out.offset.push_back((int)out.cells.size());
  }
}

} // namespace couple
