#include "couple/closures/Beetstra.h"
#include <cmath>

namespace couple {

double Beetstra::dimensionlessDrag(double n, double re) {
  const double phi = 1 - n, n2 = n * n;
  const double stokes = 10 * phi / n2 + n2 * (1 + 1.5 * std::sqrt(phi));
  // The inertial term with numerator and denominator times Re^((1 + 4 phi)/2), which
  // keeps it finite (zero) at Re = 0.
  const double a = 0.5 * (1 + 4 * phi), ra = std::pow(re, a);
  const double num = re / n + 3 * phi * n * re + 8.4 * std::pow(re, 1 - 0.343);
  return stokes + 0.413 / (24 * n2) * num * ra / (ra + std::pow(10.0, 3 * phi));
}

double Beetstra::coefficient(double d, double n, double slip, double rho, double mu) {
  const double re = n * rho * d * slip / mu;
  return 3 * M_PI * mu * d * n * dimensionlessDrag(n, re);
}

} // namespace couple
