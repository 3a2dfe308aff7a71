#pragma once
// Minimum-image separation in periodic directions. Pair kernels take raw
// (wrapped) coordinates and correct here, so a pair seen across a periodic or
// a rank boundary is computed from the same bits on every rank.
#include "dem/Vec3.h"
#include <array>

namespace dem {

struct MinImage {
  std::array<bool, 3> periodic{false, false, false};
  V3 L{1, 1, 1}, half{0.5, 0.5, 0.5};
  MinImage() = default;
  MinImage(const std::array<bool, 3> &p, const std::array<double, 3> &len) : periodic(p) {
    for (int d = 0; d < 3; ++d) { L[d] = len[d]; half[d] = 0.5 * len[d]; }
  }
  // b - a with the periodic correction.
  V3 delta(V3 a, V3 b) const {
    V3 d = b - a;
    for (int k = 0; k < 3; ++k) {
      if (!periodic[k]) continue;
      if (d[k] > half[k]) d[k] -= L[k];
      else if (d[k] < -half[k]) d[k] += L[k];
    }
    return d;
  }
};

} // namespace dem
