#pragma once
// The coupled step, one object every coupled scene uses (docs/coupling.md):
//   voidFraction  porosity from the particles' solid (steady for a fixed bed; a
//                 transient update also gives the mass source -dn/dt)
//   sampleForces  the fluid at the particles (the void fraction's footprints: with
//                 the kernel method, averaged over the coupling filter's width) and
//                 the forces on them (drag from the registered closure, eq. 10-12)
//   deposit       the drag's reaction into the medium: beta, beta U_p, explicit part
//   freeze        the drag and the other forces kept in each particle for the DEM
//                 sub-steps (couple::FrozenCoupling, fields couple adds to the particles),
//                 whose force() relaxes the drag exactly over each step
// A fixed bed in a steady solve runs sampleForces + deposit before every Picard
// iteration (attachSteady); a transient scene calls the four in its step.
#include "couple/ExchangeDeposition.h"
#include "couple/FluidForces.h"
#include "couple/Interpolation.h"
#include "couple/VoidFraction.h"
#include "dem/Particles.h"
#include "fvm/FlowDiagnostics.h"
#include "fvm/FlowSolver.h"
#include <memory>
#include <string>

namespace couple {

struct CouplerSettings {
  VoidFractionParams voidFraction; // the footprints (the kernel method: the coupling filter)
  FluidForceParams forces;
  std::string closure = "difelice"; // -drag_closure
  DragClosureParams closureParams;
};

// The coupling state each owned particle carries between fluid steps, as fields couple
// adds to dem::Particles (they migrate with the particle and go to checkpoints): the
// drag coefficients across and along the axis as one DEM step relaxes them (kg/s), the
// axis, the fluid velocity the drag relaxes towards, the explicit force. A view holds
// P's fields as they are: make one after P last changed size.
class FrozenCoupling {
public:
  // Adds the fields to P (idempotent); before particles are restored from a checkpoint
  // so their records hold them.
  static void addFields(dem::Particles &P);
  // The fields of P (added if absent).
  explicit FrozenCoupling(dem::Particles &P);
  // The force on local particle i in a DEM step: the frozen drag against the
  // particle's current velocity, plus the explicit forces.
  dem::V3 force(const dem::Particles &P, int i) const {
    const double ct = coef_[i], ca = coefAxial_[i];
    const dem::V3 w = vel_[i] - P.v[i], t = axis_[i];
    return ct * w + ((ca - ct) * dot(w, t)) * t + force_[i];
  }
  // The explicit part (every force but the drag) of particle i.
  const dem::V3 &explicitForce(int i) const { return force_[i]; }

private:
  friend class Coupler;
  double *coef_, *coefAxial_;
  dem::V3 *axis_, *vel_, *force_;
};

// The owned particles of a DEM system (axes: one per particle, or null).
ParticleView viewOf(const dem::Particles &P, const std::vector<dem::V3> *axes = nullptr);

class Coupler {
public:
  // Throws std::invalid_argument for an unknown closure or bad settings.
  Coupler(const mesh::Grid &grid, const CouplerSettings &settings);

  // Collective.
  VoidFractionReport voidFraction(const ParticleView &p, fvm::Medium &medium,
                                  PorosityUpdate update = PorosityUpdate::Steady, double dt = 0);
  // Collective; p: the particles of the last voidFraction, in the same order.
  const ParticleForces &sampleForces(const ParticleView &p, const fvm::FlowSolver &solver, const fvm::Medium &medium);
  // Collective: the reaction of the last forces into the medium (kBeta, kBetaUp, kForce).
  ExchangeReport deposit(const ParticleView &p, fvm::Medium &medium);
  // A fixed bed in a steady solve: sampleForces + deposit before each Picard iteration,
  // inside the log stage. p must stay valid while the solver runs.
  void attachSteady(fvm::FlowSolver &solver, const ParticleView &p, PetscLogStage stage);

  // The last forces into P's FrozenCoupling (P: the particles of the last
  // sampleForces), the drag coefficients relaxed exactly over one DEM step of dt:
  // m/dt (1 - exp(-c dt/m)), stable for any response time; computed here once per
  // fluid step, not in every DEM step.
  void freeze(dem::Particles &P, double dt) const;

  const ParticleForces &forces() const { return pf_; }
  const VoidFraction &voidFractionObject() const { return vf_; }
  const DragClosure *closure() const { return forces_.closure(); }
  const CouplerSettings &settings() const { return set_; }
  double particleSeconds() const { return particleSeconds_; } // in the per-particle work (no communication)

private:
  const mesh::Grid &grid_;
  CouplerSettings set_;
  VoidFraction vf_;
  Interpolation interp_;
  ExchangeDeposition exchange_;
  FluidForces forces_;
  fvm::CellFields cells_;
  ParticleForces pf_;
  std::vector<FluidSample> samples_;
  double particleSeconds_ = 0;
};

} // namespace couple
