#!/usr/bin/python3
"""Permeability sweeps of the permeability scene (seed Fig. 2-3), both closures:

  jobs/permeability_sweep.py porosity [--ranks 2] [--out docs/permeability_sweep] [-- extra options]
      K/d^2 against n = 0.35 .. 0.95 with difelice and fibre_array (square and
      hexagonal), creeping flow for fibre_array and the seed's 0.01 m/s for difelice
      (both at the seed's velocity too), beside Sangani & Acrivos (1982), Yazdchi et
      al. (2011, FEM), Drummond & Tahir (1984) and the seed's stated points.
  jobs/permeability_sweep.py reynolds [--porosity 0.65] [--out docs/permeability_reynolds]
      K/d^2 against Re = rho U d / mu from creeping flow to Re = 10, both closures.

Each writes OUT.csv (one row per run, the summary keys a reader needs) and OUT.png
(needs python3-matplotlib). The scene runs as `mpirun -n RANKS fibreperm
-options_file input/permeability.opts ...`, so the same script runs in a job array."""
import argparse, csv, json, math, os, subprocess, sys, tempfile

import fibrepost

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("what", choices=["porosity", "reynolds"])
ap.add_argument("--exe", default=os.path.join(root, "build", "fibreperm"))
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--porosity", type=float, default=0.65)
ap.add_argument("--out", default=None)
ap.add_argument("extra", nargs="*")
a = ap.parse_args()
out = a.out or os.path.join(root, "docs", "permeability_sweep" if a.what == "porosity" else "permeability_reynolds")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_pml=os.environ.get("OMPI_MCA_pml", "ob1"))
keys = ["drag_closure", "fibre_arrangement", "porosity", "fluid_porosity", "superficial_velocity", "reynolds_number",
        "dimensionless_permeability", "closure_dimensionless_permeability", "closure_relative_error",
        "pressure_drop_Pa", "momentum_balance_error", "picard_iterations", "wall_time_s"]


def scene(*opts):
    d = tempfile.mkdtemp(prefix="perm_")
    cmd = ["mpirun", "--oversubscribe", "-n", str(a.ranks), a.exe, "-options_file",
           os.path.join(root, "input", "permeability.opts"), "-output_dir", d, *opts, *a.extra]
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        print(" ".join(opts), "failed:", (p.stderr.strip().splitlines() or ["?"])[-1])
        return None
    s = fibrepost.summary(d)
    print(f"{' '.join(opts):70s} K/d^2 {s['dimensionless_permeability']:.4e}  closed form "
          f"{s['closure_dimensionless_permeability']:.4e}  Re {s['reynolds_number']:.3g}  ({s['wall_time_s']:.2f} s)")
    sys.stdout.flush()
    return {k: s.get(k) for k in keys}


cases = [("difelice", "square", "0.01", "difelice (seed's closure), U = 0.01 m/s"),
         ("fibre_array", "square", "1e-4", "fibre_array square, creeping"),
         ("fibre_array", "hexagonal", "1e-4", "fibre_array hexagonal, creeping"),
         ("fibre_array", "square", "0.01", "fibre_array square, U = 0.01 m/s")]
rows = []
if a.what == "porosity":
    for cl, arr, U, _ in cases:
        for n in [0.35 + 0.05 * i for i in range(13)]:
            r = scene("-drag_closure", cl, "-fibre_arrangement", arr, "-inlet_velocity", U, "-fibre_porosity", f"{n:.2f}")
            if r:
                rows.append(r)
else:
    for cl, arr, _, _ in cases[:2]:
        for Re in [0.001, 0.01, 0.1, 0.3, 1, 2, 5, 10]:
            U = Re * 1e-3 / (1000 * 80e-6)
            r = scene("-drag_closure", cl, "-fibre_arrangement", arr, "-fibre_porosity", str(a.porosity),
                      "-inlet_velocity", f"{U:.6g}")
            if r:
                rows.append(r)
os.makedirs(os.path.dirname(out), exist_ok=True)
with open(out + ".csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=keys)
    w.writeheader()
    w.writerows(rows)
print("wrote", out + ".csv")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed (apt-get install python3-matplotlib): no plot")
    sys.exit(0)


def reference(name):
    path = os.path.join(root, "tests", "reference", name)
    pts = []
    for row in csv.DictReader(l for l in open(path) if not l.startswith("#")):
        pts.append((float(row["porosity"]), float(row["K_over_d2"])))
    return sorted(pts)


def sel(cl, arr, U=None):
    return [r for r in rows if r["drag_closure"] == cl and r["fibre_arrangement"] == arr and
            (U is None or abs(r["superficial_velocity"] / float(U) - 1) < 1e-9)]


fig, ax = plt.subplots(figsize=(7, 5))
if a.what == "porosity":
    styles = ["o-", "s-", "^-", "s--"]
    for (cl, arr, U, label), st in zip(cases, styles):
        pts = sel(cl, arr, U)
        ax.semilogy([r["fluid_porosity"] for r in pts], [r["dimensionless_permeability"] for r in pts], st, ms=4,
                    label="fibreperm: " + label, mfc="none" if "--" in st else None)
    sa = reference("sangani_acrivos_square.csv")
    ax.semilogy(*zip(*sa), "k-", lw=2, alpha=0.5, label="Sangani & Acrivos 1982, square (exact)")
    ya = reference("yazdchi2011_fem_square.csv")
    ax.semilogy(*zip(*ya), "kx", label="Yazdchi et al. 2011, square (FEM)")
    ns = [0.5 + 0.01 * i for i in range(49)]
    dt = []
    for n in ns:
        p = 1 - n
        dt.append((-math.log(p) - 1.497 + 2 * p - p * p / 2 - 0.739 * p ** 4 + 2.534 * p ** 5 / (1 + 1.2758 * p)) / (32 * p))
    ax.semilogy(ns, dt, "k:", label="Drummond & Tahir 1984, hexagonal")
    ax.semilogy([0.4], [1.7e-3], "r*", ms=12, label="seed Fig. 3: 1.7e-3 at n = 0.4")
    ax.fill_between([0.45, 0.8], [2.5e-3] * 2, [1e-1] * 2, color="r", alpha=0.08, label="seed: 2.5e-3 .. 0.1 over 0.45-0.8")
    ax.set_xlabel("porosity the fluid sees, n")
    ax.set_xlim(0.3, 1.0)
    ax.set_ylim(1e-4, 5)
else:
    for cl, arr, _, label in cases[:2]:
        pts = sel(cl, arr)
        ax.loglog([r["reynolds_number"] for r in pts], [r["dimensionless_permeability"] for r in pts], "o-",
                  label=f"{cl} ({arr})")
    ax.set_xlabel("Re = rho U d / mu (U superficial)")
    ax.set_title(f"n = {a.porosity}")
ax.set_ylabel("K / d^2")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(out + ".png", dpi=120)
print("wrote", out + ".png")
