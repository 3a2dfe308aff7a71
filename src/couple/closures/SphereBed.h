#pragma once
// A sphere-bed law on a fibre, as the seed has it: the fibre is a chain of touching
// spheres, so it gets one sphere's drag per fibre diameter d of length, c = c_sphere / d
// per metre whatever the sphere spacing, across and along the fibre alike with the
// slip's magnitude (isotropic). Law::coefficient(d, n, |w|, rho, mu) is the drag
// coefficient (kg/s) of one sphere at the interstitial slip w.
#include "couple/closures/DragClosure.h"
#include <cmath>

namespace couple {

template <class Law> class SphereBedClosure : public DragClosure {
public:
  explicit SphereBedClosure(const DragClosureParams &p) : p_(p) {}
  DragCoefficients perLength(double n, double slipT, double slipA) const override {
    const double slip = std::sqrt(slipT * slipT + slipA * slipA);
    const double c = Law::coefficient(p_.diameter, n, slip, p_.density, p_.viscosity) / p_.diameter;
    return {c, c};
  }

private:
  DragClosureParams p_;
};

} // namespace couple
