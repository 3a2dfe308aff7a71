#pragma once
// Contact laws: linear spring-dashpot and Hertz-Mindlin, with Coulomb friction
// and tangential history, damping set by the restitution coefficient e
// (LIGGGHTS' formulas; Tsuji et al. 1992 form):
//   beta = ln e / sqrt(ln^2 e + pi^2)
//   linear : F_n = k_n d - g_n v_n,  g_n = -2 beta sqrt(k_n m*)        (exact e)
//   Hertz  : k_n = 4/3 E* sqrt(R* d), S_n = 2 E* sqrt(R* d),
//            g_n = -2 sqrt(5/6) beta sqrt(S_n m*)                         (exact e:
//            the damping is the calibrated sqrt(2(p+1)) form, p = 3/2)
//            k_t = S_t = 8 G* sqrt(R* d), g_t = -2 sqrt(5/6) beta sqrt(S_t m*)
//   tangential: s += v_t dt (s kept in the tangent plane), F_t = -k_t s - g_t v_t,
//            |F_t| <= mu F_n, with s reset to the sliding value when it slips.
// Sign convention: n points from a to b, d > 0 is the overlap, the returned
// force acts on b (the force on a is its negative).
#include "dem/Params.h"
#include "dem/Vec3.h"
#include <cmath>

namespace dem {

struct ContactLaw {
  ContactModel model = ContactModel::HertzMindlin;
  double Estar = 0, Gstar = 0; // effective moduli for equal materials
  double kn = 0, kt = 0;       // linear stiffnesses
  double dampNH = 0, dampTH = 0, dampNL = 0, dampTL = 0;
  double mu = 0;

  ContactLaw() = default;
  explicit ContactLaw(const ContactParams &c) {
    model = c.model;
    const double E = c.youngsModulus, nu = c.poissonRatio;
    Estar = E / (2.0 * (1.0 - nu * nu));
    Gstar = E / (4.0 * (2.0 - nu) * (1.0 + nu));
    kn = c.normalStiffness;
    kt = c.tangentialStiffness > 0 ? c.tangentialStiffness : 2.0 / 7.0 * kn;
    const double le = std::log(c.restitution);
    const double beta = c.restitution >= 1 ? 0.0 : le / std::sqrt(le * le + M_PI * M_PI);
    const double f = model == ContactModel::HertzMindlin ? 2.0 * std::sqrt(5.0 / 6.0) : 2.0;
    // Constant parts of the damping coefficients g = damp * sqrt(S m*).
    dampNH = -f * beta * std::sqrt(2.0 * Estar);
    dampTH = -f * beta * std::sqrt(8.0 * Gstar);
    dampNL = -f * beta * std::sqrt(kn);
    dampTL = -f * beta * std::sqrt(kt);
    mu = c.friction;
  }

  // One contact. sm = sqrt(m*). vrel: velocity of b's contact point relative to
  // a's. shear: history. Returns the force on b.
  V3 force(V3 n, double delta, double Rstar, double sm, V3 vrel, V3 &shear, double dt) const {
    double knEff, ktEff, gn, gt;
    if (model == ContactModel::HertzMindlin) {
      const double sRd = std::sqrt(Rstar * delta);
      const double q = std::sqrt(sRd) * sm; // sqrt(S m*) = sqrt(c E*) (R* d)^(1/4) sqrt(m*)
      knEff = (4.0 / 3.0) * Estar * sRd;
      ktEff = 8.0 * Gstar * sRd;
      gn = dampNH * q;
      gt = dampTH * q;
    } else {
      knEff = kn;
      ktEff = kt;
      gn = dampNL * sm;
      gt = dampTL * sm;
    }
    const double vn = dot(vrel, n);
    const V3 vt = vrel - vn * n;
    const double Fn = knEff * delta - gn * vn;
    // Keep the spring in the current tangent plane, magnitude preserved.
    const double p = dot(shear, n);
    if (p != 0) {
      shear -= p * n;
      const double t2 = norm2(shear);
      if (t2 > 0) {
        const double x = p * p / t2; // small: the contact normal turns little per step
        shear *= x < 1e-6 ? 1 + x * (0.5 - 0.125 * x) : std::sqrt(1 + x);
      }
    }
    shear += dt * vt;
    V3 Ft = -ktEff * shear - gt * vt;
    const double ft2 = norm2(Ft);
    const double lim = mu * (Fn > 0 ? Fn : 0.0);
    if (ft2 > lim * lim) {
      if (ft2 > 0) {
        Ft *= lim / std::sqrt(ft2);
        shear = (-1.0 / ktEff) * (Ft + gt * vt);
      }
    }
    return Fn * n + Ft;
  }
};

} // namespace dem
