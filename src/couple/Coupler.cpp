#include "couple/Coupler.h"
#include "sys/PetscError.h"
#include <cmath>
#include <stdexcept>

namespace couple {

ParticleView viewOf(const dem::Particles &P, const std::vector<dem::V3> *axes) {
  static_assert(sizeof(dem::V3) == 3 * sizeof(double), "V3 is three packed doubles");
  ParticleView v;
  v.n = P.nlocal;
  if (!v.n) return v;
  v.x = &P.x[0].x;
  v.v = &P.v[0].x;
  v.r = P.r.data();
  v.volume = P.vol.data();
  v.segment = P.seg.data();
  if (axes && !axes->empty()) v.axis = &(*axes)[0].x;
  return v;
}

Coupler::Coupler(const mesh::Grid &grid, const CouplerSettings &s)
    : grid_(grid), set_(s), vf_(grid, s.voidFraction), interp_(grid, s.forces.viscosity, vf_.reach()),
      exchange_(grid, vf_.reach()),
      forces_(s.forces, s.forces.drag ? makeDragClosure(s.closure, s.closureParams) : nullptr, s.closureParams.diameter),
      cells_(grid) {}

VoidFractionReport Coupler::voidFraction(const ParticleView &p, fvm::Medium &medium, PorosityUpdate update, double dt) {
  return vf_.compute(p, medium, update, dt);
}

const ParticleForces &Coupler::sampleForces(const ParticleView &p, const fvm::FlowSolver &solver,
                                            const fvm::Medium &medium) {
  if (p.n != vf_.footprints().count())
    throw std::logic_error("Coupler::sampleForces: not the particles of the last void fraction");
  cells_.fill(solver.assembler(), grid_, medium, solver.state());
  interp_.update(cells_.velocity, cells_.pressure, &medium);
  const double t0 = MPI_Wtime();
  samples_.resize(p.n);
  interp_.sampleFootprint(vf_.footprints(), samples_.data());
  forces_.compute(p, samples_.data(), pf_);
  particleSeconds_ += MPI_Wtime() - t0;
  return pf_;
}

ExchangeReport Coupler::deposit(const ParticleView &p, fvm::Medium &medium) {
  std::vector<double> rest;
  const double *up = p.v;
  if (!up) {
    rest.assign(3 * (size_t)p.n, 0.0);
    up = rest.data();
  }
  return exchange_.deposit(vf_.footprints(), pf_.coefficient.data(), up, pf_.fluidExplicit.data(), medium);
}

void Coupler::attachSteady(fvm::FlowSolver &solver, const ParticleView &p, PetscLogStage stage) {
  solver.setMediumUpdate([this, &solver, p, stage](Vec, fvm::Medium &m) {
    sys::petscCheck(PetscLogStagePush(stage), "PetscLogStagePush");
    sampleForces(p, solver, m);
    deposit(p, m);
    sys::petscCheck(PetscLogStagePop(), "PetscLogStagePop");
  });
}

namespace {
const dem::FieldSpec kCoef{"coupling_coefficient", 1, dem::Carried};
const dem::FieldSpec kCoefAxial{"coupling_coefficient_axial", 1, dem::Carried};
const dem::FieldSpec kAxis{"coupling_axis", 1, dem::Carried};
const dem::FieldSpec kVel{"coupling_velocity", 1, dem::Carried};
const dem::FieldSpec kForce{"coupling_force", 1, dem::Carried};
} // namespace

void FrozenCoupling::addFields(dem::Particles &P) { FrozenCoupling{P}; }

FrozenCoupling::FrozenCoupling(dem::Particles &P)
    : coef_(P.field<double>(P.addField<double>(kCoef)).data()),
      coefAxial_(P.field<double>(P.addField<double>(kCoefAxial)).data()),
      axis_(P.field<dem::V3>(P.addField<dem::V3>(kAxis)).data()),
      vel_(P.field<dem::V3>(P.addField<dem::V3>(kVel)).data()),
      force_(P.field<dem::V3>(P.addField<dem::V3>(kForce)).data()) {}

void Coupler::freeze(dem::Particles &P, double dt) const {
  if ((size_t)P.nlocal * 3 != pf_.total.size())
    throw std::logic_error("Coupler::freeze: not the particles of the last sampleForces");
  const FrozenCoupling fc(P);
  for (int i = 0; i < P.nlocal; ++i) {
    const double m = P.m[i];
    auto relaxed = [&](double c) { return c > 0 ? m / dt * (1 - std::exp(-c * dt / m)) : 0.0; };
    fc.coef_[i] = relaxed(pf_.c[i]);
    fc.coefAxial_[i] = relaxed(pf_.cAxial[i]);
    for (int k = 0; k < 3; ++k) {
      fc.vel_[i][k] = pf_.uf[3 * i + k];
      fc.axis_[i][k] = pf_.axis[3 * i + k];
      fc.force_[i][k] = pf_.total[3 * i + k] - pf_.drag[3 * i + k];
    }
  }
}

} // namespace couple
