#pragma once
// Runs a scenario on PETSC_COMM_WORLD and again serially on rank 0
// (PETSC_COMM_SELF), then compares the gathered final states.
#include "DemTest.h"
#include "dem/DemSystem.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace demtest {

struct StateDiff {
  double x = 0, v = 0, w = 0; // max relative differences
  bool sameIds = true;
};

// Relative to the box length (positions) and to the largest speed / spin.
inline StateDiff compareStates(const std::vector<dem::ParticleState> &a, const std::vector<dem::ParticleState> &b,
                               double length) {
  StateDiff d;
  if (a.size() != b.size()) { d.sameIds = false; return d; }
  double vmax = 0, wmax = 0;
  for (const auto &s : b) { vmax = std::max(vmax, dem::norm(s.v)); wmax = std::max(wmax, dem::norm(s.w)); }
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k].gid != b[k].gid || (k > 0 && a[k].gid == a[k - 1].gid)) d.sameIds = false;
    d.x = std::max(d.x, dem::norm(a[k].x - b[k].x) / length);
    d.v = std::max(d.v, dem::norm(a[k].v - b[k].v) / std::max(vmax, 1e-300));
    d.w = std::max(d.w, dem::norm(a[k].w - b[k].w) / std::max(wmax, 1e-300));
  }
  return d;
}

} // namespace demtest
