#include "dem/Particles.h"
#include "sys/ByteCodec.h"
#include <cstring>
#include <stdexcept>

namespace dem {

using sys::get;
using sys::put;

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
  x.resize(n); v.resize(n); w.resize(n); q.resize(n);
  f.resize(n); t.resize(n); fext.resize(n); vpres.resize(n); x0.resize(n);
  couplingCoef.resize(n); couplingCoefAxial.resize(n); couplingAxis.resize(n);
  couplingVel.resize(n); couplingForce.resize(n);
  r.resize(n); m.resize(n); inertia.resize(n); invm.resize(n); invI.resize(n);
  vol.resize(n); seg.resize(n);
  gid.resize(n); fibre.resize(n); flags.resize(n);
  wallShear.resize((size_t)n * nwall * 3);
  xbin.resize(n); origin.resize(n);
}

void Particles::clearGhosts() { resizeLocal(nlocal); }

void Particles::resizeGhosts(int ng) {
  nghost = ng;
  const int n = nlocal + ng;
  x.resize(n); v.resize(n); w.resize(n);
  r.resize(n); m.resize(n); inertia.resize(n);
  gid.resize(n); fibre.resize(n); flags.resize(n);
  xbin.resize(n); origin.resize(n);
  // f, t, fext, q, vpres, x0, wallShear stay local-sized.
}

void Particles::moveLocal(int d, int s) {
  if (d == s) return;
  x[d] = x[s]; v[d] = v[s]; w[d] = w[s]; q[d] = q[s];
  f[d] = f[s]; t[d] = t[s]; fext[d] = fext[s]; vpres[d] = vpres[s]; x0[d] = x0[s];
  couplingCoef[d] = couplingCoef[s]; couplingCoefAxial[d] = couplingCoefAxial[s]; couplingAxis[d] = couplingAxis[s];
  couplingVel[d] = couplingVel[s]; couplingForce[d] = couplingForce[s];
  r[d] = r[s]; m[d] = m[s]; inertia[d] = inertia[s]; invm[d] = invm[s]; invI[d] = invI[s];
  vol[d] = vol[s]; seg[d] = seg[s];
  gid[d] = gid[s]; fibre[d] = fibre[s]; flags[d] = flags[s];
  for (int k = 0; k < 3 * nwall; ++k) wallShear[(size_t)d * 3 * nwall + k] = wallShear[(size_t)s * 3 * nwall + k];
}

void Particles::permuteLocal(const std::vector<int> &order) {
  Particles tmp;
  tmp.nwall = nwall;
  tmp.resizeLocal(nlocal);
  for (int k = 0; k < nlocal; ++k) {
    const int s = order[k];
    tmp.x[k] = x[s]; tmp.v[k] = v[s]; tmp.w[k] = w[s]; tmp.q[k] = q[s];
    tmp.f[k] = f[s]; tmp.t[k] = t[s]; tmp.fext[k] = fext[s]; tmp.vpres[k] = vpres[s]; tmp.x0[k] = x0[s];
    tmp.couplingCoef[k] = couplingCoef[s]; tmp.couplingCoefAxial[k] = couplingCoefAxial[s];
    tmp.couplingAxis[k] = couplingAxis[s]; tmp.couplingVel[k] = couplingVel[s]; tmp.couplingForce[k] = couplingForce[s];
    tmp.r[k] = r[s]; tmp.m[k] = m[s]; tmp.inertia[k] = inertia[s]; tmp.invm[k] = invm[s]; tmp.invI[k] = invI[s];
    tmp.vol[k] = vol[s]; tmp.seg[k] = seg[s];
    tmp.gid[k] = gid[s]; tmp.fibre[k] = fibre[s]; tmp.flags[k] = flags[s];
    for (int c = 0; c < 3 * nwall; ++c) tmp.wallShear[(size_t)k * 3 * nwall + c] = wallShear[(size_t)s * 3 * nwall + c];
  }
  std::swap(*this, tmp);
}

size_t Particles::packedSize(int nwall) {
  // x v w f t fext vpres x0 couplingAxis couplingVel couplingForce; q;
  // couplingCoef couplingCoefAxial r m inertia vol seg; gid fibre flags; walls
  return sizeof(V3) * 11 + sizeof(Quat) + 7 * sizeof(double) + sizeof(int64_t) + sizeof(int32_t) + sizeof(uint8_t) +
         sizeof(double) * 3 * nwall;
}

void Particles::pack(int i, std::vector<char> &b) const {
  put(b, x[i]); put(b, v[i]); put(b, w[i]); put(b, q[i]);
  put(b, f[i]); put(b, t[i]); put(b, fext[i]); put(b, vpres[i]);
  put(b, x0[i]);
  put(b, couplingCoef[i]); put(b, couplingCoefAxial[i]); put(b, couplingAxis[i]);
  put(b, couplingVel[i]); put(b, couplingForce[i]);
  put(b, r[i]); put(b, m[i]); put(b, inertia[i]); put(b, vol[i]); put(b, seg[i]);
  put(b, gid[i]); put(b, fibre[i]); put(b, flags[i]);
  for (int k = 0; k < 3 * nwall; ++k) put(b, wallShear[(size_t)i * 3 * nwall + k]);
}

int Particles::unpackLocal(const char *&p) {
  const int i = nlocal;
  resizeLocal(nlocal + 1);
  x[i] = get<V3>(p); v[i] = get<V3>(p); w[i] = get<V3>(p); q[i] = get<Quat>(p);
  f[i] = get<V3>(p); t[i] = get<V3>(p); fext[i] = get<V3>(p); vpres[i] = get<V3>(p);
  x0[i] = get<V3>(p);
  couplingCoef[i] = get<double>(p); couplingCoefAxial[i] = get<double>(p); couplingAxis[i] = get<V3>(p);
  couplingVel[i] = get<V3>(p); couplingForce[i] = get<V3>(p);
  r[i] = get<double>(p); m[i] = get<double>(p); inertia[i] = get<double>(p);
  vol[i] = get<double>(p); seg[i] = get<double>(p);
  invm[i] = 1.0 / m[i];
  invI[i] = 1.0 / inertia[i];
  gid[i] = get<int64_t>(p); fibre[i] = get<int32_t>(p); flags[i] = get<uint8_t>(p);
  for (int k = 0; k < 3 * nwall; ++k) wallShear[(size_t)i * 3 * nwall + k] = get<double>(p);
  return i;
}

void Particles::packGhostStatic(int i, double *o) const {
  packGhostDynamic(i, o);
  o[9] = r[i]; o[10] = m[i]; o[11] = inertia[i];
  std::memcpy(&o[12], &gid[i], sizeof(int64_t)); // bit copy: gids survive exactly
  o[13] = (double)fibre[i];
  o[14] = (double)flags[i];
}

void Particles::unpackGhostStatic(int g, const double *in) {
  unpackGhostDynamic(g, in);
  r[g] = in[9]; m[g] = in[10]; inertia[g] = in[11];
  std::memcpy(&gid[g], &in[12], sizeof(int64_t));
  fibre[g] = (int32_t)in[13];
  flags[g] = (uint8_t)in[14];
}

void Particles::packGhostDynamic(int i, double *o) const {
  o[0] = x[i].x; o[1] = x[i].y; o[2] = x[i].z;
  o[3] = v[i].x; o[4] = v[i].y; o[5] = v[i].z;
  o[6] = w[i].x; o[7] = w[i].y; o[8] = w[i].z;
}

void Particles::unpackGhostDynamic(int g, const double *in) {
  x[g] = {in[0], in[1], in[2]};
  v[g] = {in[3], in[4], in[5]};
  w[g] = {in[6], in[7], in[8]};
}

} // namespace dem
