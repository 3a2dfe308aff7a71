// The fields file (io::writeFields, written by rank 0 through io::RankZeroH5) against
// PETSc's own parallel DMDA viewer: both files, read back, must hold every cell's value
// of a scalar and a vector field at its place ([z][y][x], then the component), and
// PETSc's VecLoad must read io::writeFields' file back exactly (the checkpoint relies
// on it), on 1, 2 and 3 ranks (so each rank's box lands in its hyperslab).
#include "io/FieldFile.h"
#include "../common/Checker.h"
#include <hdf5.h>
#include <petscdmda.h>
#include <petscviewerhdf5.h>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

using testing_common::Checker;

namespace {
const int N[3] = {7, 5, 4};
double value(PetscInt i, PetscInt j, PetscInt k, PetscInt c) { return 1000.0 * k + 100.0 * j + 10.0 * i + c + 0.25; }

DM makeDM(PetscInt dof) {
  DM dm;
  DMDACreate3d(PETSC_COMM_WORLD, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_BOX, N[0], N[1],
               N[2], PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE, dof, 1, nullptr, nullptr, nullptr, &dm);
  DMSetUp(dm);
  return dm;
}

Vec filled(DM dm, PetscInt dof) {
  Vec v;
  DMCreateGlobalVector(dm, &v);
  PetscScalar ****a;
  DMDAVecGetArrayDOF(dm, v, &a);
  PetscInt xs, ys, zs, xm, ym, zm;
  DMDAGetCorners(dm, &xs, &ys, &zs, &xm, &ym, &zm);
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i)
        for (PetscInt c = 0; c < dof; ++c) a[k][j][i][c] = value(i, j, k, c);
  DMDAVecRestoreArrayDOF(dm, v, &a);
  return v;
}

// Worst |file - value| of dataset `name` (its shape checked first; -1: wrong shape or unreadable).
double readBack(const std::string &h5, const char *name, int dof) {
  const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return -1;
  double worst = -1;
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  if (d >= 0) {
    const hid_t s = H5Dget_space(d);
    hsize_t dims[4] = {0, 0, 0, 0};
    const int nd = H5Sget_simple_extent_dims(s, dims, nullptr);
    const bool shape = nd == (dof > 1 ? 4 : 3) && dims[0] == (hsize_t)N[2] && dims[1] == (hsize_t)N[1] &&
                       dims[2] == (hsize_t)N[0] && (dof == 1 || dims[3] == (hsize_t)dof);
    if (shape) {
      std::vector<double> all((size_t)N[0] * N[1] * N[2] * dof);
      if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, all.data()) >= 0) {
        worst = 0;
        size_t e = 0;
        for (int k = 0; k < N[2]; ++k)
          for (int j = 0; j < N[1]; ++j)
            for (int i = 0; i < N[0]; ++i)
              for (int c = 0; c < dof; ++c) worst = std::max(worst, std::fabs(all[e++] - value(i, j, k, c)));
      }
    }
    H5Sclose(s);
    H5Dclose(d);
  }
  H5Fclose(f);
  return worst;
}
} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  Checker ck;
  {
    int rank, size;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    MPI_Comm_size(PETSC_COMM_WORLD, &size);
    char dir[64] = "/tmp/fibreperm_fields_XXXXXX";
    if (!rank && !mkdtemp(dir)) dir[0] = 0;
    MPI_Bcast(dir, sizeof dir, MPI_CHAR, 0, PETSC_COMM_WORLD);
    DM d1 = makeDM(1), d3 = makeDM(3);
    Vec p = filled(d1, 1), u = filled(d3, 3);
    const std::vector<io::FieldSet> fields = {{"velocity", d3, u}, {"pressure", d1, p}};
    const double L[3] = {0.7, 0.5, 0.4};
    for (const char *stem : {"fibreperm", "petsc"}) {
      const std::string base = std::string(dir) + "/" + stem;
      if (!std::strcmp(stem, "fibreperm"))
        io::writeFields(PETSC_COMM_WORLD, dir, stem, fields, L, N);
      else { // the reference: PETSc's DMDA viewer, each rank its own part through MPI-IO
        PetscViewer v;
        PetscViewerHDF5Open(PETSC_COMM_WORLD, (base + ".h5").c_str(), FILE_MODE_WRITE, &v);
        for (auto &f : fields) {
          PetscObjectSetName((PetscObject)f.v, f.name.c_str());
          VecView(f.v, v);
        }
        PetscViewerDestroy(&v);
      }
      double e[2] = {-1, -1};
      int xmf = 0;
      if (!rank) {
        e[0] = readBack(base + ".h5", "velocity", 3);
        e[1] = readBack(base + ".h5", "pressure", 1);
        xmf = access((base + ".xmf").c_str(), R_OK) == 0;
      }
      MPI_Bcast(e, 2, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
      MPI_Bcast(&xmf, 1, MPI_INT, 0, PETSC_COMM_WORLD);
      char what[128];
      std::snprintf(what, sizeof what, "%s on %d rank(s): velocity [z][y][x][3], every value at its place", stem, size);
      ck.check(e[0] == 0, (std::string(what) + " (worst error %g, -1: shape, %g)").c_str(), e[0], 0);
      std::snprintf(what, sizeof what, "%s on %d rank(s): pressure [z][y][x], every value at its place", stem, size);
      ck.check(e[1] == 0, (std::string(what) + " (worst error %g, -1: shape, %g)").c_str(), e[1], 0);
      if (!std::strcmp(stem, "fibreperm")) {
        ck.check(xmf == 1, "the XDMF file is there (%g, %g)", xmf, 1);
        // PETSc reads the file back into fresh vectors of the same DMDAs.
        PetscViewer v;
        PetscViewerHDF5Open(PETSC_COMM_WORLD, (base + ".h5").c_str(), FILE_MODE_READ, &v);
        for (auto &f : fields) {
          Vec back;
          DMCreateGlobalVector(f.dm, &back);
          PetscObjectSetName((PetscObject)back, f.name.c_str());
          const PetscErrorCode ierr = VecLoad(back, v);
          PetscReal diff = -1;
          if (!ierr) {
            VecAXPY(back, -1.0, f.v);
            VecNorm(back, NORM_INFINITY, &diff);
          }
          ck.check(!ierr && diff == 0, (f.name + ": VecLoad reads it back exactly (max difference %g, %g)").c_str(),
                   diff, 0);
          VecDestroy(&back);
        }
        PetscViewerDestroy(&v);
      }
    }
    if (!rank && dir[0]) {
      for (const char *f : {"fibreperm.h5", "fibreperm.xmf", "petsc.h5"}) unlink((std::string(dir) + "/" + f).c_str());
      rmdir(dir);
    }
    VecDestroy(&p);
    VecDestroy(&u);
    DMDestroy(&d1);
    DMDestroy(&d3);
  }
  const int rc = ck.finish();
  PetscFinalize();
  return rc;
}
