#include "dem/Integrator.h"
#include <algorithm>
#include <cmath>

namespace dem {

namespace {
// q <- exp(w dt / 2) q (space-frame spin). The half angle per step is tiny, so a
// series (error th^6/720) replaces sin/cos, and one Newton step renormalises.
inline void turn(Quat &q, const V3 &w, double dt) {
  const double th2 = 0.25 * norm2(w) * dt * dt;
  if (th2 == 0) return;
  double c, sc; // cos(th), sin(th)/th
  if (th2 < 1e-4) {
    c = 1 - th2 * (0.5 - th2 * (1.0 / 24));
    sc = 1 - th2 * (1.0 / 6 - th2 * (1.0 / 120));
  } else {
    const double th = std::sqrt(th2);
    c = std::cos(th);
    sc = std::sin(th) / th;
  }
  const double s = 0.5 * dt * sc;
  const double dx = s * w.x, dy = s * w.y, dz = s * w.z;
  const Quat o = q;
  q[0] = c * o[0] - dx * o[1] - dy * o[2] - dz * o[3];
  q[1] = c * o[1] + dx * o[0] + dy * o[3] - dz * o[2];
  q[2] = c * o[2] - dx * o[3] + dy * o[0] + dz * o[1];
  q[3] = c * o[3] + dx * o[2] - dy * o[1] + dz * o[0];
  const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  const double k = 1.5 - 0.5 * n2;
  for (double &e : q) e *= k;
}

// The half kick under the flags: translation per free axis unless prescribed, rotation
// unless held (held axes zero).
inline void kick(uint8_t fl, double h, double im, double iI, const V3 &f, const V3 &t, V3 &v, V3 &w) {
  if (fl == 0) {
    v += (h * im) * f;
    w += (h * iI) * t;
    return;
  }
  if (!(fl & Prescribed))
    for (int c = 0; c < 3; ++c) v[c] = (fl & (1 << c)) ? 0.0 : v[c] + h * im * f[c];
  if (!(fl & FixRot)) w += (h * iI) * t;
}
} // namespace

double integrateFirst(Particles &P, double dt, bool orient) {
  const int nl = P.nlocal;
  const double h = 0.5 * dt;
  double md2 = 0;
  V3 *x = P.x.data(), *v = P.v.data(), *w = P.w.data();
  const V3 *f = P.f.data(), *t = P.t.data(), *x0 = P.x0.data();
  const double *im = P.invm.data(), *iI = P.invI.data();
  const uint8_t *flags = P.flags.data();
  for (int i = 0; i < nl; ++i) {
    const uint8_t fl = flags[i];
    if (fl & Prescribed) v[i] = P.vpres[i];
    if (fl & FixRot) w[i] = V3{};
    kick(fl, h, im[i], iI[i], f[i], t[i], v[i], w[i]);
    x[i] += dt * v[i];
    if (orient) turn(P.q[i], w[i], dt);
    md2 = std::max(md2, norm2(x[i] - x0[i]));
  }
  return md2;
}

void integrateSecond(Particles &P, double dt) {
  const int nl = P.nlocal;
  const double h = 0.5 * dt;
  V3 *v = P.v.data(), *w = P.w.data();
  const V3 *f = P.f.data(), *t = P.t.data();
  const double *im = P.invm.data(), *iI = P.invI.data();
  const uint8_t *flags = P.flags.data();
  for (int i = 0; i < nl; ++i) {
    kick(flags[i], h, im[i], iI[i], f[i], t[i], v[i], w[i]);
  }
}

} // namespace dem
