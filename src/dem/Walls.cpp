#include "dem/Walls.h"
#include <cmath>
#include <stdexcept>

namespace dem {

Walls::Walls(const std::array<bool, 6> &enabled, const std::array<bool, 3> &periodic, const std::array<double, 3> &length)
    : length_(length) {
  for (int w = 0; w < 6; ++w) {
    if (!enabled[w]) continue;
    if (periodic[w / 2]) throw std::invalid_argument("DEM: a wall was requested on a periodic side");
    dim_.push_back(w / 2);
    side_.push_back(w % 2);
  }
}

void Walls::add(Particles &P, int i, const ContactLaw &law, double dt, V3 &F, V3 &T) const {
  const int nw = count(), h = law.historyDoubles();
  for (int wl = 0; wl < nw; ++wl) {
    const int d = dim_[wl];
    const double gap = side_[wl] ? length_[d] - P.x[i][d] : P.x[i][d];
    double *s = &P.wallHistory[((size_t)i * nw + wl) * h];
    const double delta = P.r[i] - gap;
    if (delta <= 0) {
      for (int k = 0; k < h; ++k) s[k] = 0;
      continue;
    }
    V3 n{};
    n[d] = side_[wl] ? -1.0 : 1.0; // from the wall into the particle
    const V3 arm = (-(P.r[i] - delta)) * n;
    const V3 vrel = P.v[i] + cross(P.w[i], arm);
    const V3 Fw = law.force(n, delta, P.r[i], std::sqrt(P.m[i]), vrel, s, dt);
    F += Fw;
    T += cross(arm, Fw);
  }
}

} // namespace dem
