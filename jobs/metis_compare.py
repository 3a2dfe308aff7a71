#!/usr/bin/python3
"""METIS against the weighted tensor (DMDA) split, on the permeability scene's cost field.

  jobs/metis_compare.py [--grid 96,8,8] [--ranks 2,3,4,8,16,64] [--weight 0.02,1] [--out docs/scaling_metis.csv]

The cost field is that of -balance particles: 1 per fluid cell plus `weight` per sphere, with the
spheres of input/permeability.opts spread evenly over the bundle cells (n = 0.65, d = 80 um,
touching spheres: 2800 spheres per 0.8 mm x 0.8 mm of bundle cross-section, bundle = middle 5 mm
of 15 mm in x). Both partitioners get the same integer vertex weights (1000 x cost, rounded).
  tensor: every factorisation px*py*pz = P, each direction cut by the exact min-max contiguous
          split of its slab weights (what mesh::weightedOwnership does); kept: the fewest cut faces
          among those within METIS's load tolerance (work max/mean <= 1.03), else the most even
  METIS:  METIS_PartGraphKway (libmetis.so.5 through ctypes, default options: load tolerance 1.03)
          on the 6-neighbour cell graph (y periodic)
Reported per P: work max/mean, cut faces (cell faces between two parts: the fluid's halo volume),
largest number of neighbour parts of a part (messages per exchange). Writes a CSV and prints a table."""
import argparse, csv, ctypes, itertools
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("--grid", default="96,8,8")
ap.add_argument("--ranks", default="2,3,4,8,16,64")
ap.add_argument("--weight", default="0.02,1")
ap.add_argument("--out", default="")
a = ap.parse_args()
nx, ny, nz = map(int, a.grid.split(","))
Lx, T = 0.015, 0.005
spheres_per_area = 2800 / (0.0008 * 0.0008)  # input/permeability.opts
# Grid of -domain_size 0.015, ny*0.0002, nz*0.0002 (cells of the default case's 0.2 mm in y, z).
spheres = spheres_per_area * (ny * 0.0002) * (nz * 0.0002)
xc = (np.arange(nx) + 0.5) * Lx / nx
inside = np.abs(xc - Lx / 2) < T / 2
per_cell = spheres / (inside.sum() * ny * nz)

def split(w, parts):
    """Exact min-max contiguous split into `parts` non-empty pieces (bisection on the bottleneck,
    greedy feasibility, which is exact for pieces of >= 1 entry)."""
    def greedy(B):
        out, s, cnt = [], 0.0, 0
        for v in w:
            if cnt and s + v > B:
                out.append(cnt)
                s, cnt = 0.0, 0
            s, cnt = s + v, cnt + 1
        return out + [cnt]
    lo, hi = max(w.max(), w.sum() / parts), w.sum() * (1 + 1e-12)
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if len(greedy(mid)) <= parts else (mid, hi)
    out = greedy(hi)
    while len(out) < parts:  # split a piece of >= 2 entries: never raises the bottleneck
        j = max(range(len(out)), key=lambda i: out[i])
        out[j:j + 1] = [out[j] // 2, out[j] - out[j] // 2]
    return out

def metrics(part, W, P):
    work = np.bincount(part.ravel(), weights=W.ravel(), minlength=P)
    cut, nb = 0, [set() for _ in range(P)]
    for ax, per in ((0, False), (1, True), (2, False)):
        a_ = part
        b_ = np.roll(part, -1, axis=ax)
        diff = a_ != b_
        if not per:  # drop the wrap-around faces
            sl = [slice(None)] * 3
            sl[ax] = slice(-1, None)
            diff[tuple(sl)] = False
        cut += int(diff.sum())
        for p, q in zip(a_[diff], b_[diff]):
            nb[p].add(q)
            nb[q].add(p)
    return work.max() / work.mean(), cut, max(len(s) for s in nb)

metis = ctypes.CDLL("libmetis.so.5")
idx = ctypes.c_int32

def metis_part(W, P):
    n = W.size
    ids = np.arange(n).reshape(nx, ny, nz)
    xadj, adj = [0], []
    for i, j, k in itertools.product(range(nx), range(ny), range(nz)):
        for di, dj, dk in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
            ii, jj, kk = i + di, (j + dj) % ny, k + dk
            if 0 <= ii < nx and 0 <= kk < nz and (ii, jj, kk) != (i, j, k):
                adj.append(ids[ii, jj, kk])
        xadj.append(len(adj))
    vw = np.maximum(1, np.rint(1000 * W.ravel())).astype(np.int32)
    xadj = np.array(xadj, np.int32)
    adj = np.array(adj, np.int32)
    part = np.zeros(n, np.int32)
    nv, nc, npart, obj = idx(n), idx(1), idx(P), idx(0)
    P_ = lambda arr: arr.ctypes.data_as(ctypes.POINTER(idx))
    rc = metis.METIS_PartGraphKway(ctypes.byref(nv), ctypes.byref(nc), P_(xadj), P_(adj), P_(vw), None, None,
                                   ctypes.byref(npart), None, None, None, ctypes.byref(obj), P_(part))
    if rc != 1:
        raise RuntimeError(f"METIS_PartGraphKway returned {rc}")
    return part.reshape(nx, ny, nz)

def tensor_part(W, P):
    best = None
    for px in range(1, P + 1):
        for py in range(1, P // px + 1):
            if P % (px * py):
                continue
            pz = P // (px * py)
            if px > nx or py > ny or pz > nz:
                continue
            cuts = [split(W.sum(axis=tuple(d for d in range(3) if d != ax)), p) for ax, p in enumerate((px, py, pz))]
            lab = [np.repeat(np.arange(len(c)), c) for c in cuts]
            part = (lab[0][:, None, None] + px * (lab[1][None, :, None] + py * lab[2][None, None, :])).astype(np.int32)
            m = metrics(part, W, P)
            # Fewest cut faces among splits within METIS's default load tolerance (1.03); else the most even.
            key = (0, m[1]) if m[0] <= 1.03 else (1, m[0])
            if best is None or key < best[0]:
                best = (key, m, (px, py, pz))
    return best[1], best[2]

rows = []
print(f"grid {nx}x{ny}x{nz}, {spheres:.0f} spheres in the middle {T * 1e3:g} mm, {per_cell:.2f} per bundle cell")
print("| weight | P | tensor procs | tensor work max/mean | tensor cut faces | tensor max neighbours | "
      "METIS work max/mean | METIS cut faces | METIS max neighbours |")
print("|---|---|---|---|---|---|---|---|---|")
for wgt in map(float, a.weight.split(",")):
    W = np.ones((nx, ny, nz)) + wgt * per_cell * inside[:, None, None]
    for P in map(int, a.ranks.split(",")):
        (tw, tc, tn), procs = tensor_part(W, P)
        mw, mc, mn = metrics(metis_part(W, P), W, P)
        rows.append({"weight": wgt, "ranks": P, "tensor_procs": "x".join(map(str, procs)), "tensor_work_max_mean": tw,
                     "tensor_cut_faces": tc, "tensor_max_neighbours": tn, "metis_work_max_mean": mw,
                     "metis_cut_faces": mc, "metis_max_neighbours": mn})
        print(f"| {wgt:g} | {P} | {rows[-1]['tensor_procs']} | {tw:.4f} | {tc} | {tn} | {mw:.4f} | {mc} | {mn} |")
if a.out:
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
