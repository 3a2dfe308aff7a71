#pragma once
// Fluid-particle forces on each particle (seed eq. 6-13), each switchable:
//   drag        Di Felice (eq. 6-9), F_d = c (Uf - Up), c from DiFelice.h
//   pressure    eq. 10, F_gradp = -V grad p
//   buoyancy    eq. 11, F_b = -rho_f g V (g the gravity vector, e.g. (0,0,-9.81))
//   viscous     eq. 12, F_tau = V div tau
// Model A (docs/coupling.md): the fluid carries -n grad p and div(n tau), which
// already hold the reaction to the pressure-gradient, buoyancy and viscous forces
// on the particles. The fluid's exchange term therefore receives the drag only:
// beta = sum sigma c / V_cell (semi-implicit) and no explicit force by default.
// `viscousReactionToFluid` puts -F_tau into the fluid's explicit force instead
// (a Model-B-like bookkeeping, for a fluid without the n in div(n tau)).
#include <vector>

namespace couple {

struct FluidForceParams {
  bool drag = true, pressureGradient = false, buoyancy = false, viscous = false;
  bool viscousReactionToFluid = false;
  double density = 1000;     // rho_f, kg/m^3
  double viscosity = 1e-3;   // mu, Pa s
  double gravity[3] = {0, 0, 0};
};

// Per-particle results (n entries, vectors as 3n).
struct ParticleForces {
  std::vector<double> c;                // drag coefficient, F_d = c (Uf - Up), kg/s
  std::vector<double> re, chi;          // particle Reynolds number and Di Felice exponent
  std::vector<double> drag, pressureGradient, buoyancy, viscous; // 3n each (zero when off)
  std::vector<double> total;            // 3n: the force on the particle (sum of the enabled ones)
  std::vector<double> fluidExplicit;    // 3n: explicit force on the FLUID from this particle (N)
  std::vector<double> coefficient;      // n: semi-implicit coefficient given to the fluid (c, or 0 without drag)
};

class FluidForces {
public:
  explicit FluidForces(const FluidForceParams &params);
  // n particles: radii r, velocities up (3n); fluid at the particles: interstitial
  // velocity uf (3n), porosity nf (n), grad p (3n, may be null without the
  // pressure-gradient force), div tau (3n, may be null without the viscous force).
  void compute(int n, const double *r, const double *up, const double *uf, const double *nf, const double *gradP,
               const double *divTau, ParticleForces &out) const;
  const FluidForceParams &params() const { return p_; }

private:
  FluidForceParams p_;
};

} // namespace couple
