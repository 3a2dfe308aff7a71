#include "fvm/StaggeredAssembler.h"
#include "mesh/GhostedCells.h"
#include "fvm/Medium.h"
#include "fvm/Slots.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace fvm {
namespace {

// A value seen by a stencil: mult * x[col] + cst (col < 0: a known value).
// Boundary conditions enter only here, through ghost reflections and known faces.
struct Affine {
  PetscInt col = -1;
  double mult = 0.0;
  double cst = 0.0;
};

// Terms of one row, each tagged with its part: Fixed terms depend only on the medium
// and dt (viscous, exchange, pressure, continuity, sources), Variable ones on the
// iterate or the old state (convection, the old time level). A Picard step re-emits
// only the Variable part and adds it to the stored Fixed values.
enum Part : unsigned char { kFixedPart = 0, kVariablePart = 1 };
struct Row {
  std::vector<PetscInt> cols;
  std::vector<PetscScalar> vals;
  std::vector<unsigned char> parts;
  double rhs[2] = {0.0, 0.0};
  unsigned char part = kFixedPart; // the part of the terms being added
  bool variable = false;            // a Variable term or right-hand side was added
  void clear() {
    cols.clear();
    vals.clear();
    parts.clear();
    rhs[0] = rhs[1] = 0.0;
    part = kFixedPart;
    variable = false;
  }
  void add(const Affine &t, double a) {
    if (t.col >= 0) addCol(t.col, a * t.mult);
    addRhs(-a * t.cst);
  }
  void addCol(PetscInt c, double a) {
    cols.push_back(c);
    vals.push_back(a);
    parts.push_back(part);
    variable |= part == kVariablePart;
  }
  void addRhs(double v) {
    rhs[part] += v;
    variable |= part == kVariablePart;
  }
};

// A kernel cell on a y or z side that is slip or wall (Stencil::interior): per
// direction, whether its low (high) neighbour lies outside the domain. There the
// general emitter's boundary conditions come to: medium reads clamp to the cell itself,
// a tangential velocity reflects onto the cell's own unknown (mult +1 slip, -1 wall),
// and the wall-normal face on that side is known, 0. above[c]: momentum row c's +c
// neighbour face is the wall-normal face at the far side (known, 0).
struct CellSides {
  bool any = false; // false: an interior cell, nothing below applies
  bool lo[3] = {false, false, false}, hi[3] = {false, false, false}, above[3] = {false, false, false};
  double loMult[3] = {1, 1, 1}, hiMult[3] = {1, 1, 1};
};

// Everything the discrete operator reads, with index helpers on the ghosted layout
// (mesh::GhostedCells: N, per, gs, gm, cellLocal, clampCell).
struct Stencil : mesh::GhostedCells {
  const mesh::Grid &g;
  const StaggeredAssembler &asmb;
  double h[3];
  mesh::SideKind kind[3];
  PetscInt os[3], om[3];
  const PetscScalar *med = nullptr; // ghosted medium, kMediumDof per cell
  const PetscScalar *it = nullptr;  // ghosted iterate (may be null)
  const PetscScalar *old = nullptr; // ghosted old state (may be null)

  Stencil(const mesh::Grid &grid, const StaggeredAssembler &a) : mesh::GhostedCells(grid), g(grid), asmb(a) {
    for (int d = 0; d < 3; ++d) {
      h[d] = g.h(d);
      kind[d] = d == 0 ? mesh::SideKind::Wall : g.side(d);
    }
    sys::petscCheck(DMDAGetCorners(g.dm(), &os[0], &os[1], &os[2], &om[0], &om[1], &om[2]), "DMDAGetCorners");
  }
  // Which of the cell's rows (bit c: momentum c, bit 3: continuity) the kernel gives:
  // the layer around the cell must be owned, so that local order is global order
  // (DenseRow's fixed template), except where it lies outside a y or z side that is
  // slip or wall (sides: what the kernel then reads in its place). The inlet and
  // outlet planes, rank edges, periodic sides and the wall-normal dummies stay with
  // the general emitter.
  unsigned interior(const PetscInt c[3], CellSides &sides) const;
  double medium(PetscInt i, PetscInt j, PetscInt k, int comp) const {
    PetscInt c[3] = {i, j, k};
    clampCell(c);
    return med[cellLocal(c) * kMediumDof + comp];
  }
  double medium(const PetscInt c[3], int comp) const { return medium(c[0], c[1], c[2], comp); }

  // Velocity component c at staggered position p (p[c] = face index 0..N[c], other
  // entries cell indices, possibly one outside the domain).
  Affine vel(int c, const PetscInt pin[3]) const {
    PetscInt p[3] = {pin[0], pin[1], pin[2]};
    double mult = 1.0;
    for (int d = 0; d < 3; ++d) {
      if (d == c || per[d]) continue;
      if (p[d] < 0) {
        // x = 0: tangential velocity 0 (inlet). y/z: wall -> 0, slip -> zero gradient.
        mult *= (d == 0 || kind[d] == mesh::SideKind::Wall) ? -1.0 : 1.0;
        p[d] = 0;
      } else if (p[d] >= N[d]) {
        // x = Lx: zero normal gradient (outlet). y/z as above.
        mult *= (d == 0 || kind[d] != mesh::SideKind::Wall) ? 1.0 : -1.0;
        p[d] = N[d] - 1;
      }
    }
    Affine a;
    PetscInt f = p[c];
    if (c == 0) {
      if (f <= 0) { // inlet face: known
        a.cst = mult * asmb.inletVelocity(p[1], p[2], medium(0, p[1], p[2], kN));
        return a;
      }
      if (f > N[0]) f = N[0]; // beyond the outlet: zero gradient
    } else if (!per[c]) {
      if (f <= 0 || f >= N[c]) return a; // wall-normal velocity is 0
    }
    PetscInt cell[3] = {p[0], p[1], p[2]};
    cell[c] = f - 1; // face f is stored in the cell below it (periodic: -1 is a ghost of N-1)
    a.col = slotIndex(cellLocal(cell), c);
    a.mult = mult;
    return a;
  }
  PetscInt pressureCol(const PetscInt c[3]) const { return slotIndex(cellLocal(c), kSlotP); }
  double value(const PetscScalar *x, const Affine &a) const {
    return (x && a.col >= 0 ? a.mult * x[a.col] : 0.0) + a.cst;
  }
  // Porosity-like cell quantity averaged onto face p (direction c).
  double faceAvg(int c, const PetscInt p[3], int comp) const {
    PetscInt lo[3] = {p[0], p[1], p[2]}, hi[3] = {p[0], p[1], p[2]};
    lo[c] = p[c] - 1;
    hi[c] = p[c];
    return 0.5 * (medium(lo, comp) + medium(hi, comp));
  }
  // Exchange coefficient on a face: the resistance per superficial velocity,
  // beta/n^2, is what adds up in series, so average that (exact Darcy drop
  // for a slab whose edges lie on faces), then convert back with n_f^2.
  double faceBeta(int c, const PetscInt p[3]) const {
    PetscInt lo[3] = {p[0], p[1], p[2]}, hi[3] = {p[0], p[1], p[2]};
    lo[c] = p[c] - 1;
    hi[c] = p[c];
    const double nl = medium(lo, kN), nh = medium(hi, kN), nf = 0.5 * (nl + nh);
    return nf * nf * 0.5 * (medium(lo, kBeta) / (nl * nl) + medium(hi, kBeta) / (nh * nh));
  }
  // beta U_p on a face, with faceBeta's weights in superficial terms: a cell's exchange
  // is n (beta/n^2) (n U_p - U), U superficial, and the per-superficial pieces beta/n^2
  // and beta U_p/n add up in series, so the face takes n_f <beta U_p / n> against
  // faceBeta's n_f^2 <beta/n^2> u_f. A bed moving with the fluid then drags nothing,
  // also at a porosity jump, and a fixed bed keeps its exact Darcy drop.
  double faceBetaUp(int c, const PetscInt p[3], int comp) const {
    PetscInt lo[3] = {p[0], p[1], p[2]}, hi[3] = {p[0], p[1], p[2]};
    lo[c] = p[c] - 1;
    hi[c] = p[c];
    const double nl = medium(lo, kN), nh = medium(hi, kN), nf = 0.5 * (nl + nh);
    return nf * 0.5 * (medium(lo, comp) / nl + medium(hi, comp) / nh);
  }
  // Cell quantity averaged onto the edge at face p (direction c), offset side (+1/-1) in d.
  double edgeAvg(int c, int d, const PetscInt p[3], int side, int comp) const {
    double s = 0;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        PetscInt q[3] = {p[0], p[1], p[2]};
        q[c] = p[c] - 1 + a;
        q[d] = p[d] + (side > 0 ? b : -b);
        s += medium(q, comp);
      }
    return 0.25 * s;
  }
};

unsigned Stencil::interior(const PetscInt c[3], CellSides &sides) const {
  sides = CellSides{};
  // x: the inlet and outlet planes and rank edges go to the emitter
  if (c[0] <= os[0] || c[0] >= os[0] + om[0] - 1) return 0;
  unsigned mask = 15;
  for (int d = 1; d < 3; ++d) {
    const bool lo = c[d] <= os[d], hi = c[d] >= os[d] + om[d] - 1;
    if (per[d]) {
      if (lo || hi) return 0; // the wrap: ghost columns out of global order
      continue;
    }
    if (lo || hi) {
      // only at the domain's own side, with the layer on the other side owned
      if (lo && hi) return 0;
      if ((lo && c[d] != 0) || (hi && c[d] != N[d] - 1) || N[d] < 3) return 0;
      sides.lo[d] = lo;
      sides.hi[d] = hi;
      (lo ? sides.loMult : sides.hiMult)[d] = kind[d] == mesh::SideKind::Wall ? -1.0 : 1.0;
      sides.any = true;
    }
    if (c[d] == N[d] - 1) mask &= ~(1u << d); // the wall-normal dummy row
    if (c[d] + 2 == N[d]) {                   // momentum d's +d neighbour face is the far wall-normal face
      sides.above[d] = true;
      sides.any = true;
    }
  }
  return mask;
}

// One row of an interior cell (Stencil::interior) in the fixed column template:
// local (ghosted) columns in sorted order and the row's values, its Fixed part summed
// first and then the Variable terms added in emission order, as sumRow does for the
// general emitter (bit-identical; test fvm_interior_kernel).
struct DenseRow {
  int n = 0;
  PetscInt cols[9];
  PetscScalar vals[9];
  double rhsFixed = 0.0, rhsVariable = 0.0;
  bool variable = false;       // Variable terms or right-hand side present
  bool variableMatrix = false; // Variable terms in the matrix (convection)
};

// Column slots of the interior rows, the same for every interior cell: velocity row c
// couples u_c at the cell and its six neighbours and p at the cell and its +c
// neighbour; continuity row couples the six faces and the diagonal.
struct InteriorTemplate {
  PetscInt velOff[3][9]; // column - slotIndex(cell, 0), sorted
  int self[3], minus[3][3], plus[3][3], pLo[3], pHi[3];
  PetscInt conOff[7];
  int lo[3], hi[3], diag;
  PetscInt stride[3];
  explicit InteriorTemplate(const PetscInt gm[3]) {
    stride[0] = 1, stride[1] = gm[0], stride[2] = gm[0] * gm[1];
    for (int c = 0; c < 3; ++c) {
      std::vector<std::pair<PetscInt, int *>> e;
      e.push_back({c, &self[c]});
      for (int d = 0; d < 3; ++d) {
        e.push_back({slotIndex(-stride[d], c), &minus[c][d]});
        e.push_back({slotIndex(stride[d], c), &plus[c][d]});
      }
      e.push_back({3, &pLo[c]});
      e.push_back({slotIndex(stride[c], kSlotP), &pHi[c]});
      sortInto(e, velOff[c]);
    }
    std::vector<std::pair<PetscInt, int *>> e;
    for (int d = 0; d < 3; ++d) {
      e.push_back({slotIndex(-stride[d], d), &lo[d]});
      e.push_back({d, &hi[d]});
    }
    e.push_back({3, &diag});
    sortInto(e, conOff);
  }
  static void sortInto(std::vector<std::pair<PetscInt, int *>> &e, PetscInt *off) {
    std::sort(e.begin(), e.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
    for (size_t t = 0; t < e.size(); ++t) {
      off[t] = e[t].first;
      *e[t].second = (int)t;
    }
  }
};

// The four rows of kernel cell lc (ghosted local index): the general emitter's terms
// with every Affine a plain unknown (mult 1, cst 0) and no clamping, so it runs on
// direct offsets. Keep the two in step: fvm_interior_kernel compares them.
// Sides (a cell on a slip or wall side, CellSides): the boundary's Affines too, in the
// same emission order: a reflected neighbour adds its terms to the diagonal times its
// mult, a known (wall-normal) face drops its column, and the row keeps the template's
// other slots (still in global order).
// Momentum rows always get their Fixed part too (recomputing it costs about what
// reading it back would, and leaves 9 stored values per row unallocated); the
// continuity row, which has no Variable part, only when refresh.
// The diagonal collects its Fixed and Variable terms in scalars, in emission order;
// every other column gets at most one of each.
template <bool Sides>
void kernelCellRows(const Stencil &S, const InteriorTemplate &T, const FluidProperties &fluid, PetscInt lc,
                    double dt, bool refresh, const CellSides &cs, DenseRow rows[4]) {
  using Scheme = FluidProperties::Convection;
  const double mu = fluid.viscosity, rho = fluid.density;
  const bool conv = fluid.convection && rho > 0, transient = dt > 0;
  const PetscScalar *med = S.med, *it = S.it, *old = S.old;
  auto m = [med](PetscInt q, int comp) { return med[q * kMediumDof + comp]; };
  auto n = [med](PetscInt q) { return med[q * kMediumDof + kN]; };
  auto itv = [it](PetscInt col) { return it ? it[col] : 0.0; };
  // the neighbour cell's offset in d on `side`: the cell itself outside a side (clamped)
  auto step = [&](int d, int side) -> PetscInt {
    if (Sides && (side > 0 ? cs.hi[d] : cs.lo[d])) return 0;
    return side * T.stride[d];
  };
  const double vol = 1.0;
  for (int c = 0; c < 3; ++c) {
    DenseRow &r = rows[c];
    r.n = 9;
    r.rhsFixed = r.rhsVariable = 0.0;
    r.variable = conv || transient;
    r.variableMatrix = conv;
    const PetscInt sc = T.stride[c], lhi = lc + sc;
    const double hc = S.h[c];
    const double nlo = n(lc), nhi = n(lhi);
    const double nf = 0.5 * (nlo + nhi);
    const int self = T.self[c];
    // Sides: slot t's terms go to slot target[t] times mult[t]; -1 drops them (a known face)
    int target[9];
    double mult[9];
    if (Sides) {
      for (int t = 0; t < 9; ++t) target[t] = t, mult[t] = 1.0;
      if (c != 0 && cs.lo[c]) target[T.minus[c][c]] = -1;
      if (cs.above[c]) target[T.plus[c][c]] = -1;
      for (int d = 1; d < 3; ++d) {
        if (d == c) continue;
        if (cs.lo[d]) target[T.minus[c][d]] = self, mult[T.minus[c][d]] = cs.loMult[d];
        if (cs.hi[d]) target[T.plus[c][d]] = self, mult[T.plus[c][d]] = cs.hiMult[d];
      }
    }
    double *fx = r.vals; // the Fixed part first; the diagonal's in fself
    double fself = 0.0;
    double var[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, varSelf[10];
    int nSelf = 0;
    auto put = [&](int slot, double v) {
      if (Sides) {
        if (target[slot] < 0) return;
        v *= mult[slot];
        slot = target[slot];
      }
      if (slot == self) varSelf[nSelf++] = v;
      else var[slot] = v;
    };
    auto putFixed = [&](int slot, double v) { // a non-diagonal slot's one Fixed term
      if (Sides) {
        if (target[slot] < 0) return;
        if (target[slot] == self) {
          fself += v * mult[slot];
          return;
        }
      }
      fx[slot] = v;
    };
    // Convective face flux (the emitter's flux lambda): lo/hi are slots, vl/vh the iterate there.
    auto flux = [&](int lo, int hi, double vl, double vh, double mass, double w, double nn, double h) {
      const double mp = std::max(mass, 0.0), mm = std::min(mass, 0.0);
      if (fluid.scheme == Scheme::CentralDeferred) {
        put(lo, w * mp);
        put(hi, w * mm);
        r.rhsVariable += -w * (0.5 * mass * (vl + vh) - (mp * vl + mm * vh));
      } else {
        const double pe = std::fabs(mass) * h / (mu * nn);
        const double theta = fluid.scheme == Scheme::Hybrid && pe > 2.0 ? 1.0 - 2.0 / pe : 0.0;
        put(lo, w * (theta * mp + (1 - theta) * 0.5 * mass));
        put(hi, w * (theta * mm + (1 - theta) * 0.5 * mass));
      }
    };
    std::fill(fx, fx + 9, 0.0);
    fx[T.pLo[c]] = -nf / hc;
    fx[T.pHi[c]] = nf / hc;
    fself += mu * nlo / (hc * hc);
    putFixed(T.minus[c][c], -mu * nlo / (hc * hc));
    const PetscInt cself = slotIndex(lc, c), cm = slotIndex(lc - sc, c), cp = slotIndex(lhi, c);
    const double us = conv ? itv(cself) : 0.0;
    if (conv) {
      const double vm = Sides && c != 0 && cs.lo[c] ? 0.0 : itv(cm); // known: the wall-normal face
      flux(T.minus[c][c], self, vm, us, rho * nlo * 0.5 * (vm + us), -1.0 / hc, nlo, hc);
    }
    fself += mu * nhi / (hc * hc);
    putFixed(T.plus[c][c], -mu * nhi / (hc * hc));
    if (conv) {
      const double vp = Sides && cs.above[c] ? 0.0 : itv(cp);
      flux(self, T.plus[c][c], us, vp, rho * nhi * 0.5 * (us + vp), 1.0 / hc, nhi, hc);
    }
    for (int d = 0; d < 3; ++d) {
      if (d == c) continue;
      const double hd = S.h[d];
      const PetscInt sd = T.stride[d];
      for (int side = -1; side <= 1; side += 2) {
        const int q = side > 0 ? T.plus[c][d] : T.minus[c][d];
        const PetscInt sq = step(d, side);
        double sum = 0;
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) sum += n(lc + a * sc + b * sq);
        const double ne = 0.25 * sum;
        const double a = vol * mu * ne / (hd * hd);
        fself += a;
        putFixed(q, -a);
        if (conv) {
          // transport velocity (component d) on this edge: mean of the two d-faces
          // (outside a side: the wall-normal face, 0; the neighbour: the reflection)
          const bool outside = Sides && sq == 0;
          const PetscInt f0 = side > 0 ? lc : lc - sd;
          const double vd = outside ? 0.5 * (0.0 + 0.0) : 0.5 * (itv(slotIndex(f0, d)) + itv(slotIndex(f0 + sc, d)));
          const double vq = outside ? mult[q] * us + 0.0 : itv(slotIndex(lc + side * sd, c));
          if (side > 0) flux(self, q, us, vq, rho * ne * vd, vol / hd, ne, hd);
          else flux(q, self, vq, us, rho * ne * vd, -vol / hd, ne, hd);
        }
      }
    }
    const double fb = nf * nf * 0.5 * (m(lc, kBeta) / (nlo * nlo) + m(lhi, kBeta) / (nhi * nhi));
    double diag = vol * fb;
    if (transient) diag += vol * rho * nf / dt;
    fself += diag;
    r.rhsFixed += vol * (nf * 0.5 * (m(lc, kBetaUp + c) / nlo + m(lhi, kBetaUp + c) / nhi) +
                         0.5 * (m(lc, kForce + c) + m(lhi, kForce + c)));
    if (transient)
      r.rhsVariable += vol * rho * (0.5 * (m(lc, kNOld) + m(lhi, kNOld))) * (old ? old[cself] : 0.0) / dt;
    // the row: Fixed + Variable (a column without a Variable term adds 0)
    for (int t = 0; t < 9; ++t) fx[t] += var[t];
    for (int e = 0; e < nSelf; ++e) fself += varSelf[e];
    fx[self] = fself;
    int kept = 0;
    for (int t = 0; t < 9; ++t)
      if (!Sides || target[t] == t) {
        r.cols[kept] = slotIndex(lc, 0) + T.velOff[c][t];
        r.vals[kept++] = fx[t];
      }
    r.n = kept;
  }
  // continuity: -div(n u) = -q, weighted by continuityScale; a wall-normal face is known (0)
  DenseRow &r = rows[3];
  r.rhsFixed = r.rhsVariable = 0.0;
  r.variable = r.variableMatrix = false;
  bool keep[7] = {true, true, true, true, true, true, true};
  if (Sides)
    for (int d = 1; d < 3; ++d) keep[T.lo[d]] = !cs.lo[d], keep[T.hi[d]] = !cs.hi[d];
  r.n = 0;
  for (int t = 0; t < 7; ++t) r.n += keep[t];
  if (!refresh) return; // no Variable part: the stored row stands
  const double nc = n(lc);
  const double sc = continuityScale(fluid, S.h, nc, m(lc, kBeta), dt);
  double vals[7] = {0, 0, 0, 0, 0, 0, 0};
  for (int d = 0; d < 3; ++d) {
    const PetscInt sd = T.stride[d];
    if (keep[T.hi[d]]) vals[T.hi[d]] = -sc * (0.5 * (nc + n(lc + sd))) / S.h[d];
    if (keep[T.lo[d]]) vals[T.lo[d]] = sc * (0.5 * (n(lc - sd) + nc)) / S.h[d];
  }
  r.rhsFixed += -sc * m(lc, kMassSource);
  int kept = 0;
  for (int t = 0; t < 7; ++t)
    if (keep[t]) {
      r.cols[kept] = slotIndex(lc, 0) + T.conOff[t];
      r.vals[kept++] = vals[t];
    }
}

} // namespace

double StaggeredAssembler::inletVelocity(PetscInt j, PetscInt k, double n) const {
  return bc_.inletSuperficial(grid_.centre(1, j), grid_.centre(2, k)) / n;
}

// The row sets need no emission: unknowns are interleaved [u v w p] per cell and every
// rank's range starts at a cell.
StaggeredAssembler::StaggeredAssembler(const mesh::Grid &grid, const FluidProperties &fluid, const FlowBoundary &bc,
                                       bool interiorKernel)
    : grid_(grid), fluid_(fluid), bc_(bc), interiorKernel_(interiorKernel) {
  PetscInt rstart, rend;
  {
    Vec v;
    sys::petscCheck(DMGetGlobalVector(grid_.dm(), &v), "DMGetGlobalVector");
    sys::petscCheck(VecGetOwnershipRange(v, &rstart, &rend), "VecGetOwnershipRange");
    sys::petscCheck(DMRestoreGlobalVector(grid_.dm(), &v), "DMRestoreGlobalVector");
  }
  rowStart_ = rstart;
  std::vector<PetscInt> urows, prows;
  urows.reserve(cellOf(rend - rstart) * 3);
  prows.reserve(cellOf(rend - rstart));
  for (PetscInt g = rstart; g < rend; ++g) (isPressure(g - rstart) ? prows : urows).push_back(g);
  MPI_Comm comm = grid_.decomposition().comm();
  sys::petscCheck(ISCreateGeneral(comm, (PetscInt)urows.size(), urows.data(), PETSC_COPY_VALUES, &isU_),
                  "ISCreateGeneral");
  sys::petscCheck(ISCreateGeneral(comm, (PetscInt)prows.size(), prows.data(), PETSC_COPY_VALUES, &isP_),
                  "ISCreateGeneral");
}

StaggeredAssembler::~StaggeredAssembler() {
  ISDestroy(&isU_);
  ISDestroy(&isP_);
}

namespace {
// One row's values from its terms, the same way at the first assembly and every later
// one: with refresh, the Fixed terms are summed afresh into `fixed` (the row's stored
// Fixed values, np of them); out = fixed + the Variable terms. slot[p] lists the
// column slot of each part-p term in emission order; count[p] how many there must be.
void sumRow(const Row &r, const unsigned char *const slot[2], const PetscInt count[2], bool refresh,
            PetscScalar *fixed, PetscInt np, PetscScalar *out) {
  PetscInt seen[2] = {0, 0};
  if (refresh) {
    std::fill(fixed, fixed + np, 0.0);
    for (size_t e = 0; e < r.vals.size(); ++e)
      if (r.parts[e] == kFixedPart) fixed[slot[0][seen[0]++]] += r.vals[e];
  }
  std::copy(fixed, fixed + np, out);
  for (size_t e = 0; e < r.vals.size(); ++e)
    if (r.parts[e] == kVariablePart) out[slot[1][seen[1]++]] += r.vals[e];
  if ((refresh && seen[0] != count[0]) || seen[1] != count[1])
    throw std::logic_error("StaggeredAssembler: a row emitted other terms than its pattern");
}
} // namespace

// First call: one emission gives each row's sorted global columns, every term's slot
// in its row (per part) and the values, and the matrix is created from that CSR with
// its values. Later calls write rows whole with MatSetValuesRow in that column order:
// no insertion, sort, search or MatZeroEntries.
void StaggeredAssembler::assemble(Mat &A, Vec b, const AssemblyState &s, bool refreshFixed) {
  if (!A) {
    createAndAssemble(A, b, s);
    return;
  }
  struct Writer {
    Mat A;
    PetscScalar *b;
    StaggeredAssembler &self;
    bool refresh;
    std::vector<PetscScalar> vals;
    PetscInt gen = 0; // the emitter's rows arrive in the same order at every assembly
    void row(PetscInt off, Row &r) {
      const PetscInt g = gen++, f0 = self.genFixedStart_[g], np = self.genFixedStart_[g + 1] - f0;
      PetscScalar *fixed = self.fixedVals_.data() + f0;
      const unsigned char *slot[2] = {self.slot_[0].data() + self.genSlotStart_[0][g],
                                      self.slot_[1].data() + self.genSlotStart_[1][g]};
      const PetscInt count[2] = {self.genSlotStart_[0][g + 1] - self.genSlotStart_[0][g],
                                 self.genSlotStart_[1][g + 1] - self.genSlotStart_[1][g]};
      if (refresh) self.genFixedRhs_[g] = r.rhs[kFixedPart];
      else if (!r.variable) return; // nothing variable in this row: A and b still hold it
      b[off] = self.genFixedRhs_[g] + r.rhs[kVariablePart];
      if (!refresh && count[1] == 0) return; // only the right-hand side varies (the old time level)
      vals.resize(np);
      sumRow(r, slot, count, refresh, fixed, np, vals.data());
      sys::petscCheck(MatSetValuesRow(A, self.rowStart_ + off, vals.data()), "MatSetValuesRow");
    }
    void row(PetscInt off, const DenseRow &r) {
      if (!refresh && !r.variable) return; // A and b still hold it
      if (self.store_.rowLength(off) != r.n) throw std::logic_error("StaggeredAssembler: an interior row emitted other terms than its pattern");
      b[off] = r.rhsFixed + r.rhsVariable; // its Fixed part is always emitted (kernelCellRows)
      if (!refresh && !r.variableMatrix) return;
      sys::petscCheck(MatSetValuesRow(A, self.rowStart_ + off, r.vals), "MatSetValuesRow");
    }
  } w{A, nullptr, *this, refreshFixed, {}};
  sys::petscCheck(VecGetArray(b, &w.b), "VecGetArray");
  emit(w, s, refreshFixed ? kEmitAll : kEmitVariable);
  sys::petscCheck(VecRestoreArray(b, &w.b), "VecRestoreArray");
  sys::petscCheck(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  sys::petscCheck(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
}

void StaggeredAssembler::createAndAssemble(Mat &A, Vec b, const AssemblyState &s) {
  ISLocalToGlobalMapping l2g;
  sys::petscCheck(DMGetLocalToGlobalMapping(grid_.dm(), &l2g), "DMGetLocalToGlobalMapping");
  PetscInt nloc;
  sys::petscCheck(VecGetLocalSize(b, &nloc), "VecGetLocalSize");
  const PetscInt *globalOf; // local (ghosted) index -> global index
  sys::petscCheck(ISLocalToGlobalMappingGetIndices(l2g, &globalOf), "ISLocalToGlobalMappingGetIndices");
  MPI_Comm comm = grid_.decomposition().comm();
  PetscMPIInt size;
  sys::petscCheck(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  const bool split = size > 1;
  genFixedStart_.assign(1, 0);
  genFixedRhs_.clear();
  fixedVals_.clear();
  for (int p = 0; p < 2; ++p) {
    slot_[p].clear();
    genSlotStart_[p].assign(1, 0);
  }
  // The diagonal block is reserved beyond its largest rows (15 columns); the general
  // emitter's rows (slots, Fixed values) are a few per cent of the rows and grow as
  // needed. Rows go straight into the matrix's own arrays (no copy, no second pass).
  store_.reset(nloc, rowStart_, rowStart_ + nloc, split, 15);
  struct Recorder {
    const PetscInt *globalOf;
    PetscScalar *b;
    StaggeredAssembler &self;
    std::vector<PetscInt> raw, g;
    std::vector<PetscScalar> all; // the row's values, all parts, in column order
    PetscInt next = 0; // rows arrive in owned (global) order
    void row(PetscInt off, Row &r) {
      if (off != next++) throw std::logic_error("StaggeredAssembler: rows not emitted in owned order");
      raw.resize(r.cols.size());
      for (size_t t = 0; t < raw.size(); ++t) raw[t] = globalOf[r.cols[t]];
      g = raw;
      std::sort(g.begin(), g.end());
      g.erase(std::unique(g.begin(), g.end()), g.end());
      if (g.size() > 255) throw std::logic_error("StaggeredAssembler: more than 255 columns in a row");
      const PetscInt np = (PetscInt)g.size(), f0 = self.genFixedStart_.back();
      self.genFixedStart_.push_back(f0 + np);
      self.fixedVals_.resize(f0 + np, 0.0);
      // Each term's slot in the row, per part; terms sharing a global column add up
      // (e.g. both periodic neighbours when a direction has two cells).
      for (size_t e = 0; e < raw.size(); ++e)
        self.slot_[r.parts[e]].push_back((unsigned char)(std::lower_bound(g.begin(), g.end(), raw[e]) - g.begin()));
      PetscInt count[2];
      const unsigned char *slot[2];
      for (int p = 0; p < 2; ++p) {
        auto &start = self.genSlotStart_[p];
        start.push_back((PetscInt)self.slot_[p].size());
        count[p] = start[start.size() - 1] - start[start.size() - 2];
        slot[p] = self.slot_[p].data() + start[start.size() - 2];
      }
      all.resize(np);
      sumRow(r, slot, count, true, self.fixedVals_.data() + f0, np, all.data());
      self.genFixedRhs_.push_back(r.rhs[kFixedPart]);
      store(off, r.rhs[kFixedPart], r.rhs[kVariablePart]);
    }
    // An interior row: its columns are the template's, already in global order.
    void row(PetscInt off, const DenseRow &r) {
      if (off != next++) throw std::logic_error("StaggeredAssembler: rows not emitted in owned order");
      g.resize(r.n);
      for (int t = 0; t < r.n; ++t) g[t] = globalOf[r.cols[t]];
      for (int t = 1; t < r.n; ++t)
        if (g[t] <= g[t - 1]) throw std::logic_error("StaggeredAssembler: an interior row's columns are not in global order");
      all.assign(r.vals, r.vals + r.n); // nothing stored: the kernel re-emits its Fixed part
      store(off, r.rhsFixed, r.rhsVariable);
    }
    // The row's right-hand side, and its columns g and values all into the matrix's arrays.
    void store(PetscInt off, double rhsFixed, double rhsVariable) {
      b[off] = rhsFixed + rhsVariable;
      self.store_.append(off, g, all);
    }
  } rec{globalOf, nullptr, *this, {}, {}, {}};
  sys::petscCheck(VecGetArray(b, &rec.b), "VecGetArray");
  emit(rec, s, kEmitAll);
  sys::petscCheck(VecRestoreArray(b, &rec.b), "VecRestoreArray");
  sys::petscCheck(ISLocalToGlobalMappingRestoreIndices(l2g, &globalOf), "ISLocalToGlobalMappingRestoreIndices");
  A = store_.create(comm);
}

template <class Sink> void StaggeredAssembler::emit(Sink &sink, const AssemblyState &s, EmitParts parts) const {
  Stencil S(grid_, *this);
  sys::petscCheck(VecGetArrayRead(s.mediumLocal, &S.med), "VecGetArrayRead");
  if (s.iterateLocal) sys::petscCheck(VecGetArrayRead(s.iterateLocal, &S.it), "VecGetArrayRead");
  if (s.oldLocal) sys::petscCheck(VecGetArrayRead(s.oldLocal, &S.old), "VecGetArrayRead");
  const double mu = fluid_.viscosity, rho = fluid_.density;
  const bool fixedPart = parts != kEmitVariable;
  const bool conv = fluid_.convection && rho > 0;
  const bool transient = s.dt > 0;
  const double dummyDiag = mu * (2 / (S.h[0] * S.h[0]) + 2 / (S.h[1] * S.h[1]) + 2 / (S.h[2] * S.h[2]));
  const mesh::Int3 st = grid_.ownedStart(), cnt = grid_.ownedCount();
  Row r;
  r.cols.reserve(64);
  r.vals.reserve(64);
  r.parts.reserve(64);
  const InteriorTemplate T(S.gm);
  DenseRow dense[4];
  interiorRows_ = 0;
  // Cells in owned order, so a row's owned offset (global row - first owned row) is
  // slotIndex(ownedCell, component): no division to recover it from the ghosted index.
  PetscInt ownedCell = -1;
  for (PetscInt k = st[2]; k < st[2] + cnt[2]; ++k)
    for (PetscInt j = st[1]; j < st[1] + cnt[1]; ++j)
      for (PetscInt i = st[0]; i < st[0] + cnt[0]; ++i) {
        ++ownedCell;
        const PetscInt cell[3] = {i, j, k};
        const PetscInt lcell = S.cellLocal(cell);
        CellSides sides;
        const unsigned interior = interiorKernel_ ? S.interior(cell, sides) : 0;
        if (interior) {
          if (sides.any) kernelCellRows<true>(S, T, fluid_, lcell, s.dt, fixedPart, sides, dense);
          else kernelCellRows<false>(S, T, fluid_, lcell, s.dt, fixedPart, sides, dense);
        }
        // ---- momentum, component c, on the +c face of this cell
        for (int c = 0; c < 3; ++c) {
          const PetscInt lrow = slotIndex(lcell, c);
          if (interior >> c & 1) {
            sink.row(slotIndex(ownedCell, c), dense[c]);
            ++interiorRows_;
            continue;
          }
          r.clear();
          const PetscInt f = cell[c] + 1;
          if (c != 0 && !S.per[c] && f == S.N[c]) { // wall-normal dummy
            if (fixedPart) r.addCol(lrow, dummyDiag);
            sink.row(slotIndex(ownedCell, c), r);
            continue;
          }
          const bool half = (c == 0 && f == S.N[0]); // outlet face: half control volume
          const double vol = half ? 0.5 : 1.0;
          PetscInt p[3] = {i, j, k};
          p[c] = f;
          const double hc = S.h[c];
          const double nf = S.faceAvg(c, p, kN);
          const Affine self = S.vel(c, p);
          // pressure gradient, -n grad p moved to the left: + n dp/dx
          if (fixedPart) {
            PetscInt lo[3] = {i, j, k};
            lo[c] = f - 1;
            r.addCol(S.pressureCol(lo), -nf / hc);
            if (half) {
              r.addRhs(-nf * bc_.outletPressure / hc);
            } else {
              PetscInt hi[3] = {i, j, k};
              hi[c] = f;
              if (S.per[c] && hi[c] >= S.N[c]) hi[c] = S.N[c]; // ghost of cell 0
              r.addCol(S.pressureCol(hi), nf / hc);
            }
          }
          // Transport: viscous -div(n mu grad u) (Fixed) and convection div(rho n u u)
          // (Variable), the latter Picard-linearised (advecting mass flux from the
          // iterate; schemes: FluidProperties::Convection). Each control-volume face is
          // visited once.
          using Scheme = FluidProperties::Convection;
          // Convective face flux m*u_face, weight w in the row; n, h give the cell Peclet number.
          auto flux = [&](const Affine &lo, const Affine &hi, double mass, double w, double n, double h) {
            r.part = kVariablePart;
            const double mp = std::max(mass, 0.0), mm = std::min(mass, 0.0);
            const Scheme scheme = fluid_.scheme;
            if (scheme == Scheme::CentralDeferred) { // upwind matrix, central - upwind at the iterate to the rhs
              r.add(lo, w * mp);
              r.add(hi, w * mm);
              const double vl = S.value(S.it, lo), vh = S.value(S.it, hi);
              r.addRhs(-w * (0.5 * mass * (vl + vh) - (mp * vl + mm * vh)));
            } else {
              // Hybrid: upwind weight theta = 1 - 2/Pe above Pe = 2, so the downwind
              // coefficient (diffusion minus convection) reaches zero and never turns
              // positive; continuous in Pe, so the Picard iteration cannot flip-flop.
              const double pe = std::fabs(mass) * h / (mu * n);
              const double theta = scheme == Scheme::Hybrid && pe > 2.0 ? 1.0 - 2.0 / pe : 0.0;
              r.add(lo, w * (theta * mp + (1 - theta) * 0.5 * mass));
              r.add(hi, w * (theta * mm + (1 - theta) * 0.5 * mass));
            }
            r.part = kFixedPart;
          };
          // along c: faces at the cell centres f-1 and f (the outlet face itself when half)
          {
            PetscInt pm[3] = {p[0], p[1], p[2]}, pp[3] = {p[0], p[1], p[2]};
            pm[c] = f - 1;
            pp[c] = f + 1;
            PetscInt clo[3] = {i, j, k}, chi[3] = {i, j, k};
            clo[c] = f - 1;
            chi[c] = f;
            const Affine um = S.vel(c, pm);
            const double nlo = S.medium(clo, kN);
            if (fixedPart) {
              r.add(self, mu * nlo / (hc * hc)); // lower viscous flux: mu n (u_f - u_{f-1})/h
              r.add(um, -mu * nlo / (hc * hc));
            }
            const double us = conv ? S.value(S.it, self) : 0.0;
            if (conv) flux(um, self, rho * nlo * 0.5 * (S.value(S.it, um) + us), -1.0 / hc, nlo, hc);
            if (half) {
              if (conv) { // outflow: the face value itself; no viscous flux
                r.part = kVariablePart;
                r.add(self, rho * nf * us / hc);
                r.part = kFixedPart;
              }
            } else {
              const Affine up = S.vel(c, pp);
              const double nhi = S.medium(chi, kN);
              if (fixedPart) {
                r.add(self, mu * nhi / (hc * hc));
                r.add(up, -mu * nhi / (hc * hc));
              }
              if (conv) flux(self, up, rho * nhi * 0.5 * (us + S.value(S.it, up)), 1.0 / hc, nhi, hc);
            }
          }
          // across the other directions, through the edges
          for (int d = 0; d < 3; ++d) {
            if (d == c) continue;
            const double hd = S.h[d];
            for (int side = -1; side <= 1; side += 2) {
              PetscInt q[3] = {p[0], p[1], p[2]};
              q[d] += side;
              const Affine uq = S.vel(c, q);
              const double ne = S.edgeAvg(c, d, p, side, kN);
              if (fixedPart) {
                const double a = vol * mu * ne / (hd * hd);
                r.add(self, a);
                r.add(uq, -a);
              }
              if (conv) {
                // transport velocity (component d) on this edge: mean of the two d-faces
                PetscInt a0[3] = {p[0], p[1], p[2]}, a1[3] = {p[0], p[1], p[2]};
                a0[c] = f - 1;
                a1[c] = f;
                a0[d] = a1[d] = side > 0 ? p[d] + 1 : p[d];
                const double vd = 0.5 * (S.value(S.it, S.vel(d, a0)) + S.value(S.it, S.vel(d, a1)));
                if (side > 0) flux(self, uq, rho * ne * vd, vol / hd, ne, hd);
                else flux(uq, self, rho * ne * vd, -vol / hd, ne, hd);
              }
            }
          }
          // momentum exchange (semi-implicit part), sources, time derivative
          if (fixedPart) {
            double diag = vol * S.faceBeta(c, p);
            if (transient) diag += vol * rho * nf / s.dt;
            r.addCol(lrow, diag);
            r.addRhs(vol * (S.faceBetaUp(c, p, kBetaUp + c) + S.faceAvg(c, p, kForce + c)));
          }
          if (transient) {
            r.part = kVariablePart;
            r.addRhs(vol * rho * S.faceAvg(c, p, kNOld) * S.value(S.old, self) / s.dt);
            r.part = kFixedPart;
          }
          sink.row(slotIndex(ownedCell, c), r);
        }
        // ---- continuity: -div(n u) = -q, weighted by continuityScale
        const PetscInt prow = slotIndex(lcell, kSlotP);
        if (interior >> 3 & 1) {
          sink.row(slotIndex(ownedCell, kSlotP), dense[kSlotP]);
          ++interiorRows_;
          continue;
        }
        r.clear();
        if (fixedPart) {
          const double sc = continuityScale(fluid_, S.h, S.medium(cell, kN), S.medium(cell, kBeta), s.dt);
          for (int d = 0; d < 3; ++d) {
            PetscInt lo[3] = {i, j, k}, hi[3] = {i, j, k};
            lo[d] = cell[d];
            hi[d] = cell[d] + 1;
            r.add(S.vel(d, hi), -sc * S.faceAvg(d, hi, kN) / S.h[d]);
            r.add(S.vel(d, lo), sc * S.faceAvg(d, lo, kN) / S.h[d]);
          }
          r.addCol(prow, 0.0); // keep the diagonal in the pattern (fieldsplit, ILU)
          r.addRhs(-sc * S.medium(cell, kMassSource));
        }
        sink.row(slotIndex(ownedCell, kSlotP), r);
      }
  sys::petscCheck(VecRestoreArrayRead(s.mediumLocal, &S.med), "VecRestoreArrayRead");
  if (s.iterateLocal) sys::petscCheck(VecRestoreArrayRead(s.iterateLocal, &S.it), "VecRestoreArrayRead");
  if (s.oldLocal) sys::petscCheck(VecRestoreArrayRead(s.oldLocal, &S.old), "VecRestoreArrayRead");
}

} // namespace fvm
