#pragma once
// Parallel Bond Model (Potyondy & Cundall 2004), incremental form.
//
// State (force and moment acting on particle b, n = unit vector a -> b):
//   Fn  normal force along n  (negative = tension)
//   Fs  shear force, perpendicular to n
//   Mt  twisting moment about n
//   Mb  bending moment, perpendicular to n
// Each step, with relative velocities at the bond centre c (half-step
// velocities of velocity Verlet, so the increments sum to x^{n+1}-x^n):
//   Fn -= k_bn A (v_rel . n) dt         Fs -= k_bs A v_rel,t dt
//   Mt -= k_bs J (dw . n) dt            Mb -= k_bn I dw_t dt,   dw = w_b - w_a
// with A = pi R^2, I = pi R^4/4, J = pi R^4/2, R = lambda min(r_a, r_b).
// Before the increment, Fs and Mb are carried with the bond: projected onto
// the new normal plane (magnitude kept) and turned about n by the mean spin.
// Breakage: sigma = -Fn/A + |Mb| R / I >= sigma_t  or  tau = |Fs|/A + |Mt| R / J >= tau_c.
#include "dem/MinImage.h"
#include "dem/Params.h"
#include "dem/Particles.h"
#include <cstdint>

namespace dem {

struct Bond {
  int64_t ga = -1, gb = -1; // global ids, ga < gb (canonical order)
  int ia = -1, ib = -1;     // local or ghost indices, resolved at every rebuild
  double R = 0;             // bond radius
  // Constants of the step, set by BondStore::resolve (not migrated).
  double knA = 0, ksA = 0, ksJ = 0, knI = 0, invA = 0, RoverI = 0, RoverJ = 0, armRatio = 0.5;
  double Fn = 0, Mt = 0;
  V3 Fs, Mb;
  uint8_t broken = 0;
  // Result of the current step: force on b (on a it is -Fb) and torques.
  V3 Fb, Ta, Tb;
};

// Serialised size of a bond record (migration): ids, radius, state.
constexpr size_t kBondRecordDoubles = 2 + 1 + 2 + 6 + 1;

struct BondGeometry {
  double A, I, J;
  explicit BondGeometry(double R) : A(M_PI * R * R), I(0.25 * M_PI * R * R * R * R), J(0.5 * M_PI * R * R * R * R) {}
};

// Sets the per-step constants from the bond radius, stiffnesses and end radii.
inline void bondConstants(Bond &b, const BondParams &bp, double ra, double rb) {
  const BondGeometry g(b.R);
  b.knA = bp.normalStiffness * g.A;
  b.ksA = bp.shearStiffness * g.A;
  b.ksJ = bp.shearStiffness * g.J;
  b.knI = bp.normalStiffness * g.I;
  b.invA = 1.0 / g.A;
  b.RoverI = b.R / g.I;
  b.RoverJ = b.R / g.J;
  b.armRatio = ra / (ra + rb);
}

// Updates the bond by one step of length dt (dt = 0: evaluate the stored state
// only) and fills Fb, Ta, Tb. Returns true if the bond broke in this step (its
// force is then zero). Pure function of bit-identical inputs: a bond that is
// computed on two ranks evolves identically on both.
// Raw-array form used by the hot loop (x, v, w: local + ghost arrays).
__attribute__((always_inline)) inline bool updateBond(Bond &b, const V3 *__restrict x, const V3 *__restrict v, const V3 *__restrict w,
                       const MinImage &mi, const BondParams &bp, double dt, bool breakage) {
  const int i = b.ia, j = b.ib;
  const V3 d = mi.delta(x[i], x[j]);
  const V3 n = (1.0 / std::sqrt(norm2(d))) * d;
  const V3 armA = b.armRatio * d; // c - x_a
  const V3 armB = armA - d;       // c - x_b
  if (dt > 0) {
    // Carry shear force and bending moment with the bond: onto the new plane...
    auto carry = [&](V3 &s) {
      const double p = dot(s, n);
      if (p == 0) return;
      s -= p * n;
      const double t2 = norm2(s);
      if (t2 == 0) return;
      // Restore |s|: factor sqrt(1 + x), x = p^2/t2 = O(rotation per step ^2).
      const double x = p * p / t2;
      s *= x < 1e-6 ? 1 + x * (0.5 - 0.125 * x) : std::sqrt(1 + x);
    };
    carry(b.Fs);
    carry(b.Mb);
    // ...and about n by the mean spin of the two particles.
    const double spin = 0.5 * dot(w[i] + w[j], n) * dt;
    if (spin != 0) {
      b.Fs += spin * cross(n, b.Fs);
      b.Mb += spin * cross(n, b.Mb);
    }
    const V3 vrel = (v[j] + cross(w[j], armB)) - (v[i] + cross(w[i], armA));
    const double vn = dot(vrel, n);
    const V3 vt = vrel - vn * n;
    const V3 dw = w[j] - w[i];
    const double wn = dot(dw, n);
    const V3 wt = dw - wn * n;
    b.Fn -= b.knA * vn * dt;
    b.Fs -= (b.ksA * dt) * vt;
    b.Mt -= b.ksJ * wn * dt;
    b.Mb -= (b.knI * dt) * wt;
    if (breakage) {
      // sigma >= sigma_t or tau >= tau_c, compared without square roots:
      // |Mb| R/I >= sigma_t + Fn/A  or  |Fs|/A >= tau_c - |Mt| R/J.
      const double rs = bp.tensileStrength + b.Fn * b.invA, rt = bp.shearStrength - std::fabs(b.Mt) * b.RoverJ;
      if (rs <= 0 || norm2(b.Mb) * b.RoverI * b.RoverI >= rs * rs || rt <= 0 ||
          norm2(b.Fs) * b.invA * b.invA >= rt * rt) {
        b.broken = 1;
        b.Fb = b.Ta = b.Tb = V3{};
        return true;
      }
    }
  }
  b.Fb = b.Fn * n + b.Fs;
  const V3 M = b.Mt * n + b.Mb;
  b.Tb = cross(armB, b.Fb) + M;
  b.Ta = cross(armA, -b.Fb) - M;
  return false;
}

inline bool updateBond(Bond &b, const Particles &P, const MinImage &mi, const BondParams &bp, double dt,
                       bool breakage) {
  return updateBond(b, P.x.data(), P.v.data(), P.w.data(), mi, bp, dt, breakage);
}

// Elastic energy stored in the bond springs.
inline double bondEnergy(const Bond &b, const BondParams &bp) {
  const BondGeometry g(b.R);
  return 0.5 * b.Fn * b.Fn / (bp.normalStiffness * g.A) + 0.5 * norm2(b.Fs) / (bp.shearStiffness * g.A) +
         0.5 * b.Mt * b.Mt / (bp.shearStiffness * g.J) + 0.5 * norm2(b.Mb) / (bp.normalStiffness * g.I);
}

// Peak stresses at the bond edge (for output and tests).
inline void bondStresses(const Bond &b, double &sigma, double &tau) {
  const BondGeometry g(b.R);
  sigma = -b.Fn / g.A + norm(b.Mb) * b.R / g.I;
  tau = norm(b.Fs) / g.A + std::fabs(b.Mt) * b.R / g.J;
}

} // namespace dem
