#include "couple/SphereBox.h"
#include <algorithm>
#include <array>
#include <cmath>

namespace couple {
namespace {

constexpr int kGauss = 16;

// Gauss-Legendre nodes/weights on [-1,1] by Newton on P_n (computed once).
struct Gauss {
  std::array<double, kGauss> x, w;
  Gauss() {
    const int n = kGauss;
    for (int i = 0; i < n; ++i) {
      double t = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = t;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (t * p1 - p0) / (t * t - 1);
        const double dt = p1 / dp;
        t -= dt;
        if (std::fabs(dt) < 1e-16) break;
      }
      x[i] = t;
      w[i] = 2 / ((1 - t * t) * dp * dp);
    }
  }
};
const Gauss &gauss() {
  static const Gauss g;
  return g;
}

// Area of the disk inside {y >= b}.
double halfArea(double rho, double b) {
  if (b >= rho) return 0;
  if (b <= -rho) return M_PI * rho * rho;
  return rho * rho * std::acos(b / rho) - b * std::sqrt(rho * rho - b * b);
}

// Area of the disk inside {y >= b, z >= c}; negative offsets reduce to
// non-negative ones by mirroring, so only one closed form is needed.
double quadrantArea(double rho, double b, double c) {
  if (b < 0) return halfArea(rho, c) - quadrantArea(rho, -b, c);
  if (c < 0) return halfArea(rho, b) - quadrantArea(rho, b, -c);
  if (b * b + c * c >= rho * rho) return 0;
  const double ym = std::sqrt(rho * rho - c * c);
  auto F = [rho](double y) { // antiderivative of sqrt(rho^2 - y^2)
    const double s = std::clamp(y / rho, -1.0, 1.0);
    return 0.5 * (y * std::sqrt(std::max(0.0, rho * rho - y * y)) + rho * rho * std::asin(s));
  };
  return F(ym) - F(b) - c * (ym - b);
}

} // namespace

double diskRectangleArea(double rho, double y0, double y1, double z0, double z1) {
  if (rho <= 0 || y1 <= y0 || z1 <= z0) return 0;
  if (y0 <= -rho && y1 >= rho && z0 <= -rho && z1 >= rho) return M_PI * rho * rho;
  const double a = quadrantArea(rho, y0, z0) - quadrantArea(rho, y1, z0) - quadrantArea(rho, y0, z1) +
                   quadrantArea(rho, y1, z1);
  return std::max(0.0, a);
}

double sphereBoxVolume(const double c[3], double r, const double lo[3], const double hi[3]) {
  double a[3], b[3];
  for (int d = 0; d < 3; ++d) {
    a[d] = std::max(lo[d] - c[d], -r);
    b[d] = std::min(hi[d] - c[d], r);
    if (a[d] >= b[d]) return 0;
  }
  if (a[0] == -r && b[0] == r && a[1] == -r && b[1] == r && a[2] == -r && b[2] == r) return sphereVolume(r);
  const double y0 = lo[1] - c[1], y1 = hi[1] - c[1], z0 = lo[2] - c[2], z1 = hi[2] - c[2];
  auto area = [&](double x) { return diskRectangleArea(std::sqrt(std::max(0.0, r * r - x * x)), y0, y1, z0, z1); };

  // Break points: slice radius equal to a face offset or an edge distance.
  std::array<double, 32> br;
  int nb = 0;
  br[nb++] = a[0];
  br[nb++] = b[0];
  auto addRadius = [&](double d2) {
    if (d2 >= r * r) return;
    const double x = std::sqrt(r * r - d2);
    if (x > a[0] && x < b[0]) br[nb++] = x;
    if (-x > a[0] && -x < b[0]) br[nb++] = -x;
  };
  const double ys[2] = {y0, y1}, zs[2] = {z0, z1};
  for (double y : ys) addRadius(y * y);
  for (double z : zs) addRadius(z * z);
  for (double y : ys)
    for (double z : zs) addRadius(y * y + z * z);
  std::sort(br.begin(), br.begin() + nb);

  const Gauss &g = gauss();
  // Piece tolerance 1e-13 r^3 (2.4e-14 of the sphere): Gauss on a smooth piece is far more
  // accurate than the one-vs-two-halves estimate, and a tighter bound (1e-15 r^3, below
  // round-off) only bisected round-off noise to the depth cap: 13 x the time on
  // input/bending.opts (drag stage 1.33 -> 0.10 s) with the same tip to 12 digits.
  const double tol = 1e-13 * r * r * r;
  // Gauss-Legendre of area(m + h sin t) h cos t over [t0, t1].
  auto rule = [&](double m, double h, double t0, double t1) {
    const double tm = 0.5 * (t0 + t1), th = 0.5 * (t1 - t0);
    double s = 0;
    for (int i = 0; i < kGauss; ++i) {
      const double t = tm + th * g.x[i];
      s += g.w[i] * area(m + h * std::sin(t)) * h * std::cos(t);
    }
    return s * th;
  };
  // Bisect until a piece agrees with its two halves.
  auto adapt = [&](auto &self, double m, double h, double t0, double t1, double whole, int depth) -> double {
    const double tm = 0.5 * (t0 + t1);
    const double left = rule(m, h, t0, tm), right = rule(m, h, tm, t1);
    if (depth >= 12 || std::fabs(left + right - whole) <= tol) return left + right;
    return self(self, m, h, t0, tm, left, depth + 1) + self(self, m, h, tm, t1, right, depth + 1);
  };
  double v = 0;
  for (int p = 0; p + 1 < nb; ++p) {
    const double xa = br[p], xb = br[p + 1];
    if (xb - xa <= 0) continue;
    const double m = 0.5 * (xa + xb), h = 0.5 * (xb - xa);
    const double t0 = -0.5 * M_PI, t1 = 0.5 * M_PI;
    v += adapt(adapt, m, h, t0, t1, rule(m, h, t0, t1), 0);
  }
  return v;
}

} // namespace couple
