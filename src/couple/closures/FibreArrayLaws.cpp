#include "couple/closures/FibreArrayLaws.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace couple {
namespace fibre_array {
namespace {


// Sangani & Acrivos (1982) Table 1 (../shared/reference): drag per length F/(mu U) of a
// square array, U superficial.
const double kSaPhi[] = {0.05, 0.10, 0.20, 0.30, 0.40, 0.50, 0.60, 0.70, 0.75};
const double kSaDrag[] = {15.56, 24.83, 51.53, 102.9, 217.89, 532.55, 1763.0, 13520.0, 126300.0};
const int kSaN = 9;

// Square-array lubrication limit (Sangani & Acrivos): F/(mu U) = 9 pi/(2 sqrt 2) e^(-5/2),
// e = 1 - sqrt(4 phi / pi) the gap over d.
double squareLubrication(double phi) {
  const double e = 1 - std::sqrt(4 * phi / M_PI);
  return 9 * M_PI / (2 * std::sqrt(2.0)) * std::pow(e, -2.5);
}
// Square-array dilute expansion (Sangani & Acrivos): F/(mu U) = 4 pi / (-ln(phi)/2 - 0.738 + phi - 0.887 phi^2 + 2.038 phi^3).
double squareDilute(double phi) {
  return 4 * M_PI / (-0.5 * std::log(phi) - 0.738 + phi - 0.887 * phi * phi + 2.038 * phi * phi * phi);
}

// Monotone cubic Hermite (Fritsch-Carlson) through (x[i], y[i]) at x.
double pchip(const double *x, const double *y, int n, double at) {
  int i = 0;
  while (i + 2 < n && at > x[i + 1]) ++i;
  auto slope = [&](int k) { return (y[k + 1] - y[k]) / (x[k + 1] - x[k]); };
  auto tangent = [&](int k) {
    if (k == 0) return slope(0);
    if (k == n - 1) return slope(n - 2);
    const double a = slope(k - 1), b = slope(k);
    if (a * b <= 0) return 0.0;
    const double ha = x[k] - x[k - 1], hb = x[k + 1] - x[k];
    const double wa = 2 * hb + ha, wb = hb + 2 * ha;
    return (wa + wb) / (wa / a + wb / b);
  };
  const double h = x[i + 1] - x[i], t = (at - x[i]) / h;
  const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t), h01 = t * t * (3 - 2 * t),
               h11 = t * t * (t - 1);
  return h00 * y[i] + h10 * h * tangent(i) + h01 * y[i + 1] + h11 * h * tangent(i + 1);
}

// The square table interpolated as the log of its ratio to the lubrication limit (smooth
// over the whole range, and exact at the nodes); the dilute expansion below 0.05 and
// the lubrication limit above 0.75, each scaled to meet the table there.
double squareDrag(double phi) {
  static const auto ratio = [] {
    std::array<double, kSaN> g{};
    for (int i = 0; i < kSaN; ++i) g[i] = std::log(kSaDrag[i] / squareLubrication(kSaPhi[i]));
    return g;
  }();
  if (phi < kSaPhi[0]) return squareDilute(phi) * kSaDrag[0] / squareDilute(kSaPhi[0]);
  if (phi > kSaPhi[kSaN - 1]) return squareLubrication(phi) * std::exp(ratio[kSaN - 1]);
  return squareLubrication(phi) * std::exp(pchip(kSaPhi, ratio.data(), kSaN, phi));
}

// 0 below a, 1 above b, C1 in between.
double smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
double logBlend(double lo, double hi, double w) { return std::exp((1 - w) * std::log(lo) + w * std::log(hi)); }

// Gebart (1992), transverse: K/r^2 = C (sqrt(phi_max/phi) - 1)^(5/2).
double gebartTransverse(double C, double phiMax, double phi) { return C * std::pow(std::sqrt(phiMax / phi) - 1, 2.5) / 4; }
// Drummond & Tahir (1984), hexagonal, transverse (../shared/reference): K/r^2.
double drummondTahirHexagonal(double phi) {
  const double p2 = phi * phi, p4 = p2 * p2, p5 = p4 * phi;
  return (-std::log(phi) - 1.497 + 2 * phi - 0.5 * p2 - 0.739 * p4 + 2.534 * p5 / (1 + 1.2758 * phi)) / (8 * phi) / 4;
}

void checkPhi(FibreArrangement a, double phi) {
  if (!(phi > 0) || !(phi < closestPacking(a)))
    throw std::invalid_argument("fibre-array permeability: solid fraction " + std::to_string(phi) +
                                " outside (0, closest packing " + std::to_string(closestPacking(a)) + ")");
}

} // namespace

double closestPacking(FibreArrangement a) {
  return a == FibreArrangement::Square ? M_PI / 4 : M_PI / (2 * std::sqrt(3.0));
}

double transverse(FibreArrangement a, double phi) {
  checkPhi(a, phi);
  if (a == FibreArrangement::Square) return M_PI / (4 * phi * squareDrag(phi));
  const double C = 16 / (9 * M_PI * std::sqrt(6.0)), phiMax = closestPacking(a);
  const double w = smoothstep(0.30, 0.45, phi);
  if (w <= 0) return drummondTahirHexagonal(phi);
  if (w >= 1) return gebartTransverse(C, phiMax, phi);
  return logBlend(drummondTahirHexagonal(phi), gebartTransverse(C, phiMax, phi), w);
}

double axial(FibreArrangement a, double phi) {
  checkPhi(a, phi);
  const bool square = a == FibreArrangement::Square;
  const double c = square ? 1.476 : 1.498, cg = square ? 57.0 : 53.0, n = 1 - phi;
  const double dilute = (-std::log(phi) - c + 2 * phi - 0.5 * phi * phi) / (4 * phi) / 4; // K/d^2
  const double gebart = 8 / cg * n * n * n / (phi * phi) / 4;
  const double w = smoothstep(0.5, 0.6, phi);
  if (w <= 0) return dilute;
  if (w >= 1) return gebart;
  return logBlend(dilute, gebart, w);
}

} // namespace fibre_array
} // namespace couple
