// Two-sphere (and sphere-wall) normal impact against analytic values:
//  Hertz, elastic: contact duration 2.87 (m*^2 / (R* E*^2 v))^(1/5)
//  Hertz, damped (Tsuji/LIGGGHTS damping): restitution = input e (the damping
//    is the calibrated form, velocity independent; Antypov & Elliott 2011)
//  linear spring-dashpot: e exact and duration pi / sqrt(k/m* - (g/2m*)^2)
#include "DemTest.h"
#include "dem/DemSystem.h"
#include "mesh/Decomposition.h"
#include <cmath>
#include <cstdio>

using namespace dem;

struct Impact {
  double restitution, duration;
};

// Head-on impact along x at relative speed v; wall = sphere hits the x=0 wall.
static Impact impact(const ContactParams &cp, double v, double dt, bool wall) {
  const double r = 40e-6, rho = 1500, L = 20 * r;
  auto dec = mesh::Decomposition::balanced(PETSC_COMM_SELF, {L, L, L}, {false, false, false}, {4, 4, 4});
  DemConfig cfg;
  cfg.bonds = false;
  cfg.contacts = true;
  cfg.contact = cp;
  cfg.walls[0] = wall;
  DemSystem sys(dec, cfg);
  const double gap = 0.02 * r;
  ParticleInit a;
  a.radius = r;
  a.density = rho;
  a.gid = 0;
  if (wall) {
    a.x = {r + gap, L / 2, L / 2};
    a.v = {-v, 0, 0};
    sys.addParticle(a);
  } else {
    a.x = {L / 2 - r - gap / 2, L / 2, L / 2};
    a.v = {v / 2, 0, 0};
    ParticleInit b = a;
    b.gid = 1;
    b.x = {L / 2 + r + gap / 2, L / 2, L / 2};
    b.v = {-v / 2, 0, 0};
    sys.addParticle(a);
    sys.addParticle(b);
  }
  sys.setup(dt);
  const Particles &P = sys.particles();
  auto sep = [&]() { // surface gap (negative: overlap)
    if (wall) return P.x[0].x - r;
    const int ia = P.gid[0] == 0 ? 0 : 1, ib = 1 - ia;
    return P.x[ib].x - P.x[ia].x - 2 * r;
  };
  auto vrel = [&]() {
    if (wall) return P.v[0].x;
    const int ia = P.gid[0] == 0 ? 0 : 1, ib = 1 - ia;
    return P.v[ib].x - P.v[ia].x;
  };
  double t0 = -1, t1 = -1, prev = sep(), tprev = 0;
  for (long s = 0; s < 10000000; ++s) {
    sys.step();
    const double g = sep(), t = sys.time();
    if (t0 < 0 && g < 0) t0 = tprev + (t - tprev) * prev / (prev - g); // interpolated first touch
    if (t0 >= 0 && g >= 0) {
      t1 = tprev + (t - tprev) * prev / (prev - g);
      break;
    }
    prev = g;
    tprev = t;
  }
  return {vrel() / -(-v), t1 - t0};
}

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  {
    const double r = 40e-6, rho = 1500, v = 0.1;
    const double m = rho * 4.0 / 3.0 * M_PI * r * r * r;
    ContactParams hz;
    hz.model = "hertz_mindlin";
    hz.youngsModulus = 5e6;
    hz.poissonRatio = 0.3;
    hz.friction = 0.5;
    const double Es = hz.youngsModulus / (2 * (1 - 0.09));
    auto hertzTime = [&](double ms, double Rs) { return 2.87 * std::pow(ms * ms / (Rs * Es * Es * v), 0.2); };
    const double tPair = hertzTime(m / 2, r / 2), tWall = hertzTime(m, r);
    const double dt = tPair / 4000;

    hz.restitution = 1.0;
    Impact e1 = impact(hz, v, dt, false);
    demtest::checkRel("Hertz elastic pair: contact duration", e1.duration, tPair, 2e-3);
    demtest::checkRel("Hertz elastic pair: restitution", e1.restitution, 1.0, 1e-4);
    Impact w1 = impact(hz, v, dt, true);
    demtest::checkRel("Hertz elastic wall: contact duration", w1.duration, tWall, 2e-3);
    for (double e : {0.5, 0.9}) {
      hz.restitution = e;
      Impact ed = impact(hz, v, dt, false);
      char lbl[80];
      std::snprintf(lbl, sizeof lbl, "Hertz pair e=%.1f: restitution", e);
      demtest::checkRel(lbl, ed.restitution, e, 1e-3);
      Impact ew = impact(hz, v, dt, true);
      std::snprintf(lbl, sizeof lbl, "Hertz wall e=%.1f: restitution", e);
      demtest::checkRel(lbl, ew.restitution, e, 1e-3);
    }
    // Velocity independence of e for the Tsuji-form damping.
    hz.restitution = 0.5;
    Impact slow = impact(hz, v / 10, dt, false);
    demtest::checkRel("Hertz pair e=0.5 at v/10: restitution", slow.restitution, 0.5, 1e-3);

    ContactParams lin;
    lin.model = "linear_spring_dashpot";
    lin.normalStiffness = 50.0;
    lin.restitution = 0.5;
    lin.friction = 0.5;
    const double ms = m / 2, le = std::log(0.5), beta = le / std::sqrt(le * le + M_PI * M_PI);
    const double w0 = std::sqrt(lin.normalStiffness / ms);
    const double tLin = M_PI / (w0 * std::sqrt(1 - beta * beta));
    Impact li = impact(lin, v, tLin / 4000, false);
    demtest::checkRel("linear pair e=0.5: restitution", li.restitution, 0.5, 2e-3);
    demtest::checkRel("linear pair e=0.5: contact duration", li.duration, tLin, 2e-3);
  }
  const int rc = demtest::finish();
  PetscFinalize();
  return rc;
}
