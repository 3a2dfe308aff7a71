#pragma once
// Linear spring-dashpot contact: F_n = k_n d - g_n v_n, g_n = -2 beta sqrt(k_n m*)
// (exact restitution e), k_t = -contact tangential stiffness or 2/7 k_n, g_t alike.
#include "dem/contacts/ContactModel.h"
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem {

class LinearSpringDashpot {
public:
  static constexpr const char *kName = "linear_spring_dashpot";
  static constexpr const char *kHelp = "constant normal and tangential springs (-contact_normal_stiffness, "
                                       "-contact_tangential_stiffness)";
  explicit LinearSpringDashpot(const ContactParams &c)
      : kn_(c.normalStiffness), kt_(c.tangentialStiffness > 0 ? c.tangentialStiffness : 2.0 / 7.0 * c.normalStiffness) {
    if (!(kn_ > 0)) throw std::invalid_argument("DEM: linear contact model needs a positive normal stiffness");
    const double beta = restitutionBeta(c.restitution);
    dampN_ = -2.0 * beta * std::sqrt(kn_);
    dampT_ = -2.0 * beta * std::sqrt(kt_);
  }
  ContactCoefficients at(double, double, double sm) const { return {kn_, kt_, dampN_ * sm, dampT_ * sm}; }
  // A spring of the stiffer constant on half the mass.
  double criticalStep(double m, double) const { return std::sqrt(0.5 * m / std::max(kn_, kt_)); }
  static constexpr int kHistoryDoubles = kTangentialSpringDoubles;

private:
  double kn_, kt_, dampN_ = 0, dampT_ = 0;
};

} // namespace dem
