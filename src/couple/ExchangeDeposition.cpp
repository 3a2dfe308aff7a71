#include "couple/ExchangeDeposition.h"
#include "sys/PetscError.h"

namespace couple {

ExchangeDeposition::ExchangeDeposition(const mesh::Grid &grid, int reach) : grid_(grid), dep_(grid, 7, reach) {}

ExchangeReport ExchangeDeposition::deposit(const Footprints &fp, const double *c, const double *up,
                                           const double *fluidForce, fvm::Medium &medium) {
  const double vc = grid_.cellVolume();
  dep_.begin();
  for (int p = 0; p < fp.count(); ++p) {
    double q[7] = {c[p], c[p] * up[3 * p], c[p] * up[3 * p + 1], c[p] * up[3 * p + 2], 0, 0, 0};
    if (fluidForce)
      for (int d = 0; d < 3; ++d) q[4 + d] = fluidForce[3 * p + d];
    for (int s = fp.offset[p]; s < fp.offset[p + 1]; ++s) {
      const CellShare &cs = fp.cells[s];
      PetscScalar *a = dep_.at(cs.i, cs.j, cs.k);
      const double w = cs.w / vc;
      for (int m = 0; m < 7; ++m) a[m] += w * q[m];
    }
  }
  dep_.finish();

  double local[7] = {0};
  const PetscScalar *g;
  sys::petscCheck(VecGetArrayRead(dep_.global(), &g), "VecGetArrayRead");
  PetscInt idx = 0;
  medium.forEachCell([&](double, double, double, PetscScalar *v) {
    const PetscScalar *e = g + 7 * idx++;
    v[fvm::kBeta] = e[0];
    for (int d = 0; d < 3; ++d) {
      v[fvm::kBetaUp + d] = e[1 + d];
      v[fvm::kForce + d] = e[4 + d];
    }
    for (int m = 0; m < 7; ++m) local[m] += e[m] * vc;
  });
  sys::petscCheck(VecRestoreArrayRead(dep_.global(), &g), "VecRestoreArrayRead");
  double tot[7];
  sys::petscCheck(MPI_Allreduce(local, tot, 7, MPI_DOUBLE, MPI_SUM, PetscObjectComm((PetscObject)grid_.dm())),
                  "MPI_Allreduce");
  ExchangeReport r;
  r.beta = tot[0];
  for (int d = 0; d < 3; ++d) {
    r.betaUp[d] = tot[1 + d];
    r.force[d] = tot[4 + d];
  }
  return r;
}

} // namespace couple
