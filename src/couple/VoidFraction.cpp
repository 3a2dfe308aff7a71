#include "couple/VoidFraction.h"
#include "dem/Particles.h"
#include <algorithm>
#include <stdexcept>

namespace couple {

VoidFraction::VoidFraction(const mesh::Grid &grid, const VoidFractionParams &params)
    : grid_(grid), params_(params), builder_(grid, params.method), dep_(grid, 1) {
  if (!(params.porosityFloor > 0 && params.porosityFloor < 1))
    throw std::invalid_argument("-couple_porosity_floor must lie in (0, 1)");
}

VoidFractionReport VoidFraction::compute(const dem::Particles &P, fvm::Medium &medium, PorosityUpdate update,
                                         double dt) {
  // dem::V3 is three packed doubles, so the position array is 3n doubles.
  static_assert(sizeof(dem::V3) == 3 * sizeof(double), "V3 must be packed");
  return compute(P.nlocal ? &P.x[0].x : nullptr, P.nlocal ? P.r.data() : nullptr, P.nlocal, medium, update, dt);
}

VoidFractionReport VoidFraction::compute(const double *x, const double *r, int n, fvm::Medium &medium,
                                         PorosityUpdate update, double dt) {
  MPI_Comm comm = PetscObjectComm((PetscObject)grid_.dm());
  if (update == PorosityUpdate::Transient && !(dt > 0))
    throw std::invalid_argument("transient porosity update needs a time step > 0");
  builder_.checkRadius(comm, r, n);
  builder_.build(x, r, n, fp_);

  const double vc = grid_.cellVolume();
  dep_.begin();
  for (int p = 0; p < n; ++p)
    for (int s = fp_.offset[p]; s < fp_.offset[p + 1]; ++s) {
      const CellShare &c = fp_.cells[s];
      dep_.at(c.i, c.j, c.k)[0] += c.w * fp_.volume[p] / vc;
    }
  dep_.finish();

  VoidFractionReport rep;
  double local[2] = {0, 0}; // solid volume, particle volume
  long hits = 0;
  double nmin = 1;
  for (int p = 0; p < n; ++p) local[1] += fp_.volume[p];
  const PetscScalar *s;
  VecGetArrayRead(dep_.global(), &s);
  PetscInt idx = 0;
  const double floor = params_.porosityFloor;
  medium.forEachCell([&](double, double, double, PetscScalar *v) {
    const double solid = s[idx++];
    local[0] += solid * vc;
    const double raw = 1.0 - solid;
    nmin = std::min(nmin, raw);
    double nn = raw;
    if (nn < floor) {
      nn = floor;
      ++hits;
    }
    const double prev = v[fvm::kN];
    v[fvm::kN] = nn;
    if (update == PorosityUpdate::Steady) {
      v[fvm::kNOld] = nn;
      v[fvm::kMassSource] = 0;
    } else {
      v[fvm::kNOld] = prev;
      v[fvm::kMassSource] = -(nn - prev) / dt;
    }
  });
  VecRestoreArrayRead(dep_.global(), &s);
  double global[2];
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, comm);
  MPI_Allreduce(&hits, &rep.floorHits, 1, MPI_LONG, MPI_SUM, comm);
  MPI_Allreduce(&nmin, &rep.minPorosity, 1, MPI_DOUBLE, MPI_MIN, comm);
  rep.solidVolume = global[0];
  rep.particleVolume = global[1];
  return rep;
}

} // namespace couple
