#pragma once
// Hertz-Mindlin contact (LIGGGHTS' formulas, Tsuji et al. 1992 damping):
//   k_n = 4/3 E* sqrt(R* d), S_n = 2 E* sqrt(R* d), g_n = -2 sqrt(5/6) beta sqrt(S_n m*)
//   k_t = S_t = 8 G* sqrt(R* d),                    g_t = -2 sqrt(5/6) beta sqrt(S_t m*)
// for equal materials (E* = E / (2 (1 - nu^2)), G* = E / (4 (2 - nu)(1 + nu))); the
// damping is the calibrated sqrt(2(p+1)) form, p = 3/2, which gives restitution e.
#include "dem/contacts/ContactModel.h"
#include <cmath>

namespace dem {

class HertzMindlin {
public:
  static constexpr const char *kName = "hertz_mindlin";
  static constexpr const char *kHelp = "Hertz normal + Mindlin tangential (-contact_youngs_modulus, -contact_poisson_ratio)";
  explicit HertzMindlin(const ContactParams &c)
      : Estar_(c.youngsModulus / (2.0 * (1.0 - c.poissonRatio * c.poissonRatio))),
        Gstar_(c.youngsModulus / (4.0 * (2.0 - c.poissonRatio) * (1.0 + c.poissonRatio))),
        E_(c.youngsModulus), nu_(c.poissonRatio) {
    const double beta = restitutionBeta(c.restitution), f = 2.0 * std::sqrt(5.0 / 6.0);
    dampN_ = -f * beta * std::sqrt(2.0 * Estar_);
    dampT_ = -f * beta * std::sqrt(8.0 * Gstar_);
  }
  // sm = sqrt(m*); sqrt(S m*) = sqrt(c E*) (R* d)^(1/4) sqrt(m*).
  ContactCoefficients at(double delta, double Rstar, double sm) const {
    const double sRd = std::sqrt(Rstar * delta), q = std::sqrt(sRd) * sm;
    return {(4.0 / 3.0) * Estar_ * sRd, 8.0 * Gstar_ * sRd, dampN_ * q, dampT_ * q};
  }
  // The Rayleigh time of a sphere of mass m and radius r.
  double criticalStep(double m, double r) const {
    const double rho = m / (4.0 / 3.0 * M_PI * std::pow(r, 3)), G = E_ / (2 * (1 + nu_));
    return M_PI * r * std::sqrt(rho / G) / (0.1631 * nu_ + 0.8766);
  }
  static constexpr int kHistoryDoubles = kTangentialSpringDoubles;

private:
  double Estar_, Gstar_, E_, nu_, dampN_ = 0, dampT_ = 0;
};

} // namespace dem
