#ifdef DRAG_CLOSURE_STYLE
DRAG_CLOSURE_STYLE(beetstra, BeetstraClosure,
                   "Beetstra, van der Hoef & Kuipers (2007) sphere-bed drag, one sphere's drag per fibre diameter of length")
#else
#ifndef FIBREPERM_COUPLE_CLOSURES_BEETSTRA_H
#define FIBREPERM_COUPLE_CLOSURES_BEETSTRA_H
// Beetstra, van der Hoef & Kuipers (2007, AIChE J. 53:489), the lattice-Boltzmann
// fit of the drag on one sphere of diameter d in a random monodisperse array, phi = 1 - n:
//   F_d = 3 pi mu d n w F(phi, Re),   w = u_f - u_p (interstitial slip), Re = n rho d |w| / mu,
//   F = 10 phi/n^2 + n^2 (1 + 1.5 sqrt(phi))
//     + 0.413 Re / (24 n^2) (1/n + 3 phi n + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^-(1 + 4 phi)/2).
// F is normalised by the Stokes drag at the superficial slip n w and is the drag without
// the mean pressure gradient's part (F_d = n F_total), the convention difelice and Model A
// use: the particle gets -V grad p besides. Its creeping part tends to the Carman-Kozeny
// form 10 phi/n^2 at high phi; the fit covers phi 0.1-0.6 and Re up to 1000. On a fibre it
// is, as difelice, a chain of touching spheres: one sphere's drag per d of fibre, so
// c = 3 pi mu n F per metre. Isotropic.
#include "couple/closures/SphereBed.h"

namespace couple {

struct Beetstra {
  // F(phi, Re) above; finite and continuous down to Re = 0 (the Stokes fit).
  static double dimensionlessDrag(double n, double re);
  // Drag coefficient c (kg/s) such that F_d = c (u_f - u_p) for one sphere.
  static double coefficient(double d, double n, double slip, double rho, double mu);
};

using BeetstraClosure = SphereBedClosure<Beetstra>;

} // namespace couple
#endif
#endif
