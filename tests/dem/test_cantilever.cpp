// Cantilever: clamped base, uniform lateral load per length, local damping to
// equilibrium; tip deflection within 3 % of q L^4 / (8 E I) with the chain's
// bending stiffness E I = k_bn L_b pi R^4 / 4, R = lambda d/2 (lambda = 1 and 0.5),
// L = clamp-centre to tip-centre distance.
#include "DemTest.h"
#include "app/scenes/CantileverTest.h"
#include <cmath>
#include <cstdio>

using namespace dem;
using namespace app;

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  for (double lambda : {1.0, 0.5}) {
    CantileverParams p;
    p.fibre.diameter = 80e-6;
    p.fibre.length = 21 * 80e-6;
    p.fibre.density = 1500;
    p.bond.normalStiffness = 1.85e11;
    p.bond.shearStiffness = 5.0e11;
    p.bond.radiusRatio = lambda;
    p.clampedSpheres = 1;
    p.loadPerLength = 1e-4 * std::pow(lambda, 4); // the same beam-theory deflection for both
    CantileverResult r = runCantilever(PETSC_COMM_WORLD, p);
    if (demtest::rank() == 0)
      std::printf("lambda = %.2f: L = %.4g m, q = %.4g N/m, E = %.4g Pa, %ld steps, dt %.3g, converged %d\n", lambda,
                  r.length, r.loadPerLength, r.E, r.steps, r.dt, (int)r.converged);
    const double R = lambda * 40e-6, EI = 1.85e11 * 80e-6 * M_PI * std::pow(R, 4) / 4;
    const double theory = p.loadPerLength * std::pow(20 * 80e-6, 4) / (8 * EI);
    char l[96];
    std::snprintf(l, sizeof l, "lambda %.2f: cantilever reached static equilibrium", lambda);
    demtest::checkTrue(l, r.converged);
    std::snprintf(l, sizeof l, "lambda %.2f: reference is q L^4 / (8 k_bn L_b pi R^4/4)", lambda);
    demtest::checkRel(l, r.beamTheoryDeflection, theory, 1e-12);
    std::snprintf(l, sizeof l, "lambda %.2f: tip deflection vs Euler-Bernoulli", lambda);
    demtest::checkRel(l, r.tipDeflection, theory, 3e-2);
  }
  const int rc = demtest::finish();
  PetscFinalize();
  return rc;
}
