#pragma once
// Finite-volume discretisation of the locally averaged incompressible
// Navier-Stokes equations (seed eq. 3-4, Model A) on a MAC grid:
//
//   rho d(n u)/dt + rho div(n u u) = -n grad p + div(n mu grad u) + beta (Up - u) + f
//   div(n u) = q
//
// u is the interstitial velocity; n u the superficial one. Storage on the dof=4
// DMDA: cell (i,j,k) holds u on its +x face, v on its +y face, w on its +z face
// and p at its centre. The inlet face x=0 is prescribed, so it needs no storage;
// the outlet face x=Lx is the +x face of the last cell and gets a half control
// volume. Wall-normal faces at y=Ly / z=Lz hold a decoupled dummy (value 0).
// Rows are written so that the Stokes part is symmetric: [A B^T; B 0].
#include "fvm/FlowProblem.h"
#include "mesh/Grid.h"
#include "fvm/MatrixStorage.h"
#include "sys/LargePages.h"
#include <petscmat.h>
#include <vector>

namespace fvm {

struct AssemblyState {
  Vec mediumLocal = nullptr;  // ghosted Medium values
  Vec iterateLocal = nullptr; // ghosted state that linearises convection (Picard); null = at rest
  Vec oldLocal = nullptr;     // ghosted state at the previous time level; null in a steady solve
  double dt = 0.0;            // time step, 0 for a steady solve
};

class StaggeredAssembler {
public:
  // interiorKernel: the rows of cells away from the inlet, the outlet, periodic wraps
  // and rank edges (slip and wall sides included) come from a kernel on direct offsets
  // (most rows; docs/fluid.md, "Solver choices");
  // false: every row from the general emitter.
  // Both give the same values bit for bit (test fvm_interior_kernel).
  StaggeredAssembler(const mesh::Grid &grid, const FluidProperties &fluid, const FlowBoundary &bc,
                     bool interiorKernel = true);
  ~StaggeredAssembler();

  // Assemble A and b at state s. The first call (A null) creates A with exactly the
  // pattern the emitter produces, on arrays the assembler owns: A must be destroyed
  // before the assembler. refreshFixed: the medium or dt changed since the last
  // call, so the Fixed part (everything but convection and the old time level) is
  // re-emitted; otherwise only the Variable part is, and added to the stored Fixed values.
  void assemble(Mat &A, Vec b, const AssemblyState &s, bool refreshFixed);
  // Row sets of the velocity and pressure unknowns (owned, global numbering).
  IS velocityRows() const { return isU_; }
  IS pressureRows() const { return isP_; }
  // Known inlet interstitial velocity at boundary cell (j,k) given the porosity there.
  double inletVelocity(PetscInt j, PetscInt k, double n) const;
  // Rows the interior kernel gave at the last assembly, on this rank.
  PetscInt interiorRows() const { return interiorRows_; }
  const FluidProperties &fluid() const { return fluid_; }
  const FlowBoundary &boundary() const { return bc_; }

private:
  enum EmitParts { kEmitVariable, kEmitAll };
  template <class Sink> void emit(Sink &sink, const AssemblyState &s, EmitParts parts) const;
  void createAndAssemble(Mat &A, Vec b, const AssemblyState &s);
  const mesh::Grid &grid_;
  FluidProperties fluid_;
  FlowBoundary bc_;
  // From the first assembly. The general emitter's rows, g-th in emission order (the
  // same at every assembly): its emitted Fixed (p = 0) and Variable (p = 1) terms land
  // at slot_[p][genSlotStart_[p][g] .. genSlotStart_[p][g+1]) (indices into the row,
  // whose values are in sorted global column order); fixedVals_[genFixedStart_[g] ..
  // genFixedStart_[g+1]) and genFixedRhs_[g] are its Fixed part at the last refresh
  // (the kernel re-emits its rows' Fixed part instead, so nothing is stored per kernel
  // row).
  sys::LargePageVector<PetscInt> genFixedStart_;
  sys::LargePageVector<unsigned char> slot_[2];
  sys::LargePageVector<PetscInt> genSlotStart_[2];
  sys::LargePageVector<PetscScalar> fixedVals_, genFixedRhs_;
  MatrixStorage store_; // the matrix's own arrays (freed with the assembler, after the matrix)
  PetscInt rowStart_ = 0;
  bool interiorKernel_ = true;
  mutable PetscInt interiorRows_ = 0;
  IS isU_ = nullptr, isP_ = nullptr;
};

} // namespace fvm
