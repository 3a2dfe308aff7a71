#include "dem/Particles.h"
#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace dem {

template <class T> void Particles::declare(const char *name, std::vector<T> Particles::*m, unsigned traffic) {
  cols_.cols.push_back(std::make_unique<MemberColumn<T>>(FieldSpec{name, 1, traffic}, m));
}

// DEM's fields, in record order (a record starts with the position: restoreState
// reads it to find the owner). 1/m and 1/I follow from m and I on arrival.
Particles::Particles() {
  constexpr unsigned kinematic = Ghost | GhostStep | Carried;
  declare("position", &Particles::x, kinematic);
  declare("velocity", &Particles::v, kinematic);
  declare("angular_velocity", &Particles::w, kinematic);
  declare("orientation", &Particles::q, Carried);
  declare("force", &Particles::f, Carried);
  declare("torque", &Particles::t, Carried);
  declare("external_force", &Particles::fext, Carried);
  declare("prescribed_velocity", &Particles::vpres, Carried);
  declare("rebuild_position", &Particles::x0, Carried);
  declare("radius", &Particles::r, Ghost | Carried);
  declare("mass", &Particles::m, Ghost | Carried);
  declare("inertia", &Particles::inertia, Ghost | Carried);
  declare("volume", &Particles::vol, Carried);
  declare("segment", &Particles::seg, Carried);
  declare("inverse_mass", &Particles::invm, 0);
  declare("inverse_inertia", &Particles::invI, 0);
  declare("gid", &Particles::gid, Ghost | Carried);
  declare("fibre", &Particles::fibre, Ghost | Carried);
  declare("flags", &Particles::flags, Ghost | Carried);
  declare("wall_history", &Particles::wallHistory, Carried);
  declare("bin_position", &Particles::xbin, GhostSlots);
  declare("origin", &Particles::origin, GhostSlots);
  cols_.cols[findField("wall_history")]->setWidth(0);
}

int Particles::findField(const std::string &name) const {
  for (size_t k = 0; k < cols_.cols.size(); ++k)
    if (cols_.cols[k]->spec().name == name) return (int)k;
  return -1;
}

void Particles::setWallHistory(int nwall, int doubles) {
  if (nlocal || nghost) throw std::logic_error("Particles::setWallHistory with particles stored");
  wallWidth_ = nwall * doubles;
  cols_.cols[findField("wall_history")]->setWidth(wallWidth_);
}

int Particles::addLocal(const ParticleInit &p) {
  if (nghost) throw std::logic_error("Particles::addLocal with ghosts present");
  if (p.radius <= 0 || p.density <= 0) throw std::invalid_argument("particle radius and density must be positive");
  const int i = nlocal;
  resizeLocal(nlocal + 1);
  x[i] = p.x;
  v[i] = (p.flags & Prescribed) ? p.vpres : p.v;
  w[i] = p.w;
  q[i] = {1, 0, 0, 0};
  vpres[i] = p.vpres;
  x0[i] = p.x;
  r[i] = p.radius;
  if (p.volume < 0 || p.segment < 0) throw std::invalid_argument("particle volume and segment must not be negative");
  vol[i] = p.volume > 0 ? p.volume : 4.0 / 3.0 * M_PI * p.radius * p.radius * p.radius;
  seg[i] = p.segment > 0 ? p.segment : 2 * p.radius;
  m[i] = p.density * vol[i];
  inertia[i] = 0.4 * m[i] * p.radius * p.radius; // a sphere's inertia for the particle's mass
  invm[i] = 1.0 / m[i];
  invI[i] = 1.0 / inertia[i];
  gid[i] = p.gid;
  fibre[i] = p.fibre;
  flags[i] = p.flags;
  return i;
}

void Particles::resizeLocal(int n) {
  nghost = 0;
  nlocal = n;
  for (auto &c : cols_.cols) c->resize(*this, n);
}

void Particles::clearGhosts() { resizeLocal(nlocal); }

void Particles::resizeGhosts(int ng) {
  nghost = ng;
  for (auto &c : cols_.cols)
    if (c->has(GhostSlots)) c->resize(*this, size());
}

void Particles::moveLocal(int d, int s) {
  if (d == s) return;
  for (auto &c : cols_.cols) {
    const size_t rb = c->recordBytes();
    char *b = c->bytes(*this);
    if (rb) std::memcpy(b + d * rb, b + s * rb, rb);
  }
}

void Particles::permuteLocal(const std::vector<int> &order) {
  clearGhosts();
  std::vector<char> tmp;
  for (auto &c : cols_.cols) {
    const size_t rb = c->recordBytes();
    if (!rb) continue;
    char *b = c->bytes(*this);
    tmp.resize(rb * nlocal);
    for (int k = 0; k < nlocal; ++k) std::memcpy(tmp.data() + k * rb, b + order[k] * rb, rb);
    std::memcpy(b, tmp.data(), tmp.size());
  }
}

size_t Particles::recordBytes(unsigned traffic) const {
  size_t n = 0;
  for (const auto &c : cols_.cols)
    if (c->has(traffic)) n += c->recordBytes();
  return n;
}

void Particles::pack(int i, std::vector<char> &b, unsigned traffic) const {
  const size_t at = b.size();
  b.resize(at + recordBytes(traffic));
  char *o = b.data() + at;
  Particles &self = const_cast<Particles &>(*this); // bytes() reads only
  for (const auto &c : cols_.cols) {
    if (!c->has(traffic)) continue;
    const size_t rb = c->recordBytes();
    if (rb) std::memcpy(o, c->bytes(self) + i * rb, rb);
    o += rb;
  }
}

int Particles::unpackLocal(const char *&p, unsigned traffic) {
  const int i = nlocal;
  resizeLocal(nlocal + 1);
  for (auto &c : cols_.cols) {
    if (!c->has(traffic)) continue;
    const size_t rb = c->recordBytes();
    if (rb) std::memcpy(c->bytes(*this) + i * rb, p, rb);
    p += rb;
  }
  invm[i] = 1.0 / m[i];
  invI[i] = 1.0 / inertia[i];
  return i;
}

namespace {
size_t wholeDoubles(size_t bytes) { return (bytes + sizeof(double) - 1) / sizeof(double); }
unsigned ghostBit(bool statics) { return statics ? GhostRebuild : GhostStep; }
} // namespace

int Particles::ghostDoubles(bool statics) const {
  size_t n = 0;
  for (const auto &c : cols_.cols)
    if (c->has(ghostBit(statics))) n += wholeDoubles(c->recordBytes());
  return (int)n;
}

void Particles::packGhosts(const std::vector<int> &locals, double *out, bool statics) const {
  const size_t width = ghostDoubles(statics);
  Particles &self = const_cast<Particles &>(*this); // bytes() reads only
  size_t off = 0;
  for (const auto &c : cols_.cols) {
    if (!c->has(ghostBit(statics))) continue;
    const size_t rb = c->recordBytes();
    const char *b = c->bytes(self);
    double *o = out + off;
    for (int i : locals) {
      std::memcpy(o, b + i * rb, rb);
      o += width;
    }
    off += wholeDoubles(rb);
  }
}

void Particles::unpackGhosts(int first, int count, const double *in, bool statics) {
  const size_t width = ghostDoubles(statics);
  size_t off = 0;
  for (auto &c : cols_.cols) {
    if (!c->has(ghostBit(statics))) continue;
    const size_t rb = c->recordBytes();
    char *b = c->bytes(*this);
    const double *p = in + off;
    for (int g = first; g < first + count; ++g, p += width) std::memcpy(b + g * rb, p, rb);
    off += wholeDoubles(rb);
  }
}

} // namespace dem
