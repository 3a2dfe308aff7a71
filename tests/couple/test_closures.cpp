// The beetstra closure against the published formula, Beetstra, van der Hoef & Kuipers
// (2007): F(phi, Re) evaluated from the paper's form (the values below were computed
// from it outside fibreperm, and the first by hand), the force convention (one sphere's
// drag 3 pi mu d n w F, w interstitial, Re = n rho d |w| / mu), the per-length
// coefficients a fibre gets (one sphere per d), its Stokes limit, and the uniform bed's
// closed form K = n d^2 / (12 (1 - n) F).
#include "CoupleTest.h"
#include "couple/closures/Beetstra.h"
#include <cmath>

using namespace testing_couple;

namespace {

struct Point {
  double n, re, F; // porosity, Reynolds number (superficial slip), the published F
};
// n = 0.6, Re = 1 by hand: 10(0.4)/0.36 = 11.1111, 0.36 (1 + 1.5 sqrt 0.4) = 0.7015,
// 0.413/(24 0.36) (1/0.6 + 3 (0.4) 0.6 + 8.4) / (1 + 10^1.2) = 0.0306: F = 11.8432.
const Point kPoints[] = {{0.6, 1.0, 11.843239195718967},
                         {0.4, 100.0, 89.78941537235846},
                         {0.8, 10.0, 5.1871608720635525},
                         {0.5, 1e-3, 20.515165049315513}};

double rel(double a, double b) { return std::fabs(a / b - 1); }

} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  Checker ck;
  {
    const double d = 80e-6, rho = 1000, mu = 1e-3;
    char what[160];
    for (const Point &p : kPoints) {
      std::snprintf(what, sizeof what, "F(n = %g, Re = %g) vs the published form %.10g, relative", p.n, p.re, p.F);
      ck.below(what, rel(couple::Beetstra::dimensionlessDrag(p.n, p.re), p.F), 1e-12);
      // The slip that gives this Re, and the sphere's drag coefficient at it.
      const double w = p.re * mu / (p.n * rho * d);
      std::snprintf(what, sizeof what, "n = %g, Re = %g: sphere coefficient vs 3 pi mu d n F, relative", p.n, p.re);
      ck.below(what, rel(couple::Beetstra::coefficient(d, p.n, w, rho, mu), 3 * M_PI * mu * d * p.n * p.F), 1e-12);
    }
    couple::DragClosureParams cp;
    cp.diameter = d, cp.density = rho, cp.viscosity = mu;
    const auto closure = couple::makeDragClosure("beetstra", cp);
    // Across and along the fibre alike, with the slip's magnitude: w = (3, 4) mm/s.
    const double n = 0.65, w = 5e-3, re = n * rho * d * w / mu;
    const couple::DragCoefficients c = closure->perLength(n, 3e-3, 4e-3);
    const double expect = 3 * M_PI * mu * n * couple::Beetstra::dimensionlessDrag(n, re);
    ck.below("per-length transverse = one sphere's drag per d, relative", rel(c.transverse, expect), 1e-14);
    ck.below("per-length axial = transverse (isotropic), relative", rel(c.axial, c.transverse), 1e-15);
    // The Stokes limit: Re = 0 gives the creeping term, and tiny slips approach it.
    const double phi = 1 - n, stokes = 10 * phi / (n * n) + n * n * (1 + 1.5 * std::sqrt(phi));
    ck.below("F(n, 0) vs 10 phi/n^2 + n^2 (1 + 1.5 sqrt phi), relative", rel(couple::Beetstra::dimensionlessDrag(n, 0), stokes),
             1e-15);
    ck.below("F(n, 1e-9) vs the Stokes term, relative", rel(couple::Beetstra::dimensionlessDrag(n, 1e-9), stokes), 1e-9);
    // The uniform bed's closed form: K = mu n^2 pi d^2 / (4 (1 - n) c_t) = n d^2 / (12 (1 - n) F).
    const double U = 0.01, F = couple::Beetstra::dimensionlessDrag(n, rho * d * U / mu);
    ck.below("uniform bed K vs n d^2 / (12 (1 - n) F), relative",
             rel(couple::uniformBedPermeability(*closure, cp, n, U), n * d * d / (12 * (1 - n) * F)), 1e-13);
    const std::string names = couple::dragClosureNames();
    ck.check(names.find("beetstra") != std::string::npos, "registry lists beetstra (%g) among the closures (%g)", 1, 1);
  }
  int rc = ck.finish();
  PetscFinalize();
  return rc;
}
