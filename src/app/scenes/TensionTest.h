#pragma once
// Tension test (seed Fig. 1): one fibre along z, bottom grip fixed, top grip
// pulled at a constant strain rate until a bond breaks, no fluid.
//   gauge length L0 = centre distance between the innermost grip spheres
//   strain  = (displacement of the top grip) / L0
//   stress  = F / (pi d^2 / 4), F = axial reaction at the fixed grip
// A bond of radius R = lambda r is a spring k_bn pi R^2 per length L_b, so over the
// fibre section the chain's modulus is E = k_bn L_b lambda^2, and it fails brittle
// when the bond stress F / (pi R^2) reaches sigma_t: at a fibre stress sigma_t lambda^2.
#include "app/scenes/FibreTest.h"
#include <vector>

namespace app {

// The fewest DEM steps a pull may take to the break strain (the curve is sampled on them).
constexpr double kMinStepsToBreak = 100;

struct TensionParams : FibreTestParams {
  double strainRate = 0;    // 1/s; <= 0: quasi-static auto (break after ~transitsToBreak axial wave transits)
  double transitsToBreak = 200;
  double maxStrain = 0;     // stop if unbroken; <= 0: 3x the expected break strain (0.01 if unbreakable)
  double postBreakStrain = 0.25; // keep pulling for this fraction of the break strain after failure
  int gripSpheres = 1;      // spheres held at each end
  int samples = 400;        // stress-strain samples up to the expected break strain
};

struct StressStrainSample {
  double strain, stress;
};

struct TensionResult {
  std::vector<StressStrainSample> curve;
  double youngsModulus = 0;   // least-squares slope over 10..90 % of the peak stress
  double tensileStrength = 0; // peak stress
  double strainAtBreak = 0;   // strain at the step the first bond broke
  double stressAfterBreak = 0; // stress at the end of the run
  bool broke = false;
  long breakStep = -1, steps = 0;
  double expectedModulus = 0; // k_bn L_b lambda^2
  double expectedStrength = 0; // sigma_t lambda^2 (fibre section)
  double gaugeLength = 0, area = 0, dt = 0, criticalDt = 0, strainRate = 0;
};

// Collective on comm; the fibre is split along z over the ranks.
TensionResult runTension(MPI_Comm comm, const TensionParams &p);

} // namespace app
