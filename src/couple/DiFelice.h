#pragma once
// Di Felice (1994) drag on one sphere in a bed (seed eq. 6-9):
//   F = 1/8 Cd rho pi d^2 n^2 |w| w n^-chi,  w = Uf - Up (interstitial slip)
//   Cd = (0.63 + 4.8/sqrt(Re))^2,  Re = n rho d |w| / mu,
//   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2).
// Written as F = c(|w|) w; c stays finite as |w| -> 0 (Stokes limit).
#include <cmath>

namespace couple {

struct DiFelice {
  // Drag coefficient c (kg/s) such that F = c * (Uf - Up) for one sphere.
  static double coefficient(double d, double n, double slip, double rho, double mu) {
    const double pi = 3.14159265358979323846;
    const double re = n * rho * d * slip / mu;
    double cdSlip; // Cd * |w|, finite at |w| = 0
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
    return 0.125 * cdSlip * rho * pi * d * d * n * n * std::pow(n, -chi);
  }
};

} // namespace couple
