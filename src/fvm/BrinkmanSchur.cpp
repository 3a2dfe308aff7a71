#include "fvm/BrinkmanSchur.h"
#include "fvm/Boundary.h"
#include "fvm/FlowPreconditioners.h"
#include "fvm/HypreDefaults.h"
#include "sys/LargePages.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <stdexcept>
#include <vector>

namespace fvm {

BrinkmanSchur::BrinkmanSchur(const mesh::Grid &grid, const FluidProperties &fluid, double pfmgContrast)
    : grid_(grid), fluid_(fluid), eps_(fluid.viscosity / (grid.spec().length[0] * grid.spec().length[0])),
      pfmgContrast_(pfmgContrast) {
  dm1_ = grid.createCompatible(1);
  const PetscErrorCode ierr = create();
  if (ierr) release(); // a constructor that throws runs no destructor
  sys::petscCheck(ierr, "fvm::BrinkmanSchur");
}

PetscErrorCode BrinkmanSchur::create() {
  PetscFunctionBeginUser;
  PetscCall(DMDASetInterpolationType(dm1_, DMDA_Q0)); // cell-centred hierarchy for geometric MG
  PetscCall(DMSetMatType(dm1_, MATAIJ));
  PetscCall(DMCreateGlobalVector(dm1_, &diag_));
  PetscCall(VecDuplicate(diag_, &tmp_));
  PetscCall(VecDuplicate(diag_, &scale_));
  PetscCall(VecDuplicate(diag_, &unscaled_));
  PetscCall(KSPCreate(grid_.decomposition().comm(), &inner_));
  PetscCall(KSPSetOptionsPrefix(inner_, "pressure_"));
  PetscCall(KSPSetType(inner_, KSPPREONLY));
  // L and the inner PC are made at the first update, which knows L's coefficients.
  PetscFunctionReturn(0);
}

bool BrinkmanSchur::anyPeriodic() const {
  return grid_.periodic(0) || grid_.periodic(1) || grid_.periodic(2);
}

// The inner solve's PC: the user's -pressure_pc_type, else hypre PFMG (structured
// multigrid, cheaper to set up and apply than BoomerAMG) where L's coefficient is
// smooth enough for it, else BoomerAMG. PFMG's point smoothers and Galerkin
// semi-coarsening lose to AMG at coefficient jumps, PETSc 3.18's structured matrix has
// no periodic sides, and in convection-dominated flow it needs more outer iterations,
// so the solver allows it only with the Jacobi velocity block (docs/fluid.md, "Solver
// choices").
void BrinkmanSchur::chooseInnerPreconditioner(double contrast) {
  contrast_ = contrast;
  char type[64] = "";
  PetscBool given = PETSC_FALSE;
  sys::petscCheck(PetscOptionsGetString(nullptr, nullptr, "-pressure_pc_type", type, sizeof type, &given),
                  "fvm::BrinkmanSchur");
  if (given) innerPc_ = type;
  else innerPc_ = structuredAllowed_ && !anyPeriodic() && pfmgContrast_ > 0 && contrast < pfmgContrast_ ? PCPFMG : PCHYPRE;
  if (innerPc_ == PCPFMG && anyPeriodic())
    throw std::invalid_argument("-pressure_pc_type pfmg: hypre's structured matrix (PETSc 3.18) has no periodic "
                                "boundaries; use it with slip or wall sides only");
  sys::petscCheck(createInner(), "fvm::BrinkmanSchur");
}

// L's storage for the chosen inner PC, and the inner solve's options.
PetscErrorCode BrinkmanSchur::createInner() {
  MPI_Comm comm = grid_.decomposition().comm();
  PetscInt nloc;
  PC pc;
  PetscBool isMG;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(diag_, &nloc));
  if (innerPc_ == PCPFMG) {
    // A star-stencil twin of dm1_ (same ownership, so the same vectors) carries the matrix.
    const PetscInt *own[3];
    PetscInt procs[3];
    PetscCall(DMDAGetOwnershipRanges(dm1_, &own[0], &own[1], &own[2]));
    PetscCall(DMDAGetInfo(dm1_, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2], nullptr, nullptr,
                          nullptr, nullptr, nullptr, nullptr));
    const auto N = grid_.cells();
    PetscCall(DMDACreate3d(comm, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_STAR, N[0], N[1],
                           N[2], procs[0], procs[1], procs[2], 1, 1, own[0], own[1], own[2], &dmStar_));
    PetscCall(DMSetUp(dmStar_));
    PetscCall(DMSetMatType(dmStar_, MATHYPRESTRUCT));
    PetscCall(DMCreateMatrix(dmStar_, &L_));
  } else {
    // A 7-point operator, filled from CSR rows (exactly its pattern; DMCreateMatrix on
    // the BOX-stencil layout would reserve 27 per row).
    PetscCall(MatCreate(comm, &L_));
    PetscCall(MatSetSizes(L_, nloc, nloc, PETSC_DETERMINE, PETSC_DETERMINE));
    PetscCall(MatSetType(L_, MATAIJ));
  }
  PetscCall(KSPGetPC(inner_, &pc));
  PetscCall(PCSetType(pc, innerPc_.c_str()));
  {
    const HypreDefaults defaults("-pressure_", innerPc_); // in the database only while inner_ reads them
    PetscCall(KSPSetFromOptions(inner_));
  }
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCMG, &isMG));
  if (isMG) PetscCall(buildHierarchy(pc));
  PetscFunctionReturn(0);
}

// Geometric multigrid for L: cell-centred halving (PETSc 3.18's DMDA coarsening is
// vertex-based), piecewise-constant prolongation, Galerkin coarse operators. The
// coarse DMDAs get PETSc's own split, so any rank layout works; columns are mapped
// through the coarse grid's AO.
PetscErrorCode BrinkmanSchur::buildHierarchy(PC pc) {
  PetscInt levels;
  PetscFunctionBeginUser;
  PetscCall(PCMGGetLevels(pc, &levels));
  if (levels < 2) PetscFunctionReturn(0);
  MPI_Comm comm = grid_.decomposition().comm();
  mesh::Int3 fine = grid_.cells();
  DM fineDM = dm1_;
  for (PetscInt l = levels - 1; l >= 1; --l) {
    mesh::Int3 coarse{fine[0] / 2, fine[1] / 2, fine[2] / 2};
    DMBoundaryType bt[3];
    for (int d = 0; d < 3; ++d) bt[d] = grid_.periodic(d) ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE;
    DM cdm;
    PetscCall(DMDACreate3d(comm, bt[0], bt[1], bt[2], DMDA_STENCIL_STAR, coarse[0], coarse[1], coarse[2],
                           PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE, 1, 1, nullptr, nullptr, nullptr, &cdm));
    PetscCall(DMSetUp(cdm));
    PetscInt xs, ys, zs, xm, ym, zm;
    PetscCall(DMDAGetCorners(fineDM, &xs, &ys, &zs, &xm, &ym, &zm));
    std::vector<PetscInt> cols;
    cols.reserve((size_t)xm * ym * zm);
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i) cols.push_back(i / 2 + coarse[0] * (j / 2 + coarse[1] * (k / 2)));
    AO ao;
    PetscCall(DMDAGetAO(cdm, &ao));
    PetscCall(AOApplicationToPetsc(ao, (PetscInt)cols.size(), cols.data()));
    Vec cv;
    PetscCall(DMCreateGlobalVector(cdm, &cv));
    PetscInt nc;
    PetscCall(VecGetLocalSize(cv, &nc));
    PetscCall(VecDestroy(&cv));
    Mat P;
    PetscCall(MatCreateAIJ(comm, (PetscInt)cols.size(), nc, PETSC_DETERMINE, PETSC_DETERMINE, 1, nullptr, 1, nullptr, &P));
    PetscInt r0;
    PetscCall(MatGetOwnershipRange(P, &r0, nullptr));
    for (size_t r = 0; r < cols.size(); ++r) PetscCall(MatSetValue(P, r0 + (PetscInt)r, cols[r], 1.0, INSERT_VALUES));
    PetscCall(MatAssemblyBegin(P, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(P, MAT_FINAL_ASSEMBLY));
    PetscCall(PCMGSetInterpolation(pc, l, P));
    PetscCall(MatDestroy(&P));
    if (fineDM != dm1_) PetscCall(DMDestroy(&fineDM));
    fineDM = cdm;
    fine = coarse;
  }
  if (fineDM != dm1_) PetscCall(DMDestroy(&fineDM));
  PetscCall(PCMGSetGalerkin(pc, PC_MG_GALERKIN_BOTH));
  PetscFunctionReturn(0);
}

BrinkmanSchur::~BrinkmanSchur() { release(); }

void BrinkmanSchur::release() {
  KSPDestroy(&inner_);
  MatDestroy(&L_);
  VecDestroy(&diag_);
  VecDestroy(&tmp_);
  VecDestroy(&scale_);
  VecDestroy(&unscaled_);
  DMDestroy(&dm1_);
  DMDestroy(&dmStar_);
}

double BrinkmanSchur::mobility(double n1, double n2, double r1, double r2, double dt) const {
  const double n = 0.5 * (n1 + n2), rho = fluid_.density;
  // same face exchange coefficient as the operator (series resistance beta/n^2)
  double b = n * n * 0.5 * (r1 + r2);
  if (dt > 0) b += rho * n / dt;
  b += builtRate_ * rho * n; // Oseen: convection acts like a reaction rho n |u| k (FlowSolver::oseenRate)
  return n * n / (b + eps_);
}

// The Oseen reaction's largest share of a face coefficient's denominator (collective).
double BrinkmanSchur::measureOseenShare(const double *por, const double *res, double dt) const {
  if (convRate_ <= 0) return 0;
  const double rho = fluid_.density;
  PetscInt gs[3], gm[3];
  sys::petscCheck(DMDAGetGhostCorners(dm1_, &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]), "DMDAGetGhostCorners");
  const PetscInt stride[3] = {1, gm[0], gm[0] * gm[1]};
  const auto s = grid_.ownedStart(), c = grid_.ownedCount();
  const Boundary bnd(grid_);
  double share = 0;
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) {
        const PetscInt idx[3] = {i, j, k}, a = ((k - gs[2]) * gm[1] + (j - gs[1])) * gm[0] + (i - gs[0]);
        for (int d = 0; d < 3; ++d) {
          if (bnd.pressureFace(d, 1, idx[d]) != Boundary::Face::Open) continue; // a side (outlet: half face of a)
          const PetscInt b2 = a + stride[d];
          const double n = 0.5 * (por[a] + por[b2]), reaction = convRate_ * rho * n;
          double rest = n * n * 0.5 * (res[a] + res[b2]) + eps_;
          if (dt > 0) rest += rho * n / dt;
          share = std::max(share, reaction / (reaction + rest));
        }
      }
  double all = share;
  sys::petscCheck(MPI_Allreduce(&share, &all, 1, MPI_DOUBLE, MPI_MAX, grid_.decomposition().comm()), "MPI_Allreduce");
  return all;
}

void BrinkmanSchur::update(Vec mediumLocal, double dt) {
  const double mu = fluid_.viscosity;
  // Per ghosted cell (the medium's layout is dm1_'s with kMediumDof): porosity, beta and
  // the series resistance beta/n^2, so each face costs one division.
  PetscInt gs[3], gm[3];
  sys::petscCheck(DMDAGetGhostCorners(dm1_, &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]), "DMDAGetGhostCorners");
  const size_t nghost = (size_t)gm[0] * gm[1] * gm[2];
  sys::LargePageVector<double> por(nghost), res(nghost), beta(nghost);
  {
    PetscInt len;
    sys::petscCheck(VecGetLocalSize(mediumLocal, &len), "VecGetLocalSize");
    if ((size_t)len != nghost * kMediumDof) throw std::logic_error("BrinkmanSchur: the medium is not on the grid's ghosted layout");
    const PetscScalar *mv;
    sys::petscCheck(VecGetArrayRead(mediumLocal, &mv), "VecGetArrayRead");
    for (size_t g = 0; g < nghost; ++g) {
      const double n = mv[g * kMediumDof + kN];
      por[g] = n;
      beta[g] = mv[g * kMediumDof + kBeta];
      res[g] = beta[g] / (n * n);
    }
    sys::petscCheck(VecRestoreArrayRead(mediumLocal, &mv), "VecRestoreArrayRead");
  }
  // Where the Oseen reaction is under kOseenNegligible of every face coefficient, L is
  // spectrally that close to the operator without it; leaving it out then makes L the
  // Darcy operator, which the Darcy start shares: one L and PFMG set-up fewer.
  oseenShare_ = measureOseenShare(por.data(), res.data(), dt);
  builtRate_ = oseenShare_ < kOseenNegligible ? 0.0 : convRate_;
  builtDt_ = dt;
  auto local = [&](const PetscInt q[3]) { return ((q[2] - gs[2]) * gm[1] + (q[1] - gs[1])) * gm[0] + (q[0] - gs[0]); };
  auto weight = [&](PetscInt a, PetscInt b2) { return mobility(por[a], por[b2], res[a], res[b2], dt); };
  // Rows in owned (global) order, columns global and sorted: the first update creates
  // L's storage from them (no insertion); later ones overwrite the same pattern.
  ISLocalToGlobalMapping l2g;
  sys::petscCheck(DMGetLocalToGlobalMapping(dm1_, &l2g), "DMGetLocalToGlobalMapping");
  const PetscInt *globalOf; // ghosted local cell -> global index
  sys::petscCheck(ISLocalToGlobalMappingGetIndices(l2g, &globalOf), "ISLocalToGlobalMappingGetIndices");
  PetscInt nloc, rstart;
  sys::petscCheck(VecGetLocalSize(diag_, &nloc), "VecGetLocalSize");
  sys::petscCheck(VecGetOwnershipRange(diag_, &rstart, nullptr), "VecGetOwnershipRange");
  sys::LargePageVector<PetscInt> ia(nloc + 1, 0), ja, jl; // jl: the same columns, ghosted local (structured L)
  sys::LargePageVector<PetscScalar> va;
  ja.reserve((size_t)nloc * 7);
  jl.reserve((size_t)nloc * 7);
  va.reserve((size_t)nloc * 7);
  double contrast = 1; // largest ratio of two face coefficients of one cell
  PetscScalar ***dg, ***sc;
  sys::petscCheck(DMDAVecGetArray(dm1_, diag_, &dg), "DMDAVecGetArray");
  sys::petscCheck(DMDAVecGetArray(dm1_, scale_, &sc), "DMDAVecGetArray");
  double h[3] = {grid_.h(0), grid_.h(1), grid_.h(2)};
  auto s = grid_.ownedStart(), c = grid_.ownedCount();
  const Boundary bnd(grid_);
  PetscInt row = 0;
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i, ++row) {
        const PetscInt idx[3] = {i, j, k}, lc = local(idx);
        PetscInt cols[7] = {globalOf[lc]}, lcols[7] = {lc};
        PetscScalar vals[7];
        int nc = 1;
        double diag = 0, wmin = 1e300, wmax = 0;
        for (int d = 0; d < 3; ++d) {
          const double h2 = grid_.h(d) * grid_.h(d);
          for (int side = -1; side <= 1; side += 2) {
            PetscInt q[3] = {i, j, k};
            q[d] += side;
            const Boundary::Face face = bnd.pressureFace(d, side, idx[d]);
            if (face != Boundary::Face::Open) {
              if (face == Boundary::Face::Pressure) diag += 2 * weight(lc, lc) / h2; // p given at h/2
              continue; // known normal velocity: no flux
            }
            const PetscInt lq = local(q);
            const double w = weight(lc, lq) / h2;
            diag += w;
            wmin = std::min(wmin, w * h2);
            wmax = std::max(wmax, w * h2);
            lcols[nc] = lq;
            cols[nc] = globalOf[lq];
            vals[nc++] = -w;
          }
        }
        vals[0] = diag;
        if (wmax > 0) contrast = std::max(contrast, wmax / wmin);
        // sort by column; a column met twice (periodic, two cells across) adds up
        for (int a = 1; a < nc; ++a)
          for (int b = a; b > 0 && cols[b] < cols[b - 1]; --b) {
            std::swap(cols[b], cols[b - 1]);
            std::swap(lcols[b], lcols[b - 1]);
            std::swap(vals[b], vals[b - 1]);
          }
        for (int a = 0; a < nc; ++a) {
          if (a > 0 && cols[a] == cols[a - 1]) {
            va.back() += vals[a];
            continue;
          }
          ja.push_back(cols[a]);
          jl.push_back(lcols[a]);
          va.push_back(vals[a]);
        }
        ia[row + 1] = (PetscInt)ja.size();
        dg[k][j][i] = mu / por[lc];
        sc[k][j][i] = continuityScale(fluid_, h, por[lc], beta[lc], dt);
      }
  sys::petscCheck(ISLocalToGlobalMappingRestoreIndices(l2g, &globalOf), "ISLocalToGlobalMappingRestoreIndices");
  sys::petscCheck(DMDAVecRestoreArray(dm1_, diag_, &dg), "DMDAVecRestoreArray");
  sys::petscCheck(DMDAVecRestoreArray(dm1_, scale_, &sc), "DMDAVecRestoreArray");
  if (!L_) {
    double all = contrast;
    sys::petscCheck(MPI_Allreduce(&contrast, &all, 1, MPI_DOUBLE, MPI_MAX, grid_.decomposition().comm()),
                    "MPI_Allreduce");
    chooseInnerPreconditioner(all);
  }
  if (innerPc_ == PCPFMG) { // structured storage: rows by local (ghosted) index, the stencil from the columns
    PetscInt row = 0;
    for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
      for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
        for (PetscInt i = s[0]; i < s[0] + c[0]; ++i, ++row) {
          const PetscInt idx[3] = {i, j, k}, lc = local(idx);
          sys::petscCheck(MatSetValuesLocal(L_, 1, &lc, ia[row + 1] - ia[row], jl.data() + ia[row], va.data() + ia[row],
                                            INSERT_VALUES),
                          "MatSetValuesLocal");
        }
    sys::petscCheck(MatAssemblyBegin(L_, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    sys::petscCheck(MatAssemblyEnd(L_, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  } else if (!filled_) { // storage from the rows (the call that does not match L's type is a no-op)
    sys::petscCheck(MatSeqAIJSetPreallocationCSR(L_, ia.data(), ja.data(), va.data()), "MatSeqAIJSetPreallocationCSR");
    sys::petscCheck(MatMPIAIJSetPreallocationCSR(L_, ia.data(), ja.data(), va.data()), "MatMPIAIJSetPreallocationCSR");
    sys::petscCheck(MatSetOption(L_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
    filled_ = true;
  } else {
    for (PetscInt r = 0; r < nloc; ++r) {
      const PetscInt g = rstart + r;
      sys::petscCheck(MatSetValues(L_, 1, &g, ia[r + 1] - ia[r], ja.data() + ia[r], va.data() + ia[r], INSERT_VALUES),
                      "MatSetValues");
    }
    sys::petscCheck(MatAssemblyBegin(L_, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    sys::petscCheck(MatAssemblyEnd(L_, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  }
  sys::petscCheck(KSPSetOperators(inner_, L_, L_), "KSPSetOperators");
  // Set up now, not at the first application: PCMG reads its level options
  // (-pressure_mg_levels_*) here, before the run checks for unused options.
  sys::petscCheck(KSPSetUp(inner_), "KSPSetUp");
}

PetscErrorCode BrinkmanSchur::attach(PC pc) {
  PetscFunctionBeginUser;
  PetscCall(PCSetType(pc, PCBRINKMANSCHUR));
  PetscCall(PCBrinkmanSchurSetOperator(pc, this));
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
