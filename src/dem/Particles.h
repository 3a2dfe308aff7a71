#pragma once
// Structure-of-arrays particle storage. Entries [0, nlocal) are owned by this
// rank, [nlocal, nlocal+nghost) are ghost copies of particles owned elsewhere
// (or periodic self-images). Ghost positions are the owner's raw coordinates;
// pair kernels apply the minimum image, so every rank computes a pair from
// bit-identical inputs whatever the decomposition.
#include "dem/ParticleFields.h"
#include "dem/Vec3.h"
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem {

// Per-particle constraint flags.
enum ParticleFlag : uint8_t {
  FixX = 1, FixY = 2, FixZ = 4, // translational dof held (velocity zero)
  FixRot = 8,                   // rotation held (angular velocity zero)
  Prescribed = 16,              // translation follows vpres (e.g. tension grip)
  FixTrans = FixX | FixY | FixZ,
  Clamped = FixTrans | FixRot,
};

using Quat = std::array<double, 4>; // (w, x, y, z), space-frame orientation

struct ParticleInit {
  int64_t gid = -1;
  int fibre = -1;
  V3 x, v, w;
  double radius = 0, density = 0; // mass and inertia follow (solid sphere unless volume is given)
  double volume = 0;  // solid volume the particle stands for (0: the sphere's); mass = density x volume
  double segment = 0; // fibre length the particle stands for (0: its diameter)
  uint8_t flags = 0;
  V3 vpres; // prescribed velocity (with the Prescribed flag)
};

class Particles {
public:
  Particles(); // declares DEM's own fields
  int nlocal = 0, nghost = 0;
  // Dynamic state (local + ghost for x, v, w).
  std::vector<V3> x, v, w;
  std::vector<Quat> q;
  std::vector<V3> f, t;   // total force / torque of the current step (local)
  std::vector<V3> fext;   // caller's external force (fluid drag, loads), persists and migrates
  std::vector<V3> vpres;  // prescribed velocity
  std::vector<V3> x0;     // position at the last list rebuild (local)
  std::vector<double> r, m, inertia;
  std::vector<double> vol, seg; // owned particles (they migrate, ghosts lack them): solid volume and fibre length each stands for
  std::vector<double> invm, invI; // local only: 1/m, 1/I for the integrator
  std::vector<int64_t> gid;
  std::vector<int32_t> fibre;
  std::vector<uint8_t> flags;
  // Contact history against each enabled wall, wallHistoryWidth() doubles per local
  // particle (the walls in order, each the contact model's history).
  std::vector<double> wallHistory;
  // Ghost extras: periodic shift applied for binning, and the local index of the
  // original for a self-image ghost (-1 if the original lives on another rank).
  std::vector<V3> xbin;
  std::vector<int> origin;

  int size() const { return nlocal + nghost; }
  // Appends an owned particle (ghosts must be cleared first).
  int addLocal(const ParticleInit &p);
  void clearGhosts();
  // Resizes every local array to n (ghosts cleared).
  void resizeLocal(int n);
  // Copies local particle src into slot dst (for compaction/permutation).
  void moveLocal(int dst, int src);
  // Reorders locals: new position k takes old index order[k] (ghosts cleared).
  void permuteLocal(const std::vector<int> &order);

  // --- the field registry ---
  // Adds a field of an owner above DEM (idempotent by name: the same spec returns the
  // same field); its values start zero. Returns the field's index.
  template <class T> int addField(const FieldSpec &spec);
  // The index of a field by name, -1 if none.
  int findField(const std::string &name) const;
  // The values of an added field (width per particle, local order).
  template <class T> std::vector<T> &field(int idx) { return static_cast<OwnedColumn<T> &>(*cols_.cols[idx]).values; }
  template <class T> const std::vector<T> &field(int idx) const {
    return static_cast<const OwnedColumn<T> &>(*cols_.cols[idx]).values;
  }
  // The wall history of nwall walls of `doubles` each; only while no particle is stored.
  void setWallHistory(int nwall, int doubles);
  int wallHistoryWidth() const { return wallWidth_; }

  // One local particle's record of the fields with any bit of `traffic` (Migrate or
  // Restart), appended to buf; recordBytes(traffic) long.
  void pack(int i, std::vector<char> &buf, unsigned traffic = Migrate) const;
  // Appends a particle from a record; returns its local index, `p` advances past it.
  int unpackLocal(const char *&p, unsigned traffic = Migrate);
  size_t recordBytes(unsigned traffic = Migrate) const;

  // Ghost halo, as doubles per particle (each field rounded up to whole doubles):
  // statics (at rebuild) or the per-step refresh.
  int ghostDoubles(bool statics) const;
  void packGhosts(const std::vector<int> &locals, double *out, bool statics) const;
  void unpackGhosts(int first, int count, const double *in, bool statics);
  void resizeGhosts(int ng);

private:
  ColumnSet cols_;
  int wallWidth_ = 0;
  template <class T> void declare(const char *name, std::vector<T> Particles::*m, unsigned traffic);
  size_t extentOf(const FieldColumn &c) const { return c.has(GhostSlots) ? (size_t)size() : (size_t)nlocal; }
};

template <class T> int Particles::addField(const FieldSpec &spec) {
  const int at = findField(spec.name);
  if (at >= 0) {
    const FieldColumn &c = *cols_.cols[at];
    if (c.elemBytes() != sizeof(T) || c.spec().width != spec.width || c.spec().traffic != spec.traffic ||
        !dynamic_cast<const OwnedColumn<T> *>(&c))
      throw std::logic_error("Particles::addField: field " + spec.name + " exists with another spec");
    return at;
  }
  if (spec.traffic & (GhostRebuild | GhostStep)) throw std::logic_error("Particles::addField: owner fields stay local");
  auto c = std::make_unique<OwnedColumn<T>>(spec);
  c->resize(*this, extentOf(*c));
  cols_.cols.push_back(std::move(c));
  return (int)cols_.cols.size() - 1;
}

inline double sphereMass(double r, double rho) { return rho * 4.0 / 3.0 * M_PI * r * r * r; }

} // namespace dem
