// Tension test: modulus k_bn L_b lambda^2 and tensile strength sigma_t lambda^2
// (over the fibre section) within 1 %, brittle failure at the strength (load
// drops to ~0 after the break), at bond radius ratios lambda = 1 and 0.5. Runs on
// any number of ranks (fibre split along z).
#include "DemTest.h"
#include "app/scenes/TensionTest.h"
#include <cstdio>

using namespace dem;
using namespace app;

static void one(const char *name, double kbn, double kbs, double sigmaT, int n, int grips, double lambda = 1.0) {
  TensionParams p;
  p.fibre.diameter = 80e-6;
  p.fibre.length = n * 80e-6;
  p.fibre.density = 1500;
  p.bond.normalStiffness = kbn;
  p.bond.shearStiffness = kbs;
  p.bond.radiusRatio = lambda;
  p.bond.tensileStrength = sigmaT;
  p.bond.shearStrength = 1e300;
  p.gripSpheres = grips;
  TensionResult r = runTension(PETSC_COMM_WORLD, p);
  if (demtest::rank() == 0)
    std::printf("[%s] %zu samples, %ld steps, dt %.3g (critical %.3g), strain rate %.3g 1/s, break step %ld\n", name,
                r.curve.size(), r.steps, r.dt, r.criticalDt, r.strainRate, r.breakStep);
  char l[96];
  const double L_b = 80e-6, E = kbn * L_b * lambda * lambda, strength = sigmaT * lambda * lambda;
  std::snprintf(l, sizeof l, "[%s] reference modulus is k_bn L_b lambda^2", name);
  demtest::checkRel(l, r.expectedModulus, E, 1e-12);
  std::snprintf(l, sizeof l, "[%s] Young's modulus vs k_bn L_b lambda^2", name);
  demtest::checkRel(l, r.youngsModulus, E, 1e-2);
  std::snprintf(l, sizeof l, "[%s] tensile strength vs sigma_t lambda^2", name);
  demtest::checkRel(l, r.tensileStrength, strength, 1e-2);
  std::snprintf(l, sizeof l, "[%s] strain at break vs sigma_t/(k_bn L_b)", name);
  demtest::checkRel(l, r.strainAtBreak, sigmaT / (kbn * L_b), 1e-2);
  std::snprintf(l, sizeof l, "[%s] bond broke", name);
  demtest::checkTrue(l, r.broke);
  std::snprintf(l, sizeof l, "[%s] brittle: |stress after break| / sigma_t", name);
  demtest::checkLess(l, std::fabs(r.stressAfterBreak) / sigmaT, 1e-2);
}

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  // The seed's jute parameters (Pa/m), d = 80 um: E = k_bn d = 14.8 MPa.
  one("seed k_bn=1.85e11 k_bs=5e11", 1.85e11, 5.0e11, 3.0e5, 21, 1);
  // A stiffer, shear-softer bond with two-sphere grips.
  one("k_bn=5e11 k_bs=2e11", 5.0e11, 2.0e11, 1.0e6, 24, 2);
  // A bond half the sphere's radius: a quarter of the area.
  one("seed bonds, lambda=0.5", 1.85e11, 5.0e11, 3.0e5, 21, 1, 0.5);
  const int rc = demtest::finish();
  PetscFinalize();
  return rc;
}
