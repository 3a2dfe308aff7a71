#pragma once
// Typed parameters of the DEM. No option parsing here: src/app fills these.
#include "dem/Vec3.h"
#include <array>
#include <string>

namespace dem {

// Particle-particle and particle-wall contact law. Damping follows the
// restitution coefficient (LIGGGHTS / Tsuji form: ContactLaw.h).
struct ContactParams {
  std::string model = "hertz_mindlin"; // a name of the contact model registry (ContactLaw.h)
  double youngsModulus = 5e6;   // Pa (Hertz-Mindlin)
  double poissonRatio = 0.3;    // (Hertz-Mindlin)
  double normalStiffness = 0;   // N/m (linear spring-dashpot)
  double tangentialStiffness = 0; // N/m (linear); 0 -> 2/7 of normal
  double restitution = 0.5;     // coefficient of normal restitution, (0,1]
  double friction = 0.5;        // Coulomb coefficient
};

// Parallel Bond Model (Potyondy & Cundall 2004).
struct BondParams {
  double normalStiffness = 1.85e11; // k_bn, Pa/m (stiffness per area)
  double shearStiffness = 5.0e11;   // k_bs, Pa/m
  double radiusRatio = 1.0;         // lambda: bond radius = lambda * min(r1, r2)
  double tensileStrength = 1e300;   // Pa, peak tensile stress at the bond edge
  double shearStrength = 1e300;     // Pa, peak shear stress at the bond edge
};

// Which force pieces run, and the numerical settings of the integrator/exchange.
struct DemConfig {
  bool motion = true;    // integrate translation and rotation (false: fixed geometry)
  bool bonds = true;     // parallel bonds
  bool breakage = false; // bond removal at strength
  bool contacts = false; // particle-particle (and wall) contacts
  bool gravity = false;
  bool damping = false;  // Potyondy-Cundall local non-viscous damping
  bool trackOrientation = true; // integrate the orientation quaternion (spheres: output only)
  V3 gravityAccel{0, 0, -9.81};
  double dampingCoefficient = 0.7; // alpha in F_d = -alpha |F| sign(v)
  ContactParams contact;
  BondParams bond;
  // Walls at the faces of the box in non-periodic directions: -x,+x,-y,+y,-z,+z.
  std::array<bool, 6> walls{false, false, false, false, false, false};
  double skin = -1;      // neighbour skin, m; <0: 0.1 * largest diameter
  double dtSafety = 0.2; // dt = dtSafety * critical step when none is requested
  int rebuildEvery = 0;  // >0: also rebuild lists every N steps
  bool checkCounts = false; // verify global particle and bond counts after every exchange
};

} // namespace dem
