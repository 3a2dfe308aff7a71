#pragma once
// The Darcy state of a medium, where a steady solve from rest starts (-flow_start darcy).
// The pressure solves L p = s, with L = -div(n^2/(beta + eps) grad p) the Brinkman Schur
// block's operator without convection (BrinkmanSchur) and s the inflow at the inlet, the
// outlet pressure and the mass source. The face velocities follow from Darcy's law with
// the same face coefficients, n_f u_f = -w_f dp/dx, so div(n u) = q holds as well as the
// pressure solve converged. Where the exchange term dominates, this is nearly the
// Brinkman solution; in clear fluid it is potential flow (what OpenFOAM's potentialFoam
// gives simpleFoam to start from). Either way the saddle-point solve starts from a state
// that already conserves mass and balances pressure against drag, instead of from rest.
#include "fvm/BrinkmanSchur.h"
#include "fvm/StaggeredAssembler.h"
#include "mesh/Grid.h"
#include <memory>
#include <petscksp.h>

namespace fvm {

class DarcyStart {
public:
  // pfmgContrast: as for the Brinkman Schur block, whose choice of inner preconditioner
  // the pressure solve takes. rtol, maxIt: its defaults (-darcy_ksp_rtol, -darcy_ksp_max_it
  // win); the options are read here, so a misspelt one is caught before any solve.
  DarcyStart(const mesh::Grid &grid, const StaggeredAssembler &asmb, double pfmgContrast, double rtol, int maxIt);
  ~DarcyStart();
  DarcyStart(const DarcyStart &) = delete;
  DarcyStart &operator=(const DarcyStart &) = delete;
  struct Result {
    bool converged = false;
    int iterations = 0; // conjugate-gradient iterations of the pressure solve
  };
  // Overwrite state ([u v w p] on the grid's DMDA) with the Darcy state of the medium
  // (ghosted, Medium::ghosted), the pressure solved by conjugate gradients to
  // ||L p - s|| <= rtol ||s||, from the x-plane-averaged solution (planeAveragedGuess).
  // If that solve fails, state is left as it was.
  // Options prefix -darcy_ (e.g. -darcy_ksp_monitor). shared: a Schur block that already
  // holds the Darcy operator for this medium (BrinkmanSchur::holdsDarcyOperator: no
  // convection, or an Oseen term too small to keep), whose L and preconditioner are then
  // used instead of new ones.
  Result compute(Vec mediumLocal, Vec state, const BrinkmanSchur *shared = nullptr) const;

private:
  struct FaceMobility;
  // p = the solution of the x-plane-summed L p = s (per plane: the sums of its x-face
  // coefficients to the next plane, of the outlet's half faces and of s; every rank's
  // whole), spread over each plane: the CG's start.
  void planeAveragedGuess(const double *face, const double *outlet, const double *source, Vec p) const;
  const mesh::Grid &grid_;
  const StaggeredAssembler &asm_;
  double pfmgContrast_;
  KSP ksp_ = nullptr; // its preconditioner is the Schur block's, set per compute
};

} // namespace fvm
