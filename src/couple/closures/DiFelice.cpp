#include "couple/closures/DiFelice.h"
#include <cmath>

namespace couple {

double DiFelice::coefficient(double d, double n, double slip, double rho, double mu) {
  const double re = n * rho * d * slip / mu;
  double cdSlip; // Cd |w|
  double chi;
  if (re < 1e-12) {
    cdSlip = 23.04 * mu / (n * rho * d);
    chi = 3.7;
  } else {
    const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
    cdSlip = cd * slip;
    const double l = 1.5 - std::log10(re);
    chi = 3.7 - 0.65 * std::exp(-0.5 * l * l);
  }
  return 0.125 * cdSlip * rho * M_PI * d * d * n * n * std::pow(n, -chi);
}

} // namespace couple
