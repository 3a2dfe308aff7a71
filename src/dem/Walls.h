#pragma once
// Plane walls at the faces of the box in non-periodic directions, each a contact of
// the system's model with the sphere (the wall's history in Particles::wallHistory).
#include "dem/ContactLaw.h"
#include "dem/Particles.h"
#include <array>
#include <vector>

namespace dem {

class Walls {
public:
  Walls() = default;
  // enabled: -x,+x,-y,+y,-z,+z; std::invalid_argument for a wall on a periodic side.
  Walls(const std::array<bool, 6> &enabled, const std::array<bool, 3> &periodic, const std::array<double, 3> &length);
  int count() const { return (int)dim_.size(); }
  // Adds the force and torque of every wall on local particle i (history advanced by dt).
  void add(Particles &P, int i, const ContactLaw &law, double dt, V3 &F, V3 &T) const;

private:
  std::vector<int> dim_, side_;
  std::array<double, 3> length_{};
};

} // namespace dem
