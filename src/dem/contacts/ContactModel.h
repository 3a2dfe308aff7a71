#pragma once
// What a contact model is: a small class built from ContactParams with
//   static constexpr const char *kName, *kHelp    its name in -contact_model, and -help
//   ContactCoefficients at(delta, R*, sqrt(m*))   normal and tangential stiffness
//                                                 and damping of one contact
//   double criticalStep(m, r)                     the stable step it allows a sphere
//   static constexpr int kHistoryDoubles          the history a contact keeps
// contactForce (ContactLaw.h) adds what every model shares: the tangential spring
// kept in the tangent plane and Coulomb's limit. A new model is one header here and
// one registration line in ContactModels.cpp.
#include "dem/Params.h"
#include <cmath>

namespace dem {

struct ContactCoefficients {
  double kn, kt, gn, gt; // N/m and kg/s: F_n = kn d - gn v_n, F_t = -kt s - gt v_t
};

// The tangential spring of contactForce: the history of a model that uses it.
constexpr int kTangentialSpringDoubles = 3;

// beta = ln e / sqrt(ln^2 e + pi^2) of the restitution coefficient e (0 for e = 1).
inline double restitutionBeta(double e) {
  const double le = std::log(e);
  return e >= 1 ? 0.0 : le / std::sqrt(le * le + M_PI * M_PI);
}

} // namespace dem
