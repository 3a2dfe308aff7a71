// Migration and halo: Hertz spheres with friction in a fully periodic box,
// moving across rank and periodic boundaries, some teleported by several box
// lengths (owner any distance away, periodic wrap). The final state on N ranks
// must equal a serial recomputation to 1e-10 relative (the design gives
// bitwise equality); no particle lost or duplicated; global counts are checked
// after every exchange (DemConfig::checkCounts).
#include "ParallelCompare.h"
#include "mesh/Decomposition.h"
#include <random>

using namespace dem;

static const double L = 0.8e-3;

static std::vector<ParticleState> run(MPI_Comm comm, long steps, long *rebuilds, long *migrated) {
  auto dec = mesh::Decomposition::balanced(comm, {L, L, L}, {true, true, true}, {12, 12, 12});
  DemConfig cfg;
  cfg.bonds = false;
  cfg.contacts = true;
  cfg.contact.model = "hertz_mindlin";
  cfg.contact.youngsModulus = 5e6;
  cfg.contact.restitution = 0.7;
  cfg.contact.friction = 0.5;
  cfg.skin = 8e-6;
  cfg.checkCounts = true;
  DemSystem sys(dec, cfg);
  // Same random, non-overlapping set on every rank; each keeps what it owns.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::pair<V3, double>> placed;
  int64_t gid = 0;
  while (placed.size() < 400) {
    const double r = 30e-6 + 10e-6 * u(rng);
    const V3 x{L * u(rng), L * u(rng), L * u(rng)};
    bool ok = true;
    for (const auto &p : placed) {
      V3 d = x - p.first;
      for (int k = 0; k < 3; ++k) d[k] -= L * std::round(d[k] / L);
      if (norm(d) < r + p.second) { ok = false; break; }
    }
    const V3 v{0.05 * (2 * u(rng) - 1), 0.05 * (2 * u(rng) - 1), 0.05 * (2 * u(rng) - 1)};
    const double fast = gid % 40 == 0 ? 20.0 : 1.0; // a few fast particles cross the box
    if (!ok) continue;
    placed.push_back({x, r});
    ParticleInit p;
    p.gid = gid++;
    p.x = x;
    p.v = fast * v;
    p.w = {1000 * (u(rng) - 0.5), 1000 * (u(rng) - 0.5), 1000 * (u(rng) - 0.5)};
    p.radius = r;
    p.density = 1500;
    sys.addParticle(p);
  }
  sys.setup();
  for (long s = 0; s < steps; ++s) {
    if (s == steps / 3) {
      // Teleport by whole box lengths: physically the same place, but the
      // particle's raw position now belongs to a far rank until it is wrapped.
      Particles &P = sys.particles();
      for (int i = 0; i < P.nlocal; ++i)
        if (P.gid[i] % 25 == 3) P.x[i] += V3{2 * L, -3 * L, 5 * L};
    }
    sys.step();
  }
  *rebuilds = sys.rebuilds();
  long m = sys.migrated();
  MPI_Allreduce(&m, migrated, 1, MPI_LONG, MPI_SUM, comm);
  return sys.gatherState(0);
}

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  {
    const long steps = 3000;
    long rb = 0, rbSerial = 0, mig = 0, migSerial = 0;
    auto par = run(PETSC_COMM_WORLD, steps, &rb, &mig);
    int size;
    MPI_Comm_size(PETSC_COMM_WORLD, &size);
    if (demtest::rank() == 0) {
      auto ser = run(PETSC_COMM_SELF, steps, &rbSerial, &migSerial);
      const auto d = demtest::compareStates(par, ser, L);
      std::printf("%d ranks, %zu particles, %ld rebuilds (serial %ld), %ld migrations between ranks\n", size, par.size(), rb, rbSerial, mig);
      if (size > 1) demtest::checkLess("particles migrated between ranks", 50.0, (double)mig);
      demtest::checkTrue("all 400 particles present once", par.size() == 400 && d.sameIds);
      demtest::checkLess("max position difference / L vs serial", d.x, 1e-10);
      demtest::checkLess("max velocity difference / vmax vs serial", d.v, 1e-10);
      demtest::checkLess("max spin difference / wmax vs serial", d.w, 1e-10);
      std::printf("bitwise identical: %s\n", (d.x == 0 && d.v == 0 && d.w == 0) ? "yes" : "no");
      // Particles did travel: the fast ones crossed the periodic box.
      double moved = 0;
      for (const auto &s : ser) moved = std::max(moved, norm(s.v));
      demtest::checkLess("some particle still moving fast (> 0.1 m/s)", 0.1, moved);
    }
  }
  const int rc = demtest::finish();
  PetscFinalize();
  return rc;
}
