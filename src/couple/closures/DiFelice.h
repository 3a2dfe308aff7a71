#ifdef DRAG_CLOSURE_STYLE
DRAG_CLOSURE_STYLE(difelice, DiFeliceClosure,
                   "Di Felice (1994) sphere-bed drag (seed eq. 6-9), one sphere's drag per fibre diameter of length")
#else
#ifndef FIBREPERM_COUPLE_CLOSURES_DIFELICE_H
#define FIBREPERM_COUPLE_CLOSURES_DIFELICE_H
// Di Felice (1994), seed eq. 6-9, the drag on one sphere of diameter d in a bed:
//   F = 1/8 Cd rho pi d^2 n^2 |w| w n^-chi,  w = u_f - u_p (interstitial slip)
//   Cd = (0.63 + 4.8/sqrt(Re))^2,  Re = n rho d |w| / mu,
//   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2).
// On a fibre it is the seed's chain of touching spheres: one sphere's drag per d of
// fibre, so c = F/(|w| d) per metre whatever the sphere spacing (with touching
// spheres each sphere gets exactly the seed's sphere drag). Isotropic.
#include "couple/closures/SphereBed.h"

namespace couple {

struct DiFelice {
  // Drag coefficient c (kg/s) such that F = c (u_f - u_p) for one sphere; finite as
  // |w| -> 0 (the Stokes limit Cd |w| -> 23.04 mu/(n rho d), chi -> 3.7).
  static double coefficient(double d, double n, double slip, double rho, double mu);
};

using DiFeliceClosure = SphereBedClosure<DiFelice>;

} // namespace couple
#endif
#endif
