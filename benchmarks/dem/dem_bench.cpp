// DEM throughput benchmark (not a test): the cases of shared/bench/README.md.
//   -case B : 400 fibres of 40 touching spheres (20 x 20, 2d apart, along z),
//             bottom two spheres clamped, 2e-8 N per sphere in +x, dt 1e-7,
//             20000 steps (parallel bonds with breakage check; -contacts adds
//             the contact search, which finds no pair here)
//   -case A : 20,000 Hertz-Mindlin spheres settling from caseA_settled_bed.csv
//             (d 80 um, rho 1500, E 5e6, nu 0.3, e 0.5, mu 0.5, gravity, box
//             2.2 x 2.2 mm periodic in x, y, wall at z = 0, dt 1e-7, skin 8 um,
//             5000 steps; ranks split in x/y only)
// Options: -steps N (shorten), -bed FILE, -contacts, -orientation 0|1, -bench_px/-bench_py.
// Prints particle-steps/s and the time per DEM phase (PetscLog events; add
// -log_view for PETSc's full table).
#include "mesh/Decomposition.h"
#include "dem/DemSystem.h"
#include "dem/FibreBuilder.h"
#include <petscsys.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

using namespace dem;

static int readBed(DemSystem &sys, const char *file, double rho) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(std::string("cannot open ") + file + " (give the bed with -bed FILE)");
  std::string line;
  std::getline(in, line); // header id,x,y,z,d
  int n = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string tok;
    double v[5];
    for (int k = 0; k < 5; ++k) { std::getline(ss, tok, ','); v[k] = std::atof(tok.c_str()); }
    ParticleInit p;
    p.gid = (int64_t)v[0];
    p.x = {v[1], v[2], v[3]};
    p.radius = 0.5 * v[4];
    p.density = rho;
    sys.addParticle(p);
    ++n;
  }
  return n;
}

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  PetscLogDefaultBegin();
  char cs[8] = "B";
  char bed[PETSC_MAX_PATH_LEN] = "";
  PetscInt steps = -1, px = PETSC_DECIDE, py = PETSC_DECIDE;
  PetscBool contacts = PETSC_FALSE, orientation = PETSC_TRUE;
  PetscOptionsGetString(nullptr, nullptr, "-case", cs, sizeof cs, nullptr);
  PetscOptionsGetInt(nullptr, nullptr, "-steps", &steps, nullptr);
  PetscOptionsGetInt(nullptr, nullptr, "-bench_px", &px, nullptr);
  PetscOptionsGetInt(nullptr, nullptr, "-bench_py", &py, nullptr);
  PetscOptionsGetBool(nullptr, nullptr, "-contacts", &contacts, nullptr);
  PetscOptionsGetBool(nullptr, nullptr, "-orientation", &orientation, nullptr);
  PetscBool hasBed = PETSC_FALSE;
  PetscOptionsGetString(nullptr, nullptr, "-bed", bed, sizeof bed, &hasBed);
  if (!hasBed) {
    // shared/ sits beside the source tree (FIBREPERM_SOURCE_DIR, else the tree built from).
    const char *src = std::getenv("FIBREPERM_SOURCE_DIR");
    std::snprintf(bed, sizeof bed, "%s/../shared/bench/caseA_settled_bed.csv", src ? src : FIBREPERM_BUILT_SOURCE_DIR);
  }
  int size, rank;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  const bool caseA = cs[0] == 'A' || cs[0] == 'a';
  const double d = 80e-6;
  DemConfig cfg;
  cfg.trackOrientation = orientation; // the peers integrate no sphere orientation
  mesh::Vec3 box;
  std::array<bool, 3> per;
  if (caseA) {
    if (steps < 0) steps = 5000;
    box = {2.2e-3, 2.2e-3, 2.6e-3};
    per = {true, true, false};
    cfg.bonds = false;
    cfg.contacts = true;
    cfg.gravity = true;
    cfg.contact.model = "hertz_mindlin";
    cfg.contact.youngsModulus = 5e6;
    cfg.contact.poissonRatio = 0.3;
    cfg.contact.restitution = 0.5;
    cfg.contact.friction = 0.5;
    cfg.walls[4] = true; // z = 0
    cfg.skin = 8e-6;
  } else {
    if (steps < 0) steps = 20000;
    box = {40 * d, 40 * d, 42 * d};
    per = {false, false, false};
    cfg.bonds = true;
    cfg.breakage = true;
    cfg.contacts = contacts;
    cfg.bond.normalStiffness = 1.85e11;
    cfg.bond.shearStiffness = 5.0e11;
    cfg.bond.tensileStrength = 1e12;
    cfg.bond.shearStrength = 1e12;
  }
  auto dec = mesh::Decomposition::balanced(PETSC_COMM_WORLD, box, per, {44, 44, 40}, {px, py, 1});
  DemSystem sys(dec, cfg);
  long n = 0;
  if (caseA) {
    n = readBed(sys, bed, 1500);
  } else {
    FibreSpec f;
    f.diameter = d;
    f.length = 40 * d;
    f.density = 1500;
    f.ends = EndCondition::BottomFixed;
    f.clampedSpheres = 2;
    BundleLayout L;
    L.spheresPerFibre = 40;
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j) L.centres.push_back({(2 * i + 1) * d, (2 * j + 1) * d});
    n = addBundle(sys, f, L, 0.0);
    Particles &P = sys.particles();
    for (int i = 0; i < P.nlocal; ++i) P.fext[i] = {2e-8, 0, 0};
  }
  sys.setup(1e-7);
  PetscLogStage stage;
  PetscLogStageRegister("DEM run", &stage);
  MPI_Barrier(PETSC_COMM_WORLD);
  const double t0 = MPI_Wtime();
  PetscLogStagePush(stage);
  sys.run(steps);
  PetscLogStagePop();
  MPI_Barrier(PETSC_COMM_WORLD);
  const double wall = MPI_Wtime() - t0;
  const GlobalCounts c = sys.counts();
  long pl[2] = {(long)sys.contactPairs().size(), 0}, pg[2];
  for (size_t k = 0; k < sys.contactPairs().size(); ++k) pl[1] += sys.contactPairs().touching[k];
  MPI_Reduce(pl, pg, 2, MPI_LONG, MPI_SUM, 0, PETSC_COMM_WORLD);
  const auto Pst = sys.gatherState(0);
  if (rank == 0) {
    double maxdx = 0, maxz = 0;
    for (const auto &s : Pst) maxz = std::max(maxz, s.x.z);
    if (!caseA)
      for (const auto &s : Pst) maxdx = std::max(maxdx, s.x.x - (2 * ((s.gid / 40) / 20) + 1) * d);
    std::printf("case %s: %ld particles, %ld bonds, %d ranks (%d x %d x %d), %ld steps, dt %.3g (critical %.3g)\n",
                caseA ? "A" : "B", n, c.bonds, size, dec.procs()[0], dec.procs()[1], dec.procs()[2], (long)steps,
                sys.timeStep(), sys.criticalTimeStep());
    std::printf("wall time %.3f s, %.4g particle-steps/s, %ld list rebuilds\n", wall, (double)n * steps / wall,
                sys.rebuilds());
    if (caseA) std::printf("highest particle centre z = %.4g m, %ld listed pairs, %ld in contact (%.2f per particle)\n", maxz, pg[0], pg[1], 2.0 * pg[1] / n);
    else std::printf("largest tip displacement in x = %.4g m\n", maxdx);
  }
  // Per-phase breakdown from the PetscLog events (max over ranks).
  const char *names[] = {"DEMForces", "DEMIntegrate", "DEMHalo", "DEMMigrate", "DEMNeighbour"};
  for (const char *nm : names) {
    PetscLogEvent e;
    PetscLogEventGetId(nm, &e);
    PetscEventPerfInfo info;
    PetscLogEventGetPerfInfo(stage, e, &info);
    double t = info.time, tmax;
    MPI_Reduce(&t, &tmax, 1, MPI_DOUBLE, MPI_MAX, 0, PETSC_COMM_WORLD);
    if (rank == 0) std::printf("  %-14s %8.3f s  %5.1f %%  (%d calls)\n", nm, tmax, 100 * tmax / wall, info.count);
  }
  PetscFinalize();
  return 0;
}
