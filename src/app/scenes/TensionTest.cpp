#include "app/scenes/TensionTest.h"
#include "dem/TimeStep.h"
#include "mesh/Decomposition.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace app {
using namespace dem; // the drivers speak the DEM's types

TensionResult runTension(MPI_Comm comm, const TensionParams &p) {
  TensionResult res;
  const FibreSpec &f = p.fibre;
  const FibreChain chain = fibreChain(comm, p, p.gripSpheres);
  const int n = chain.spheres, g = chain.held;
  if (n < 2 * g + 1) throw std::invalid_argument("tension test: fibre too short for its grips");
  const double d = chain.d, s = chain.spacing, lambda = chain.lambda;
  res.gaugeLength = (n - 2 * g + 1) * s;
  res.area = M_PI * d * d / 4;
  res.expectedModulus = p.bond.normalStiffness * s * lambda * lambda;
  const double sigmaT = p.bond.tensileStrength;
  const bool breakable = std::isfinite(sigmaT) && sigmaT < 1e299;
  res.expectedStrength = breakable ? sigmaT * lambda * lambda : 0.0;
  const double breakStrain = breakable ? res.expectedStrength / res.expectedModulus : 0.0;
  double maxStrain = p.maxStrain > 0 ? p.maxStrain : (breakStrain > 0 ? 3 * breakStrain : 0.01);
  // Axial wave speed of the chain: one bond per interior sphere mass.
  const double m = f.density * segmentVolume(f, n / 2);
  const double kAxial = p.bond.normalStiffness * M_PI * std::pow(p.bond.radiusRatio * 0.5 * d, 2);
  const double c = s * std::sqrt(kAxial / m);
  const double refStrain = breakStrain > 0 ? breakStrain : maxStrain;
  res.strainRate = p.strainRate > 0 ? p.strainRate : refStrain / (p.transitsToBreak * res.gaugeLength / c);
  const double vPull = res.strainRate * res.gaugeLength;

  const double zTop = (n - 1) * s * (1 + 2 * maxStrain) + 2 * d;
  const mesh::Vec3 box{4 * d, 4 * d, zTop};
  DemConfig cfg = fibreTestConfig(p);
  cfg.breakage = true;
  const mesh::Decomposition dec = chain.decomposition(comm, box); // the system keeps a reference
  DemSystem sys(dec, cfg);
  FibreSpec fs = f;
  fs.ends = EndCondition::Free;
  addFibre(sys, fs, 2 * d, 2 * d, 0.0, 0, 0, [&](int k, int nn, ParticleInit &q) {
    if (k < g) q.flags = Clamped;
    if (k >= nn - g) {
      q.flags = Prescribed | FixRot;
      q.vpres = {0, 0, vPull};
    }
  });
  sys.setup(p.dt);
  res.dt = sys.timeStep();
  res.criticalDt = sys.criticalTimeStep();

  auto reaction = [&]() {
    // Axial force the fixed grip takes (positive in tension).
    double l = 0, gsum;
    const Particles &P = sys.particles();
    for (int i = 0; i < P.nlocal; ++i)
      if (P.gid[i] < g) l += P.f[i].z;
    sys::petscCheck(MPI_Allreduce(&l, &gsum, 1, MPI_DOUBLE, MPI_SUM, comm), "MPI_Allreduce");
    return gsum;
  };
  {
    // The pull must be resolved in time (the curve needs steps before the break), and
    // the run must end.
    const double toRef = refStrain / (res.strainRate * res.dt);
    char b[300];
    if (!(toRef >= kMinStepsToBreak)) {
      std::snprintf(b, sizeof b,
                    "-tension_strain_rate %.4g 1/s reaches the strain %.4g in %.3g DEM steps: at least %.0f "
                    "(-tension_strain_rate <= %.4g 1/s with this DEM step, %.4g s)",
                    res.strainRate, refStrain, toRef, kMinStepsToBreak, refStrain / (kMinStepsToBreak * res.dt), res.dt);
      throw std::invalid_argument(b);
    }
    std::snprintf(b, sizeof b, "-tension_strain_rate %.4g 1/s (to the strain %.4g)", res.strainRate, maxStrain);
    const std::string e = stepCountError(b, maxStrain / (res.strainRate * res.dt), res.dt);
    if (!e.empty()) throw std::invalid_argument(e);
  }
  const double sampleStrain = refStrain / std::max(1, p.samples);
  const long sampleEvery = std::max(1L, (long)std::lround(sampleStrain / (res.strainRate * res.dt)));
  const long maxSteps = (long)std::ceil(maxStrain / (res.strainRate * res.dt));
  long stopAt = maxSteps;
  for (long st = 1; st <= stopAt; ++st) {
    sys.step();
    if (!res.broke) {
      int b = sys.brokenBonds().empty() ? 0 : 1, gb;
      sys::petscCheck(MPI_Allreduce(&b, &gb, 1, MPI_INT, MPI_MAX, comm), "MPI_Allreduce");
      if (gb) {
        res.broke = true;
        res.breakStep = st;
        res.strainAtBreak = res.strainRate * sys.time();
        stopAt = std::min(maxSteps, st + (long)std::ceil(p.postBreakStrain * res.strainAtBreak / (res.strainRate * res.dt)));
      }
    }
    if (st % sampleEvery == 0 || st == stopAt || st == res.breakStep || st + 1 == res.breakStep) {
      const double stress = reaction() / res.area;
      res.curve.push_back({res.strainRate * sys.time(), stress});
    }
  }
  res.steps = stopAt;
  for (const auto &c2 : res.curve) res.tensileStrength = std::max(res.tensileStrength, c2.stress);
  res.stressAfterBreak = res.curve.empty() ? 0 : res.curve.back().stress;
  // Modulus: least squares over the loading branch between 10 % and 90 % of the peak.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int cnt = 0;
  for (const auto &c2 : res.curve) {
    if (res.broke && c2.strain >= res.strainAtBreak) break;
    if (c2.stress < 0.1 * res.tensileStrength || c2.stress > 0.9 * res.tensileStrength) continue;
    sx += c2.strain; sy += c2.stress; sxx += c2.strain * c2.strain; sxy += c2.strain * c2.stress;
    ++cnt;
  }
  if (cnt >= 2) res.youngsModulus = (cnt * sxy - sx * sy) / (cnt * sxx - sx * sx);
  return res;
}

} // namespace app
