#pragma once
// A DEM system distributed on the shared Decomposition: particles, parallel
// bonds, contacts, velocity-Verlet integration, migration and ghost halo.
//
// Step (velocity Verlet, as LAMMPS/LIGGGHTS):
//   1. v += dt/2 F/m, w += dt/2 T/I; x += dt v; orientation turned by w dt
//   2. if any particle moved more than skin/2 since the last rebuild, or a bond
//      broke: migrate (wrap, send to owner), rebuild halo, bonds, pair lists;
//      otherwise refresh ghost x, v, w
//   3. forces at x^{n+1} with half-step velocities (bond and shear increments
//      are exactly x^{n+1} - x^n): bonds, contacts, walls, external, gravity,
//      local damping
//   4. v += dt/2 F/m, w += dt/2 T/I
// Every force piece is summed per particle in partner-gid order, so a run on
// any number of ranks is bitwise identical to the serial run.
#include "dem/BondStore.h"
#include "dem/ContactLaw.h"
#include "dem/ContactList.h"
#include "dem/Exchange.h"
#include "dem/MinImage.h"
#include "dem/Params.h"
#include "dem/Particles.h"
#include "dem/TimeStep.h"
#include "dem/Walls.h"
#include "mesh/Decomposition.h"
#include <functional>
#include <map>
#include <memory>
#include <vector>

namespace dem {

struct Energies {
  double kinetic = 0, rotational = 0, bond = 0;
  double total() const { return kinetic + rotational + bond; }
};

struct GlobalCounts {
  long particles = 0, bonds = 0;
};

struct ParticleState {
  int64_t gid;
  V3 x, v, w, f;
};

struct BrokenBondEvent {
  int64_t ga, gb;
  long step;
};

// Everything a restart needs from the DEM, as fixed-size records: the packed
// restart records of the particles (every field declared Restart, DEM's and those an
// owner added, e.g. couple's frozen coupling), intact bonds with their force/moment history,
// touching contact pairs with their tangential spring, broken-bond events.
// saveState() returns this rank's share (each bond and contact once, where its
// lower-gid end is owned); restoreState() takes the whole set from every rank.
struct DemState {
  std::vector<char> particles, bonds, contacts, broken;
  size_t particleRecordBytes = 0; // particleBytes() of the system that saved it
  long step = 0;
  double time = 0, dt = 0, maxBondLength = 0;
  long contactExclusionSpan = 0; // DemSystem::contactExclusionSpan of the system saved
  static size_t particleBytes(const Particles &P); // P's restart record, padded to whole doubles
  static constexpr size_t kBondBytes = kBondRecordDoubles * sizeof(double);
  static constexpr size_t kContactBytes = 5 * sizeof(double);
  static constexpr size_t kBrokenBytes = 3 * sizeof(double);
};

class DemSystem {
public:
  DemSystem(const mesh::Decomposition &decomp, const DemConfig &cfg);

  // --- set-up (collective calls only where noted) ---
  // Stores the particle if this rank owns its position; returns whether it did.
  bool addParticle(const ParticleInit &p);
  // Stores the bond if either end is owned here (give both ends' positions, radii).
  void addBond(int64_t ga, V3 xa, double ra, int64_t gb, V3 xb, double rb);
  // Collective: exchange, lists, initial forces, time step (requestedDt <= 0:
  // safety * critical; above critical: std::invalid_argument naming -dem_dt).
  void setup(double requestedDt = 0);

  // Collective, instead of add* + setup(): a system saved by saveState() (any
  // number of ranks). Keeps the records this rank owns and resumes with the
  // saved clock and step; forces of the saved step are kept, not recomputed,
  // so the next step is the one the uninterrupted run would take.
  // keepSavedDt: continue with the saved step; otherwise choose it as setup()
  // does from requestedDt (the restart changes the step on purpose).
  void restoreState(const DemState &all, bool keepSavedDt = true, double requestedDt = 0);
  // Collective (the max bond length is reduced): this rank's share of the state.
  DemState saveState() const;

  // --- running (collective) ---
  void step();
  void run(long nsteps) { for (long s = 0; s < nsteps; ++s) step(); }
  // Called every step before the forces are summed (e.g. fluid drag writing fext).
  void addForceHook(std::function<void(DemSystem &)> hook) { hooks_.push_back(std::move(hook)); }

  // --- access ---
  Particles &particles() { return P_; }
  const Particles &particles() const { return P_; }
  int nLocal() const { return P_.nlocal; }
  const std::vector<Bond> &bonds() const { return bonds_.bonds; }
  const ContactList &contactPairs() const { return pairs_; }
  const DemConfig &config() const { return cfg_; }
  const mesh::Decomposition &decomposition() const { return dec_; }
  double timeStep() const { return clock_.dt; }
  double criticalTimeStep() const { return clock_.dtCrit; }
  long stepCount() const { return clock_.step; }
  double time() const { return clock_.time; }
  double haloWidth() const { return lists_.halo; }
  double skin() const { return lists_.skin; }
  long rebuilds() const { return lists_.rebuilds; }
  // Particles this rank sent to another owner so far.
  long migrated() const { return lists_.migrated; }
  // Bonds owned here (lower-gid end local) that broke, with the step.
  const std::vector<BrokenBondEvent> &brokenBonds() const { return broken_; }
  // Spheres of one fibre whose gids differ by at most this never form contacts: the
  // largest gid difference, within a fibre, of a bond or of two spheres overlapping
  // or touching when the system was set up (LAMMPS's special-bond exclusion for
  // chains; a broken bond between overlapping spheres stays a gap, never a contact).
  // Kept through migration and restart.
  long contactExclusionSpan() const { return excl_.span; }
  // The fibre axis at each local particle: the mean direction, from lower to higher
  // gid, of its intact bonds (zero without one). Valid between steps.
  void fibreAxes(std::vector<V3> &out) const;

  // While on, each force evaluation keeps, per owned particle, the sum of its bond
  // forces and of its contact forces (particles and walls), in local order (for
  // output): they are the current state's when forcePartsRecorded().
  void recordForceParts(bool on) { parts_.record = on; }
  bool forcePartsRecorded() const { return parts_.step == clock_.step && parts_.bond.size() == (size_t)P_.nlocal; }
  const std::vector<V3> &bondForces() const { return parts_.bond; }
  const std::vector<V3> &contactForces() const { return parts_.contact; }

  // --- diagnostics (collective) ---
  Energies energies() const;
  GlobalCounts counts() const;
  // All particles, sorted by gid, on `root` (empty elsewhere). Tests/output only.
  std::vector<ParticleState> gatherState(int root = 0) const;
  // All broken-bond events on `root`, sorted by (step, ga, gb).
  std::vector<BrokenBondEvent> gatherBroken(int root = 0) const;
  // Maximum speed over all particles (collective).
  double maxSpeed() const;

private:
  struct Clock {
    double dt = 0, dtCrit = 0, time = 0;
    long step = 0;
  };
  // Halo, skin and the rebuild trigger (docs/dem.md).
  struct Lists {
    double skin = 0, halo = 0, rmax = 0, maxDisp2 = 0;
    long rebuilds = 0, sinceRebuild = 0, migrated = 0;
    bool brokeSinceRebuild = false;
  };
  // The global counts every exchange must keep (cfg.checkCounts).
  struct Counts {
    long particles = 0, bonds = 0, brokenOwnedSinceCheck = 0;
  };
  struct Exclusion {
    long span = 0;
    bool known = false;   // set up (or restored from a checkpoint)
    long builtOverlap = 0; // the largest same-fibre overlap the lists saw while set up
  };
  struct ForceParts {
    bool record = false;
    long step = -1; // the step whose parts bond and contact hold
    std::vector<V3> bond, contact;
  };
  // Migration messages to one rank: particle, bond and contact records.
  struct Outgoing {
    std::vector<char> particles, bonds, history;
    int np = 0, nb = 0, nh = 0;
  };

  const mesh::Decomposition &dec_;
  DemConfig cfg_;
  MinImage mi_;
  std::unique_ptr<ContactLaw> law_; // with contacts only
  Walls walls_;
  Particles P_;
  BondStore bonds_;
  ContactList pairs_;
  Exchange ex_;
  std::vector<std::function<void(DemSystem &)>> hooks_;
  Clock clock_;
  Lists lists_;
  Counts expect_;
  Exclusion excl_;
  ForceParts parts_;
  double maxBondLen_ = 0;
  bool setUp_ = false;
  std::vector<BrokenBondEvent> broken_;
  HistoryMap restoredHistory_; // contact springs from a restart, merged at the first rebuild

  void prepare();
  void checkHalo() const;
  void findExclusionSpan();
  void rebuild();
  void migrate(HistoryMap &hist);
  std::map<int, Outgoing> departures(HistoryMap &hist);
  void arrivals(const std::vector<std::pair<int, std::vector<char>>> &in, HistoryMap &hist);
  void relist(const HistoryMap &hist);
  void computeForces(double dt);
  void updateBonds(double dt);
  double computeCriticalTimeStep() const;
  void checkCounts();
  void restoreRecords(const DemState &all);
  void restoreClock(const DemState &all, bool keepSavedDt, double requestedDt);
};

} // namespace dem
