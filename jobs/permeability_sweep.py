#!/usr/bin/python3
"""Permeability sweep (seed Fig. 3): runs the permeability scene over porosities,
writes a CSV and a PNG of K/d^2 against n beside the seed's stated points,
Sangani & Acrivos (1982), Gebart (1992) and Yazdchi et al. (2011).

  jobs/permeability_sweep.py [--ranks 2] [--spacing 1.0] [--out docs/permeability_sweep]
                             [--porosities 0.35,0.4,...] [-- extra fibreperm options]

--spacing is -fibre_sphere_spacing: 1 = touching spheres (INTERFACE default; the
fluid sees 2/3 of the cylinder volume), 2/3 = overlapping spheres whose volume
equals the cylinders'. The same script runs inside a SLURM/PBS array (jobs/).
Needs python3-matplotlib for the plot (the CSV is written without it)."""
import argparse, csv, json, math, os, subprocess, sys, tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--exe", default=os.path.join(root, "build", "fibreperm"))
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--spacing", type=float, default=1.0)
ap.add_argument("--porosities", default="0.35,0.4,0.45,0.5,0.55,0.6,0.65,0.7,0.75,0.8,0.85,0.9")
ap.add_argument("--out", default=os.path.join(root, "docs", "permeability_sweep"))
ap.add_argument("extra", nargs="*")
a = ap.parse_args()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")

rows = []
for n in [float(x) for x in a.porosities.split(",")]:
    out = tempfile.mkdtemp(prefix="perm_")
    cmd = ["mpirun", "--oversubscribe", "-n", str(a.ranks), a.exe, "-options_file", os.path.join(root, "input", "permeability.opts"),
           "-fibre_porosity", str(n), "-fibre_sphere_spacing", repr(a.spacing), "-output_dir", out] + a.extra
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        print(f"n={n}: failed: {p.stderr.strip().splitlines()[-1] if p.stderr.strip() else p.returncode}")
        continue
    s = json.load(open(os.path.join(out, "summary.json")))
    rows.append(dict(porosity=n, achieved_porosity=s["achieved_porosity"], K_over_d2=s["dimensionless_permeability"],
                     permeability_m2=s["permeability_m2"], pressure_drop_Pa=s["pressure_drop_Pa"],
                     fibres=s["fibres"], spheres=s["spheres"], wall_time_s=s["wall_time_s"]))
    print(f"n={n:.2f}  K/d^2={s['dimensionless_permeability']:.4e}  dp={s['pressure_drop_Pa']:.4g} Pa  ({s['wall_time_s']:.2f} s)")
    sys.stdout.flush()
os.makedirs(os.path.dirname(a.out), exist_ok=True)
with open(a.out + ".csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
print("wrote", a.out + ".csv")

def ref(name):
    pts = []
    for line in open(os.path.join(root, "..", "shared", "reference", name)):
        if line.startswith("#") or not line[0].isdigit():
            continue
        v = [float(x) for x in line.split(",")]
        pts.append((v[1], v[-1]) if len(v) == 4 else (v[0], v[1]))
    return pts

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed (apt-get install python3-matplotlib): no plot")
    sys.exit(0)
fig, ax = plt.subplots(figsize=(6.5, 4.5))
ax.semilogy([r["achieved_porosity"] for r in rows], [r["K_over_d2"] for r in rows], "o-", label=f"fibreperm (spheres, spacing {a.spacing:.3g} d)")
try:
    sa = ref("sangani_acrivos_square.csv"); ax.semilogy(*zip(*sa), "k--", label="Sangani & Acrivos 1982 (square)")
    ya = ref("yazdchi2011_fem_square.csv"); ax.semilogy(*zip(*ya), "s", mfc="none", label="Yazdchi et al. 2011 FEM")
except OSError:
    pass
ng = [x / 100 for x in range(22, 96)]
phimax = math.pi / 4
C = 16 / (9 * math.pi * math.sqrt(2))
gb = [(n, C * (math.sqrt(phimax / (1 - n)) - 1) ** 2.5 / 4) for n in ng if 1 - n < phimax]
ax.semilogy(*zip(*gb), ":", label="Gebart 1992 (square)")
ax.semilogy([0.4], [1.7e-3], "r*", ms=12, label="seed: 1.7e-3 at n = 0.4")
ax.fill_between([0.45, 0.8], [2.5e-3, 2.5e-3], [1e-1, 1e-1], color="r", alpha=0.08, label="seed: 2.5e-3 .. 1e-1 over 0.45..0.8")
ax.set_xlabel("porosity n"); ax.set_ylabel("K / d^2"); ax.set_xlim(0.2, 1.0); ax.set_ylim(1e-5, 3)
ax.grid(True, which="both", alpha=0.3); ax.legend(fontsize=7)
fig.tight_layout(); fig.savefig(a.out + ".png", dpi=120)
print("wrote", a.out + ".png")
