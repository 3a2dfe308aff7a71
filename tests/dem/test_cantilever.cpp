// Cantilever: clamped base, uniform lateral load per length, local damping to
// equilibrium; tip deflection within 3 % of q L^4 / (8 E I), E = k_bn L_b,
// I = pi d^4 / 64, L = clamp-centre to tip-centre distance.
#include "DemTest.h"
#include "dem/CantileverTest.h"
#include <cstdio>

using namespace dem;

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  {
    CantileverParams p;
    p.fibre.diameter = 80e-6;
    p.fibre.length = 21 * 80e-6;
    p.fibre.density = 1500;
    p.bond.normalStiffness = 1.85e11;
    p.bond.shearStiffness = 5.0e11;
    p.clampedSpheres = 1;
    CantileverResult r = runCantilever(PETSC_COMM_WORLD, p);
    if (demtest::rank() == 0)
      std::printf("L = %.4g m, q = %.4g N/m, E = %.4g Pa, %ld steps, dt %.3g, converged %d\n", r.length,
                  r.loadPerLength, r.E, r.steps, r.dt, (int)r.converged);
    demtest::checkTrue("cantilever reached static equilibrium", r.converged);
    demtest::checkRel("tip deflection vs Euler-Bernoulli qL^4/(8EI)", r.tipDeflection, r.beamTheoryDeflection, 3e-2);
  }
  const int rc = demtest::finish();
  PetscFinalize();
  return rc;
}
