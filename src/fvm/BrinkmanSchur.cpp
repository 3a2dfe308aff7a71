#include "fvm/BrinkmanSchur.h"
#include "fvm/FlowSolver.h"
#include <algorithm>
#include <vector>

namespace fvm {

BrinkmanSchur::BrinkmanSchur(const mesh::Grid &grid, const FluidProperties &fluid) : grid_(grid), fluid_(fluid) {
  dm1_ = grid.createCompatible(1);
  DMDASetInterpolationType(dm1_, DMDA_Q0); // cell-centred hierarchy for geometric MG
  DMSetMatType(dm1_, MATAIJ);
  DMCreateGlobalVector(dm1_, &diag_);
  VecDuplicate(diag_, &tmp_);
  VecDuplicate(diag_, &scale_);
  VecDuplicate(diag_, &unscaled_);
  // L is a 7-point operator: preallocate 7 entries per row (DMCreateMatrix on the
  // BOX-stencil layout would reserve 27 and fault in four times the memory).
  PetscInt nloc;
  VecGetLocalSize(diag_, &nloc);
  MatCreateAIJ(grid.decomposition().comm(), nloc, nloc, PETSC_DETERMINE, PETSC_DETERMINE, 7, nullptr, 6, nullptr, &L_);
  ISLocalToGlobalMapping l2g;
  DMGetLocalToGlobalMapping(dm1_, &l2g);
  MatSetLocalToGlobalMapping(L_, l2g, l2g);
  PetscInt starts[3], dims[3];
  DMDAGetGhostCorners(dm1_, &starts[0], &starts[1], &starts[2], &dims[0], &dims[1], &dims[2]);
  MatSetStencil(L_, 3, dims, starts, 1); // as DMCreateMatrix does, for MatSetValuesStencil
  KSPCreate(grid.decomposition().comm(), &inner_);
  KSPSetOptionsPrefix(inner_, "pressure_");
  KSPSetType(inner_, KSPPREONLY);
  PC pc;
  KSPGetPC(inner_, &pc);
  PCSetType(pc, PCHYPRE);
  setHypreDefaults("-pressure_");
  KSPSetFromOptions(inner_);
  PetscBool isMG;
  PetscObjectTypeCompare((PetscObject)pc, PCMG, &isMG);
  if (isMG) buildHierarchy(pc);
}

// Geometric multigrid for L: cell-centred halving (PETSc 3.18's DMDA coarsening is
// vertex-based), piecewise-constant prolongation, Galerkin coarse operators. The
// coarse DMDAs get PETSc's own split, so any rank layout works; columns are mapped
// through the coarse grid's AO.
void BrinkmanSchur::buildHierarchy(PC pc) {
  PetscInt levels;
  PCMGGetLevels(pc, &levels);
  if (levels < 2) return;
  MPI_Comm comm = grid_.decomposition().comm();
  mesh::Int3 fine = grid_.cells();
  DM fineDM = dm1_;
  for (PetscInt l = levels - 1; l >= 1; --l) {
    mesh::Int3 coarse{fine[0] / 2, fine[1] / 2, fine[2] / 2};
    DMBoundaryType bt[3];
    for (int d = 0; d < 3; ++d) bt[d] = grid_.periodic(d) ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE;
    DM cdm;
    DMDACreate3d(comm, bt[0], bt[1], bt[2], DMDA_STENCIL_STAR, coarse[0], coarse[1], coarse[2], PETSC_DECIDE,
                 PETSC_DECIDE, PETSC_DECIDE, 1, 1, nullptr, nullptr, nullptr, &cdm);
    DMSetUp(cdm);
    PetscInt xs, ys, zs, xm, ym, zm;
    DMDAGetCorners(fineDM, &xs, &ys, &zs, &xm, &ym, &zm);
    std::vector<PetscInt> cols;
    cols.reserve((size_t)xm * ym * zm);
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i) cols.push_back(i / 2 + coarse[0] * (j / 2 + coarse[1] * (k / 2)));
    AO ao;
    DMDAGetAO(cdm, &ao);
    AOApplicationToPetsc(ao, (PetscInt)cols.size(), cols.data());
    Vec cv;
    DMCreateGlobalVector(cdm, &cv);
    PetscInt nc;
    VecGetLocalSize(cv, &nc);
    VecDestroy(&cv);
    Mat P;
    MatCreateAIJ(comm, (PetscInt)cols.size(), nc, PETSC_DETERMINE, PETSC_DETERMINE, 1, nullptr, 1, nullptr, &P);
    PetscInt r0;
    MatGetOwnershipRange(P, &r0, nullptr);
    for (size_t r = 0; r < cols.size(); ++r) MatSetValue(P, r0 + (PetscInt)r, cols[r], 1.0, INSERT_VALUES);
    MatAssemblyBegin(P, MAT_FINAL_ASSEMBLY);
    MatAssemblyEnd(P, MAT_FINAL_ASSEMBLY);
    PCMGSetInterpolation(pc, l, P);
    MatDestroy(&P);
    if (fineDM != dm1_) DMDestroy(&fineDM);
    fineDM = cdm;
    fine = coarse;
  }
  if (fineDM != dm1_) DMDestroy(&fineDM);
  PCMGSetGalerkin(pc, PC_MG_GALERKIN_BOTH);
}

BrinkmanSchur::~BrinkmanSchur() {
  KSPDestroy(&inner_);
  MatDestroy(&L_);
  VecDestroy(&diag_);
  VecDestroy(&tmp_);
  VecDestroy(&scale_);
  VecDestroy(&unscaled_);
  DMDestroy(&dm1_);
}

void BrinkmanSchur::update(Vec mediumLocal, double dt) {
  const auto N = grid_.cells();
  const double mu = fluid_.viscosity, rho = fluid_.density;
  const double eps = mu / (grid_.spec().length[0] * grid_.spec().length[0]);
  DM mdm;
  VecGetDM(mediumLocal, &mdm);
  const PetscScalar ****m;
  DMDAVecGetArrayDOFRead(mdm, mediumLocal, &m);
  auto cellVal = [&](PetscInt i, PetscInt j, PetscInt k, int comp) {
    PetscInt c[3] = {i, j, k};
    for (int d = 0; d < 3; ++d)
      if (!grid_.periodic(d)) c[d] = std::min(std::max(c[d], (PetscInt)0), (PetscInt)N[d] - 1);
    return m[c[2]][c[1]][c[0]][comp];
  };
  auto weight = [&](PetscInt i, PetscInt j, PetscInt k, PetscInt i2, PetscInt j2, PetscInt k2) {
    const double n1 = cellVal(i, j, k, kN), n2 = cellVal(i2, j2, k2, kN), n = 0.5 * (n1 + n2);
    // same face exchange coefficient as the operator (series resistance beta/n^2)
    double b = n * n * 0.5 * (cellVal(i, j, k, kBeta) / (n1 * n1) + cellVal(i2, j2, k2, kBeta) / (n2 * n2));
    if (dt > 0) b += rho * n / dt;
    b += convRate_ * rho * n; // Oseen: convection acts like a reaction rho n |u| k (FlowSolver::oseenRate)
    return n * n / (b + eps);
  };
  MatZeroEntries(L_);
  PetscScalar ***dg, ***sc;
  DMDAVecGetArray(dm1_, diag_, &dg);
  DMDAVecGetArray(dm1_, scale_, &sc);
  double h[3] = {grid_.h(0), grid_.h(1), grid_.h(2)};
  auto s = grid_.ownedStart(), c = grid_.ownedCount();
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) {
        MatStencil row{k, j, i, 0}, cols[7];
        PetscScalar vals[7];
        int nc = 1;
        double diag = 0;
        const PetscInt idx[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) {
          const double h2 = grid_.h(d) * grid_.h(d);
          for (int side = -1; side <= 1; side += 2) {
            PetscInt q[3] = {i, j, k};
            q[d] += side;
            const bool outside = q[d] < 0 || q[d] >= N[d];
            if (outside && !grid_.periodic(d)) {
              if (d == 0 && side > 0) diag += 2 * weight(i, j, k, i, j, k) / h2; // outlet: p given at h/2
              continue; // inlet, walls: no flux
            }
            const double w = weight(idx[0], idx[1], idx[2], q[0], q[1], q[2]) / h2;
            diag += w;
            cols[nc] = MatStencil{q[2], q[1], q[0], 0};
            vals[nc++] = -w;
          }
        }
        cols[0] = row;
        vals[0] = diag;
        MatSetValuesStencil(L_, 1, &row, nc, cols, vals, ADD_VALUES);
        dg[k][j][i] = mu / cellVal(i, j, k, kN);
        sc[k][j][i] = continuityScale(fluid_, h, cellVal(i, j, k, kN), cellVal(i, j, k, kBeta), dt);
      }
  DMDAVecRestoreArrayDOFRead(mdm, mediumLocal, &m);
  DMDAVecRestoreArray(dm1_, diag_, &dg);
  DMDAVecRestoreArray(dm1_, scale_, &sc);
  MatAssemblyBegin(L_, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(L_, MAT_FINAL_ASSEMBLY);
  KSPSetOperators(inner_, L_, L_);
  // Set up now, not at the first application: PCMG reads its level options
  // (-pressure_mg_levels_*) here, before the run checks for unused options.
  KSPSetUp(inner_);
}

void BrinkmanSchur::attach(PC pc) {
  PCSetType(pc, PCSHELL);
  PCShellSetContext(pc, this);
  PCShellSetApply(pc, apply);
  PCShellSetName(pc, "Brinkman (Cahouet-Chabard) Schur preconditioner; inner solve -pressure_");
}

PetscErrorCode BrinkmanSchur::apply(PC pc, Vec r, Vec z) {
  void *ctx;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &ctx));
  PetscCall(static_cast<BrinkmanSchur *>(ctx)->applyInverse(r, z));
  PetscFunctionReturn(0);
}

PetscErrorCode BrinkmanSchur::applyInverse(Vec r, Vec z) {
  PetscFunctionBeginUser;
  // r and z live on the pressure rows of the saddle point, laid out as the dof=1 DMDA.
  PetscCall(VecPointwiseDivide(unscaled_, r, scale_));
  PetscCall(KSPSolve(inner_, unscaled_, tmp_));
  PetscCall(VecPointwiseMult(z, diag_, unscaled_));
  PetscCall(VecAXPY(z, 1.0, tmp_));
  PetscCall(VecScale(z, -1.0));
  PetscFunctionReturn(0);
}

} // namespace fvm
