#include "couple/Interpolation.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace couple {

Interpolation::Interpolation(const mesh::Grid &grid, double viscosity, int reach)
    : grid_(grid), bnd_(grid), mu_(viscosity) {
  dmRaw_ = grid.createCompatible(5); // u, v, w, p, n
  dmF_ = grid.createCompatible(kDof, std::max(1, reach));
  sys::petscCheck(DMCreateGlobalVector(dmRaw_, &rawG_), "DMCreateGlobalVector");
  sys::petscCheck(DMCreateLocalVector(dmRaw_, &rawL_), "DMCreateLocalVector");
  sys::petscCheck(DMCreateGlobalVector(dmF_, &fG_), "DMCreateGlobalVector");
  sys::petscCheck(DMCreateLocalVector(dmF_, &fL_), "DMCreateLocalVector");
}

Interpolation::~Interpolation() {
  if (f_) DMDAVecRestoreArrayDOF(dmF_, fL_, &f_);
  VecDestroy(&rawG_);
  VecDestroy(&rawL_);
  VecDestroy(&fG_);
  VecDestroy(&fL_);
  DMDestroy(&dmRaw_);
  DMDestroy(&dmF_);
}

void Interpolation::update(Vec cellVelocity, Vec cellPressure, const fvm::Medium *medium) {
  if (f_) {
    sys::petscCheck(DMDAVecRestoreArrayDOF(dmF_, fL_, &f_), "DMDAVecRestoreArrayDOF");
    f_ = nullptr;
  }
  const auto s = grid_.ownedStart(), c = grid_.ownedCount();
  const PetscInt ncell = (PetscInt)c[0] * c[1] * c[2];
  // Owned blocks of compatible DMDAs share the i-fastest layout: interleave them.
  const PetscScalar *u, *p, *m = nullptr;
  PetscScalar *raw;
  sys::petscCheck(VecGetArrayRead(cellVelocity, &u), "VecGetArrayRead");
  sys::petscCheck(VecGetArrayRead(cellPressure, &p), "VecGetArrayRead");
  if (medium) sys::petscCheck(VecGetArrayRead(medium->global(), &m), "VecGetArrayRead");
  sys::petscCheck(VecGetArray(rawG_, &raw), "VecGetArray");
  for (PetscInt q = 0; q < ncell; ++q) {
    for (int d = 0; d < 3; ++d) raw[5 * q + d] = u[3 * q + d];
    raw[5 * q + 3] = p[q];
    raw[5 * q + 4] = m ? m[fvm::kMediumDof * q + fvm::kN] : 1.0;
  }
  sys::petscCheck(VecRestoreArray(rawG_, &raw), "VecRestoreArray");
  if (medium) sys::petscCheck(VecRestoreArrayRead(medium->global(), &m), "VecRestoreArrayRead");
  sys::petscCheck(VecRestoreArrayRead(cellPressure, &p), "VecRestoreArrayRead");
  sys::petscCheck(VecRestoreArrayRead(cellVelocity, &u), "VecRestoreArrayRead");
  sys::petscCheck(DMGlobalToLocal(dmRaw_, rawG_, INSERT_VALUES, rawL_), "DMGlobalToLocal");

  const auto N = grid_.cells();
  PetscScalar ****r, ****f;
  sys::petscCheck(DMDAVecGetArrayDOFRead(dmRaw_, rawL_, &r), "DMDAVecGetArrayDOFRead");
  sys::petscCheck(DMDAVecGetArrayDOF(dmF_, fG_, &f), "DMDAVecGetArrayDOF");
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) {
        const PetscInt ijk[3] = {i, j, k};
        PetscScalar *o = f[k][j][i];
        for (int q = 0; q < 3; ++q) o[kU + q] = r[k][j][i][q];
        o[kPor] = r[k][j][i][4];
        for (int q = 0; q < 3; ++q) o[kDivTau + q] = 0;
        for (int d = 0; d < 3; ++d) {
          const double h = grid_.h(d);
          const bool per = grid_.periodic(d);
          const bool lowSide = !per && ijk[d] == 0, highSide = !per && ijk[d] == N[d] - 1;
          auto nb = [&](int off) -> PetscScalar * {
            PetscInt a[3] = {i, j, k};
            a[d] += off;
            return r[a[2]][a[1]][a[0]];
          };
          // Pressure gradient.
          const double pc = r[k][j][i][3];
          double g;
          if (lowSide && highSide) g = 0;
          else if (lowSide) g = (nb(1)[3] - pc) / h;
          else if (highSide) g = d == 0 ? (0.0 - nb(-1)[3]) / (1.5 * h) : (pc - nb(-1)[3]) / h;
          else g = (nb(1)[3] - nb(-1)[3]) / (2 * h);
          o[kGradP + d] = g;
          // Viscous stress divergence mu Laplacian(u), mirrored neighbours at sides.
          for (int q = 0; q < 3; ++q) {
            const double uc = r[k][j][i][q];
            const double sign = d > 0 && !per ? bnd_.mirrorSign(d, q) : 1.0;
            const double um = lowSide ? sign * uc : nb(-1)[q];
            const double up = highSide ? sign * uc : nb(1)[q];
            o[kDivTau + q] += mu_ * (up - 2 * uc + um) / (h * h);
          }
        }
      }
  sys::petscCheck(DMDAVecRestoreArrayDOF(dmF_, fG_, &f), "DMDAVecRestoreArrayDOF");
  sys::petscCheck(DMDAVecRestoreArrayDOFRead(dmRaw_, rawL_, &r), "DMDAVecRestoreArrayDOFRead");
  sys::petscCheck(DMGlobalToLocal(dmF_, fG_, INSERT_VALUES, fL_), "DMGlobalToLocal");
  sys::petscCheck(DMDAVecGetArrayDOF(dmF_, fL_, &f_), "DMDAVecGetArrayDOF");
}

double Interpolation::value(PetscInt i, PetscInt j, PetscInt k, int comp) const {
  PetscInt a[3] = {i, j, k};
  double sign = 1;
  const auto N = grid_.cells();
  for (int d = 0; d < 3; ++d) {
    if (grid_.periodic(d)) continue;
    if (a[d] >= 0 && a[d] < N[d]) continue;
    a[d] = a[d] < 0 ? 0 : N[d] - 1;
    if (d > 0 && comp < 3) sign *= bnd_.mirrorSign(d, comp);
  }
  return sign * f_[a[2]][a[1]][a[0]][comp];
}

void Interpolation::sample(const double *x, int n, FluidSample *out) const {
  if (!f_) throw std::logic_error("Interpolation::sample before update()");
  for (int p = 0; p < n; ++p) {
    PetscInt i0[3];
    double t[3];
    for (int d = 0; d < 3; ++d) {
      const double s = x[3 * p + d] / grid_.h(d) - 0.5;
      i0[d] = (PetscInt)std::floor(s);
      t[d] = s - i0[d];
    }
    double acc[kDof] = {0};
    for (int c = 0; c < 8; ++c) {
      const int a = c & 1, b = (c >> 1) & 1, e = (c >> 2) & 1;
      const double w = (a ? t[0] : 1 - t[0]) * (b ? t[1] : 1 - t[1]) * (e ? t[2] : 1 - t[2]);
      for (int q = 0; q < kDof; ++q) acc[q] += w * value(i0[0] + a, i0[1] + b, i0[2] + e, q);
    }
    unpack(acc, out[p]);
  }
}

void Interpolation::unpack(const double *acc, FluidSample &o) {
  for (int d = 0; d < 3; ++d) {
    o.u[d] = acc[kU + d];
    o.gradP[d] = acc[kGradP + d];
    o.divTau[d] = acc[kDivTau + d];
  }
  o.n = acc[kPor];
}

void Interpolation::sampleFootprint(const Footprints &fp, FluidSample *out) const {
  if (!f_) throw std::logic_error("Interpolation::sampleFootprint before update()");
  for (int p = 0; p < fp.count(); ++p) {
    double a[kDof] = {0};
    for (int s = fp.offset[p]; s < fp.offset[p + 1]; ++s) {
      const CellShare &c = fp.cells[s];
      const PetscScalar *v = f_[c.k][c.j][c.i];
      for (int q = 0; q < kDof; ++q) a[q] += c.w * v[q];
    }
    unpack(a, out[p]);
  }
}

} // namespace couple
