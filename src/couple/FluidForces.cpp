#include "couple/FluidForces.h"
#include "couple/DiFelice.h"
#include "couple/SphereBox.h"
#include <cmath>
#include <stdexcept>

namespace couple {

FluidForces::FluidForces(const FluidForceParams &params) : p_(params) {
  if (!(p_.density > 0)) throw std::invalid_argument("-fluid_density must be > 0");
  if (!(p_.viscosity > 0)) throw std::invalid_argument("-fluid_viscosity must be > 0");
}

void FluidForces::compute(int n, const double *r, const double *up, const double *uf, const double *nf,
                          const double *gradP, const double *divTau, ParticleForces &o) const {
  if (p_.pressureGradient && !gradP && n) throw std::invalid_argument("pressure-gradient force needs grad p");
  if (p_.viscous && !divTau && n) throw std::invalid_argument("viscous force needs div tau");
  o.c.assign(n, 0);
  o.re.assign(n, 0);
  o.chi.assign(n, 0);
  o.coefficient.assign(n, 0);
  for (auto *v : {&o.drag, &o.pressureGradient, &o.buoyancy, &o.viscous, &o.total, &o.fluidExplicit})
    v->assign(3 * (size_t)n, 0);
  for (int i = 0; i < n; ++i) {
    const double d = 2 * r[i], V = sphereVolume(r[i]);
    double w[3], slip = 0;
    for (int k = 0; k < 3; ++k) {
      w[k] = uf[3 * i + k] - up[3 * i + k];
      slip += w[k] * w[k];
    }
    slip = std::sqrt(slip);
    const double re = nf[i] * p_.density * d * slip / p_.viscosity;
    o.re[i] = re;
    if (re < 1e-12) o.chi[i] = 3.7;
    else {
      const double l = 1.5 - std::log10(re);
      o.chi[i] = 3.7 - 0.65 * std::exp(-0.5 * l * l);
    }
    if (p_.drag) {
      o.c[i] = DiFelice::coefficient(d, nf[i], slip, p_.density, p_.viscosity);
      o.coefficient[i] = o.c[i];
    }
    for (int k = 0; k < 3; ++k) {
      const int q = 3 * i + k;
      o.drag[q] = o.c[i] * w[k];
      if (p_.pressureGradient) o.pressureGradient[q] = -V * gradP[q];
      if (p_.buoyancy) o.buoyancy[q] = -p_.density * p_.gravity[k] * V;
      if (p_.viscous) o.viscous[q] = V * divTau[q];
      o.total[q] = o.drag[q] + o.pressureGradient[q] + o.buoyancy[q] + o.viscous[q];
      // The drag reaches the fluid through beta, betaUp (semi-implicit); only the
      // optional viscous reaction is explicit.
      if (p_.viscousReactionToFluid) o.fluidExplicit[q] = -o.viscous[q];
    }
  }
}

} // namespace couple
