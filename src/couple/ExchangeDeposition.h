#pragma once
// Momentum exchange into the fluid (seed eq. 5): each particle's semi-implicit
// coefficient c, c Up and explicit force on the fluid go into the cells of its
// footprint with the void-fraction weights, per volume:
//   beta_b   = sum_i w_ib c_i / V_b            -> Medium kBeta
//   betaUp_b = sum_i w_ib c_i Up_i / V_b       -> Medium kBetaUp (3)
//   f_b      = sum_i w_ib Ffluid_i / V_b       -> Medium kForce (3)
// so the fluid's source beta (Up - u) + f is the reaction of the particles' drag.
// One dof=7 ghosted Vec, one DMLocalToGlobal(ADD_VALUES).
#include "couple/Footprint.h"
#include "couple/GhostDeposit.h"
#include "fvm/Medium.h"

namespace couple {

struct ExchangeReport {
  // Global integrals over the cells: sum_b V_b beta_b, sum_b V_b betaUp_b, sum_b V_b f_b.
  double beta = 0, betaUp[3] = {0, 0, 0}, force[3] = {0, 0, 0};
};

class ExchangeDeposition {
public:
  // reach: ghost cells the footprints reach (VoidFraction::reach).
  explicit ExchangeDeposition(const mesh::Grid &grid, int reach = 1);
  // Collective. fp: footprints of the n owned particles (VoidFraction::footprints());
  // c: n coefficients, up: 3n particle velocities, fluidForce: 3n explicit forces on
  // the fluid (may be null). Overwrites kBeta, kBetaUp, kForce of the medium.
  ExchangeReport deposit(const Footprints &fp, const double *c, const double *up, const double *fluidForce,
                         fvm::Medium &medium);
  Vec global() const { return dep_.global(); } // dof=7: beta, betaUp(3), f(3)

private:
  const mesh::Grid &grid_;
  GhostDeposit dep_;
};

} // namespace couple
