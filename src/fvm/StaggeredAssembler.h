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
  StaggeredAssembler(const mesh::Grid &grid, const FluidProperties &fluid, const FlowBoundary &bc);
  ~StaggeredAssembler();

  // A matrix holding exactly the pattern assemble() fills (values zero, assembled).
  Mat createMatrix() const;
  void assemble(Mat A, Vec b, const AssemblyState &s) const;
  // Row sets of the velocity and pressure unknowns (owned, global numbering).
  IS velocityRows() const { return isU_; }
  IS pressureRows() const { return isP_; }
  // Known inlet interstitial velocity at boundary cell (j,k) given the porosity there.
  double inletVelocity(PetscInt j, PetscInt k, double n) const;
  const FluidProperties &fluid() const { return fluid_; }
  const FlowBoundary &boundary() const { return bc_; }

private:
  template <class Sink> void emit(Sink &sink, const AssemblyState &s) const;
  const mesh::Grid &grid_;
  FluidProperties fluid_;
  FlowBoundary bc_;
  // The pattern, from the symbolic pass: row r's sorted global columns are
  // patternCols_[patternStart_[r] .. patternStart_[r+1]), and its emitted terms land in
  // them at termSlot_[termStart_[r] .. termStart_[r+1]) (indices into that row), so an
  // assembly accumulates each row and writes it whole with MatSetValuesRow.
  std::vector<PetscInt> patternStart_, patternCols_;
  std::vector<unsigned char> termSlot_;
  std::vector<PetscInt> termStart_;
  PetscInt rowStart_ = 0;
  IS isU_ = nullptr, isP_ = nullptr;
};

} // namespace fvm
