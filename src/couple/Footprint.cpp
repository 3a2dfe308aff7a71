#include "couple/Footprint.h"
#include "couple/SphereBox.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace couple {

VoidFractionMethod parseVoidFractionMethod(const std::string &s) {
  if (s == "kernel") return VoidFractionMethod::Kernel;
  if (s == "exact") return VoidFractionMethod::Exact;
  if (s == "centre") return VoidFractionMethod::Centre;
  if (s == "divided") return VoidFractionMethod::Divided;
  throw std::invalid_argument("-couple_voidfraction: '" + s + "' is not a method (kernel, exact, centre, divided)");
}

const char *voidFractionMethodName(VoidFractionMethod m) {
  switch (m) {
  case VoidFractionMethod::Kernel: return "kernel";
  case VoidFractionMethod::Exact: return "exact";
  case VoidFractionMethod::Centre: return "centre";
  case VoidFractionMethod::Divided: return "divided";
  }
  return "?";
}

FootprintBuilder::FootprintBuilder(const mesh::Grid &grid, VoidFractionMethod method, const Kernel &kernel)
    : grid_(grid), method_(method), kernel_(kernel) {
  if (method_ == VoidFractionMethod::Kernel)
    for (int d = 0; d < 3; ++d) {
      if (!(kernel_.halfWidth[d] > 0)) throw std::invalid_argument("the void-fraction kernel needs positive half-widths");
      std::sort(kernel_.planes[d].begin(), kernel_.planes[d].end());
    }
  if (method_ == VoidFractionMethod::Divided) {
    // 2 radial shells x 4 polar bands x 8 sectors of equal volume; each point at
    // the shell's median radius, the band's mid cos(theta), the sector's mid angle.
    const int nr = 2, nt = 4, np = 8;
    for (int a = 0; a < nr; ++a) {
      const double rr = std::cbrt((a + 0.5) / nr);
      for (int b = 0; b < nt; ++b) {
        const double ct = -1 + (2.0 * b + 1) / nt, st = std::sqrt(1 - ct * ct);
        for (int c = 0; c < np; ++c) {
          const double ph = 2 * M_PI * (c + 0.5 + 0.5 * b) / np; // stagger bands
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

int FootprintBuilder::reach(int d) const {
  if (method_ == VoidFractionMethod::Centre) return 0;
  if (method_ != VoidFractionMethod::Kernel) return 1;
  return std::max(1, (int)std::ceil(kernel_.halfWidth[d] / grid_.h(d) * (1 - 1e-12)));
}

int FootprintBuilder::reach() const { return std::max({reach(0), reach(1), reach(2)}); }

int FootprintBuilder::checkedReach() const {
  const int r = reach();
  if (r <= 1) return r;
  int far = 0; // the direction that needs the widest layer
  for (int d = 1; d < 3; ++d)
    if (reach(d) > reach(far)) far = d;
  const mesh::Decomposition &dec = grid_.decomposition();
  static const char *opt[3] = {"-da_grid_x", "-da_grid_y", "-da_grid_z"};
  for (int d = 0; d < 3; ++d) {
    const auto &cuts = dec.cuts(d);
    int fewest = grid_.cells()[d];
    for (size_t p = 0; p + 1 < cuts.size(); ++p)
      fewest = std::min(fewest, (int)std::lround((cuts[p + 1] - cuts[p]) / grid_.h(d)));
    if (fewest >= r) continue;
    std::ostringstream s;
    // The finest grid along `far` whose reach every rank can hold.
    const long most = (long)std::floor(grid_.spec().length[far] * fewest / kernel_.halfWidth[far] * (1 + 1e-12));
    s << "the coupling filter (-couple_voidfraction kernel, a hat " << 2 * kernel_.halfWidth[far] << " m wide along "
      << "xyz"[far] << ", -couple_filter_width) reaches " << r << " cells on " << opt[far] << " " << grid_.cells()[far]
      << ", and every rank must own that many along each direction, but one owns " << fewest << " along "
      << "xyz"[d] << " (" << opt[d] << " " << grid_.cells()[d] << "): use -couple_filter_width <= "
      << 2 * fewest * grid_.h(far) << " m, ";
    if (most >= 1) s << opt[far] << " <= " << most << ", ";
    s << "more cells or fewer ranks along " << "xyz"[d] << ", or -couple_voidfraction exact";
    throw std::invalid_argument(s.str());
  }
  return r;
}

namespace {
// Integral of the unit hat of half-width w from -infinity to s.
double hatIntegral(double s, double w) {
  if (s <= -w) return 0;
  if (s >= w) return 1;
  const double t = (w - std::fabs(s)) / w;
  return s < 0 ? 0.5 * t * t : 1 - 0.5 * t * t;
}
} // namespace

void FootprintBuilder::hat(int d, double c, std::vector<std::pair<PetscInt, double>> &out) const {
  out.clear();
  const double w = kernel_.halfWidth[d], h = grid_.h(d), L = grid_.spec().length[d];
  // The mirror planes around c: the non-periodic sides and the kernel's own planes.
  double lo = -1e300, hi = 1e300;
  if (!grid_.periodic(d)) lo = 0, hi = L;
  for (double p : kernel_.planes[d]) {
    if (p <= c) lo = std::max(lo, p);
    else hi = std::min(hi, p);
  }
  const PetscInt first = (PetscInt)std::floor(std::max(c - w, lo) / h), last = (PetscInt)std::floor(std::min(c + w, hi) / h);
  double sum = 0;
  for (PetscInt i = first; i <= last; ++i) {
    const double A = std::max(i * h, lo), B = std::min((i + 1) * h, hi);
    if (B <= A) continue;
    double v = hatIntegral(B - c, w) - hatIntegral(A - c, w);
    if (lo > -1e299) v += hatIntegral(2 * lo - A - c, w) - hatIntegral(2 * lo - B - c, w); // image below lo
    if (hi < 1e299) v += hatIntegral(2 * hi - A - c, w) - hatIntegral(2 * hi - B - c, w);  // image above hi
    if (v > 0) {
      out.push_back({i, v});
      sum += v;
    }
  }
  // A kernel wider than its segment would reach past the far plane's image: the weights
  // are those inside, rescaled, so the particle's solid is all there.
  for (auto &e : out) e.second /= sum;
}

void FootprintBuilder::checkRadius(MPI_Comm comm, const double *rad, int n) const {
  if (method_ == VoidFractionMethod::Centre || method_ == VoidFractionMethod::Kernel) return;
  double rl = 0, r = 0;
  for (int p = 0; p < n; ++p) rl = std::max(rl, rad[p]);
  sys::petscCheck(MPI_Allreduce(&rl, &r, 1, MPI_DOUBLE, MPI_MAX, comm), "MPI_Allreduce");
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

void FootprintBuilder::build(const double *x, const double *r, const double *vol, int n, Footprints &out) const {
  out.offset.assign(1, 0);
  out.cells.clear();
  out.volume.resize(n);
  std::vector<std::pair<PetscInt, double>> wx, wy, wz; // the kernel's 1D weights
  for (int p = 0; p < n; ++p) {
    const double *c = x + 3 * p;
    const double vp = sphereVolume(r[p]);
    out.volume[p] = vol ? vol[p] : vp;
    switch (method_) {
    case VoidFractionMethod::Kernel: {
      hat(0, c[0], wx);
      hat(1, c[1], wy);
      hat(2, c[2], wz);
      for (const auto &z : wz)
        for (const auto &y : wy)
          for (const auto &x : wx) out.cells.push_back({x.first, y.first, z.first, x.second * y.second * z.second});
      break;
    }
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
