// Undamped bonded chain vibrating (bending, stretching and twisting at once):
// total energy (translational + rotational kinetic + bond strain energy) must
// not drift: |<E>_last 10% - <E>_first 10%| / E < 1e-6 over 1e5 steps. The
// bounded O(dt^2) oscillation of velocity Verlet's energy is reported as well.
#include "DemTest.h"
#include "mesh/Decomposition.h"
#include "dem/FibreBuilder.h"
#include <algorithm>
#include <cstdio>
#include <vector>

using namespace dem;

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  {
    const double d = 80e-6;
    const int n = 10;
    auto dec = mesh::Decomposition::balanced(PETSC_COMM_WORLD, {8 * d, 8 * d, (n + 4) * d}, {false, false, false}, {4, 4, 12},
                         {1, 1, PETSC_DECIDE});
    DemConfig cfg;
    cfg.bonds = true;
    cfg.bond.normalStiffness = 1.85e11;
    cfg.bond.shearStiffness = 5.0e11;
    DemSystem sys(dec, cfg);
    FibreSpec f;
    f.diameter = d;
    f.length = n * d;
    f.ends = EndCondition::Free;
    const double v0 = 1e-3; // m/s: small amplitude (~1e-3 d) so the chain stays linear-elastic
    addFibre(sys, f, 4 * d, 4 * d, 2 * d, 0, 0, [&](int k, int nn, ParticleInit &p) {
      const double s = (double)k / (nn - 1);
      p.v = {v0 * std::cos(M_PI * s), 0.3 * v0 * std::cos(2 * M_PI * s), 0.2 * v0 * std::cos(M_PI * s)};
      p.w = {0, 0, 2 * v0 / d * std::cos(M_PI * s)};
    });
    sys.setup();
    const long steps = 100000, every = 50;
    std::vector<double> E;
    for (long s = 0; s <= steps; ++s) {
      if (s % every == 0) E.push_back(sys.energies().total());
      if (s < steps) sys.step();
    }
    const size_t w = E.size() / 10;
    double a = 0, b = 0, lo = E[0], hi = E[0];
    for (size_t k = 0; k < w; ++k) { a += E[k]; b += E[E.size() - 1 - k]; }
    for (double e : E) { lo = std::min(lo, e); hi = std::max(hi, e); }
    a /= w;
    b /= w;
    const Energies fin = sys.energies();
    if (demtest::rank() == 0)
      std::printf("E0 = %.6e J, dt = %.3g s (%.2f dt_c), final kin %.3e rot %.3e bond %.3e\n", E[0], sys.timeStep(),
                  sys.timeStep() / sys.criticalTimeStep(), fin.kinetic, fin.rotational, fin.bond);
    demtest::checkLess("bond strain energy share at the end", 0.0, fin.bond / fin.total()); // energy is exchanged
    demtest::checkLess("relative energy drift over 1e5 steps", std::fabs(b - a) / a, 1e-6);
    demtest::checkLess("relative energy oscillation (max-min)/E", (hi - lo) / a, 1e-3);
  }
  const int rc = demtest::finish();
  PetscFinalize();
  return rc;
}
