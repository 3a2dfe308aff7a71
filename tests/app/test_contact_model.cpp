// The contact model chosen from the input: -contact_model linear_spring_dashpot with its
// options, read by app::readContactParams, drives a sphere into the x = 0 wall (walls
// use the system's model). Analytic: restitution e exactly, contact duration
// pi / (w0 sqrt(1 - beta^2)), w0 = sqrt(k_n / m) (m* = m against a wall). An unknown
// model name is refused by the option reader.
#include "../dem/DemTest.h"
#include "app/DemOptions.h"
#include "dem/DemSystem.h"
#include "mesh/Decomposition.h"
#include <cmath>

namespace {

struct Bounce {
  double restitution = 0, duration = 0;
};

// One sphere of radius r at speed v towards the wall, stepped until it leaves.
Bounce wallBounce(const dem::ContactParams &cp, double r, double rho, double v, double dt) {
  const double L = 20 * r;
  auto dec = mesh::Decomposition::balanced(PETSC_COMM_SELF, {L, L, L}, {false, false, false}, {2, 2, 2});
  dem::DemConfig cfg;
  cfg.bonds = false;
  cfg.contacts = true;
  cfg.contact = cp;
  cfg.walls[0] = true;
  dem::DemSystem sys(dec, cfg);
  dem::ParticleInit p;
  p.radius = r;
  p.density = rho;
  p.gid = 0;
  p.x = {1.01 * r, L / 2, L / 2};
  p.v = {-v, 0, 0};
  sys.addParticle(p);
  sys.setup(dt);
  const dem::Particles &P = sys.particles();
  Bounce b;
  double tIn = -1, gapPrev = P.x[0].x - r, tPrev = 0;
  while (sys.time() < 1.0) {
    sys.step();
    const double gap = P.x[0].x - r, t = sys.time();
    const double tCross = tPrev + (t - tPrev) * gapPrev / (gapPrev - gap); // where the gap is zero
    if (tIn < 0 && gap < 0) tIn = tCross;
    if (tIn >= 0 && gap >= 0) {
      b.duration = tCross - tIn;
      b.restitution = P.v[0].x / v;
      break;
    }
    gapPrev = gap;
    tPrev = t;
  }
  return b;
}

} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  {
    PetscOptionsSetValue(nullptr, "-contact_model", "linear_spring_dashpot");
    PetscOptionsSetValue(nullptr, "-contact_normal_stiffness", "50");
    PetscOptionsSetValue(nullptr, "-contact_restitution", "0.6");
    app::OptionReader opt;
    const dem::ContactParams cp = app::readContactParams(opt);
    demtest::checkTrue("the input chose the linear spring-dashpot", cp.model == "linear_spring_dashpot");
    const double r = 40e-6, rho = 1500, m = rho * 4.0 / 3.0 * M_PI * r * r * r;
    const double le = std::log(0.6), beta = le / std::sqrt(le * le + M_PI * M_PI);
    const double tc = M_PI / (std::sqrt(cp.normalStiffness / m) * std::sqrt(1 - beta * beta));
    const Bounce b = wallBounce(cp, r, rho, 0.05, tc / 5000);
    demtest::checkRel("linear wall e=0.6 from the input: restitution", b.restitution, 0.6, 2e-3);
    demtest::checkRel("linear wall e=0.6 from the input: contact duration", b.duration, tc, 2e-3);

    PetscOptionsSetValue(nullptr, "-contact_model", "no_such_model");
    bool refused = false;
    try {
      app::OptionReader bad;
      app::readContactParams(bad);
    } catch (const std::exception &) {
      refused = true;
    }
    demtest::checkTrue("an unknown -contact_model is refused", refused);
  }
  const int rc = demtest::finish();
  PetscFinalize();
  return rc;
}
