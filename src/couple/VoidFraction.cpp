#include "couple/VoidFraction.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <stdexcept>

namespace couple {

VoidFraction::VoidFraction(const mesh::Grid &grid, const VoidFractionParams &params)
    : grid_(grid), params_(params), builder_(grid, params.method, params.kernel), dep_(grid, 1, builder_.checkedReach()),
      spread_(grid, 1) {
  if (!(params.porosityFloor > 0 && params.porosityFloor < 1))
    throw std::invalid_argument("-couple_porosity_floor must lie in (0, 1)");
  sys::petscCheck(DMCreateGlobalVector(dep_.dm(), &seen_), "DMCreateGlobalVector");
}

VoidFraction::~VoidFraction() { VecDestroy(&seen_); }

void VoidFraction::applyFloor(VoidFractionReport &rep) {
  MPI_Comm comm = PetscObjectComm((PetscObject)grid_.dm());
  const double cap = 1.0 - params_.porosityFloor, vc = grid_.cellVolume();
  // Excess below 1e-12 of a cell stays where it is: splitting round-off would
  // only pass it back and forth (nothing is dropped, so the sum is exact).
  const double capTol = cap + 1e-12;
  const auto s0 = grid_.ownedStart(), c = grid_.ownedCount();
  const auto &N = grid_.cells();
  std::vector<char> capped((size_t)c[0] * c[1] * c[2], 0);
  const int kMaxSweeps = 500;
  double moved = 0;
  int sweep = 0;
  Vec ghosted;
  sys::petscCheck(DMGetLocalVector(dep_.dm(), &ghosted), "DMGetLocalVector");
  for (;; ++sweep) {
    // Neighbours' solid as the sweep starts (the room they have below the cap).
    sys::petscCheck(DMGlobalToLocal(dep_.dm(), seen_, INSERT_VALUES, ghosted), "DMGlobalToLocal");
    const PetscScalar ***g;
    sys::petscCheck(DMDAVecGetArrayRead(dep_.dm(), ghosted, &g), "DMDAVecGetArrayRead");
    PetscScalar ***s;
    sys::petscCheck(DMDAVecGetArray(dep_.dm(), seen_, &s), "DMDAVecGetArray");
    long over = 0, overAll = 0;
    for (PetscInt k = s0[2]; k < s0[2] + c[2]; ++k)
      for (PetscInt j = s0[1]; j < s0[1] + c[1]; ++j)
        for (PetscInt i = s0[0]; i < s0[0] + c[0]; ++i) over += s[k][j][i] > capTol;
    sys::petscCheck(MPI_Allreduce(&over, &overAll, 1, MPI_LONG, MPI_SUM, comm), "MPI_Allreduce");
    if (overAll == 0 || sweep == kMaxSweeps) {
      sys::petscCheck(DMDAVecRestoreArray(dep_.dm(), seen_, &s), "DMDAVecRestoreArray");
      sys::petscCheck(DMDAVecRestoreArrayRead(dep_.dm(), ghosted, &g), "DMDAVecRestoreArrayRead");
      sys::petscCheck(DMRestoreLocalVector(dep_.dm(), &ghosted), "DMRestoreLocalVector");
      if (overAll == 0) break;
      throw std::invalid_argument("-couple_porosity_floor " + std::to_string(params_.porosityFloor) + ": " +
                                  std::to_string(overAll) + " cells still hold more solid than 1 - floor after " +
                                  std::to_string(kMaxSweeps) +
                                  " redistribution sweeps: the particles are too dense for this grid (use coarser "
                                  "cells, -couple_voidfraction exact, or a lower floor)");
    }
    spread_.begin();
    for (PetscInt k = s0[2]; k < s0[2] + c[2]; ++k)
      for (PetscInt j = s0[1]; j < s0[1] + c[1]; ++j)
        for (PetscInt i = s0[0]; i < s0[0] + c[0]; ++i) {
          if (!(s[k][j][i] > capTol)) continue;
          // Face neighbours that exist: inside the box, or across a periodic side
          // with more than one cell (a single periodic cell is its own neighbour).
          PetscInt nb[6][3];
          int nn = 0;
          const PetscInt idx[3] = {i, j, k};
          for (int d = 0; d < 3; ++d)
            for (int side = -1; side <= 1; side += 2) {
              PetscInt q[3] = {idx[0], idx[1], idx[2]};
              q[d] += side;
              if (q[d] < 0 || q[d] >= N[d]) {
                if (!grid_.periodic(d) || N[d] == 1) continue;
              }
              std::copy(q, q + 3, nb[nn++]);
            }
          if (nn == 0) continue; // a one-cell box: nothing to move to (reported below)
          // The excess goes to the neighbours in proportion to their room below the cap
          // (what does not fit stays for the next sweep); with no room anywhere, equally,
          // so it still spreads outwards.
          const double e = s[k][j][i] - cap;
          double room[6], total = 0;
          for (int q = 0; q < nn; ++q) total += room[q] = std::max(0.0, cap - g[nb[q][2]][nb[q][1]][nb[q][0]]);
          const double give = total > 0 ? std::min(e, total) : e;
          s[k][j][i] -= give;
          moved += give * vc;
          capped[((size_t)(k - s0[2]) * c[1] + (j - s0[1])) * c[0] + (i - s0[0])] = 1;
          for (int q = 0; q < nn; ++q)
            *spread_.at(nb[q][0], nb[q][1], nb[q][2]) += total > 0 ? give * room[q] / total : give / nn;
        }
    sys::petscCheck(DMDAVecRestoreArray(dep_.dm(), seen_, &s), "DMDAVecRestoreArray");
    sys::petscCheck(DMDAVecRestoreArrayRead(dep_.dm(), ghosted, &g), "DMDAVecRestoreArrayRead");
    spread_.finish();
    sys::petscCheck(VecAXPY(seen_, 1.0, spread_.global()), "VecAXPY");
  }
  long hits = 0;
  for (char h : capped) hits += h;
  sys::petscCheck(MPI_Allreduce(&hits, &rep.floorHits, 1, MPI_LONG, MPI_SUM, comm), "MPI_Allreduce");
  sys::petscCheck(MPI_Allreduce(&moved, &rep.floorMoved, 1, MPI_DOUBLE, MPI_SUM, comm), "MPI_Allreduce");
  rep.floorSweeps = sweep;
}

VoidFractionReport VoidFraction::compute(const double *x, const double *r, int n, fvm::Medium &medium,
                                         PorosityUpdate update, double dt) {
  ParticleView p;
  p.n = n;
  p.x = x;
  p.r = r;
  return compute(p, medium, update, dt);
}

VoidFractionReport VoidFraction::compute(const ParticleView &pv, fvm::Medium &medium, PorosityUpdate update,
                                         double dt) {
  MPI_Comm comm = PetscObjectComm((PetscObject)grid_.dm());
  if (update == PorosityUpdate::Transient && !(dt > 0))
    throw std::invalid_argument("transient porosity update needs a time step > 0");
  const int n = pv.n;
  builder_.checkRadius(comm, pv.r, n);
  builder_.build(pv.x, pv.r, pv.volume, n, fp_);

  const double vc = grid_.cellVolume();
  dep_.begin();
  for (int p = 0; p < n; ++p)
    for (int s = fp_.offset[p]; s < fp_.offset[p + 1]; ++s) {
      const CellShare &c = fp_.cells[s];
      dep_.at(c.i, c.j, c.k)[0] += c.w * fp_.volume[p] / vc;
    }
  dep_.finish();

  VoidFractionReport rep;
  sys::petscCheck(VecCopy(dep_.global(), seen_), "VecCopy");
  applyFloor(rep);
  double local[2] = {0, 0}; // solid volume the fluid sees, particle volume
  double nmin = 1;
  for (int p = 0; p < n; ++p) local[1] += fp_.volume[p];
  const PetscScalar *s, *raw;
  sys::petscCheck(VecGetArrayRead(seen_, &s), "VecGetArrayRead");
  sys::petscCheck(VecGetArrayRead(dep_.global(), &raw), "VecGetArrayRead");
  PetscInt idx = 0;
  medium.forEachCell([&](double, double, double, PetscScalar *v) {
    nmin = std::min(nmin, 1.0 - raw[idx]);
    const double solid = s[idx++];
    local[0] += solid * vc;
    const double nn = 1.0 - solid;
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
  sys::petscCheck(VecRestoreArrayRead(dep_.global(), &raw), "VecRestoreArrayRead");
  sys::petscCheck(VecRestoreArrayRead(seen_, &s), "VecRestoreArrayRead");
  double global[2];
  sys::petscCheck(MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, comm), "MPI_Allreduce");
  sys::petscCheck(MPI_Allreduce(&nmin, &rep.minPorosity, 1, MPI_DOUBLE, MPI_MIN, comm), "MPI_Allreduce");
  rep.solidVolume = global[0];
  rep.particleVolume = global[1];
  return rep;
}

} // namespace couple
