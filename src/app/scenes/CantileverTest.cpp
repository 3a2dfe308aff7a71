#include "app/scenes/CantileverTest.h"
#include "mesh/Decomposition.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace app {
using namespace dem; // the drivers speak the DEM's types

CantileverResult runCantilever(MPI_Comm comm, const CantileverParams &p) {
  CantileverResult res;
  const FibreSpec &f = p.fibre;
  const FibreChain chain = fibreChain(comm, p, p.clampedSpheres);
  const int n = chain.spheres, c = chain.held;
  if (n < c + 2) throw std::invalid_argument("cantilever: fibre too short for its clamp");
  const double d = chain.d, s = chain.spacing, lambda = chain.lambda;
  res.length = (n - c) * s;
  res.E = p.bond.normalStiffness * s * std::pow(lambda, 4);
  res.I = M_PI * std::pow(d, 4) / 64;
  const double L = res.length;
  res.loadPerLength = p.loadPerLength > 0 ? p.loadPerLength : 0.01 * L * 8 * res.E * res.I / std::pow(L, 4);
  const double q = res.loadPerLength;
  res.beamTheoryDeflection = q * std::pow(L, 4) / (8 * res.E * res.I);
  // The reference is the linear (small-deflection) beam, which the geometrically
  // nonlinear chain leaves as the deflection grows (docs/dem.md): larger loads are refused.
  if (!(res.beamTheoryDeflection <= kMaxCantileverDeflection * L)) {
    char b[300];
    std::snprintf(b, sizeof b,
                  "-load_per_length %.4g N/m gives a beam-theory tip deflection of %.4g m = %.3g L: the linear beam "
                  "reference holds for small deflections, at most %.2g L (-load_per_length <= %.4g N/m here)",
                  q, res.beamTheoryDeflection, res.beamTheoryDeflection / L, kMaxCantileverDeflection,
                  kMaxCantileverDeflection * L * 8 * res.E * res.I / std::pow(L, 4));
    throw std::invalid_argument(b);
  }

  const double zTop = (n - 1) * s + 3 * d;
  const mesh::Vec3 box{4 * d + 2 * res.beamTheoryDeflection, 4 * d, zTop};
  const mesh::Decomposition dec = chain.decomposition(comm, box); // the system keeps a reference
  DemSystem sys(dec, fibreTestConfig(p));
  FibreSpec fs = f;
  fs.ends = EndCondition::BottomFixed;
  fs.clampedSpheres = c;
  const double x0 = 2 * d;
  addFibre(sys, fs, x0, 2 * d, 0.0, 0, 0);
  // Lumped load, applied as a persistent external force (it migrates with the sphere).
  Particles &P = sys.particles();
  for (int i = 0; i < P.nlocal; ++i) {
    const int k = (int)P.gid[i];
    if (k < c) continue;
    const double share = (k == n - 1 && !p.uniformLumping) ? 0.5 : 1.0;
    P.fext[i] = {q * s * share, 0, 0};
  }
  sys.setup(p.dt);
  res.dt = sys.timeStep();
  res.criticalDt = sys.criticalTimeStep();
  const double fRef = q * s;
  for (long st = 1; st <= p.maxSteps; ++st) {
    sys.step();
    if (st % p.checkEvery) continue;
    // Converged when the unbalanced force is tiny compared with the load on one
    // sphere, and the kinetic energy tiny compared with the external work.
    const Particles &Q = sys.particles();
    double l[3] = {0, 0, 0}, g[3];
    for (int i = 0; i < Q.nlocal; ++i) {
      if (Q.flags[i] & FixTrans) continue;
      l[0] = std::max(l[0], norm(Q.f[i]));
      l[1] += 0.5 * Q.m[i] * norm2(Q.v[i]) + 0.5 * Q.inertia[i] * norm2(Q.w[i]);
      l[2] += dot(Q.fext[i], Q.x[i] - V3{x0, 2 * d, Q.x[i].z});
    }
    sys::petscCheck(MPI_Allreduce(&l[0], &g[0], 1, MPI_DOUBLE, MPI_MAX, comm), "MPI_Allreduce");
    sys::petscCheck(MPI_Allreduce(&l[1], &g[1], 2, MPI_DOUBLE, MPI_SUM, comm), "MPI_Allreduce");
    res.steps = st;
    if (g[0] < p.tolerance * fRef && g[2] > 0 && g[1] < p.tolerance * g[2]) {
      res.converged = true;
      break;
    }
  }
  double tip = 0, gt;
  for (int i = 0; i < P.nlocal; ++i)
    if (P.gid[i] == n - 1) tip = P.x[i].x - x0;
  sys::petscCheck(MPI_Allreduce(&tip, &gt, 1, MPI_DOUBLE, MPI_SUM, comm), "MPI_Allreduce");
  res.tipDeflection = gt;
  res.relativeError = res.tipDeflection / res.beamTheoryDeflection - 1;
  return res;
}

} // namespace app
