#!/usr/bin/env python3
"""Coupled benchmark (prints figures, asserts nothing): time per coupled step and the
share of each PetscLog stage (flow = fluid solve, drag = void fraction + forces +
deposition in the permeability Picard loop, motion = DEM sub-steps with the coupling
hook) for the bending scene on 1 and 2 ranks, and the time to solution of one
permeability point. Writes docs/bench_coupled.csv.
Usage: benchmarks/couple/bench_coupled.py [--ranks 1 2]"""
import argparse, csv, os, re, subprocess, sys, tempfile

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(root, "jobs"))
import fibrepost  # noqa: E402
ap = argparse.ArgumentParser()
ap.add_argument("--exe", default=os.path.join(root, "build", "fibreperm"))
ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
a = ap.parse_args()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
cases = [("bending", ["-options_file", os.path.join(root, "input", "bending.opts"), "-couple_interval", "5000", "-end_time", "0.01"]),
         ("permeability_n0.65", ["-options_file", os.path.join(root, "input", "permeability.opts")])]
rows = []
for name, opts in cases:
    for n in a.ranks:
        out = tempfile.mkdtemp()
        p = subprocess.run(["mpirun", "--oversubscribe", "-n", str(n), a.exe] + opts + ["-output_dir", out, "-log_view"],
                           env=env, capture_output=True, text=True)
        if p.returncode:
            print(name, n, "FAILED", p.stderr[-500:]); continue
        s = fibrepost.summary(out)
        stages = dict((m.group(1).strip(), float(m.group(2))) for m in
                      re.finditer(r"^\s*\d+:\s+([A-Za-z_ ]+):\s+(\S+)\s+\S+%", p.stdout, re.M))
        total = sum(stages.values())
        steps = s.get("fluid_steps") or s.get("picard_iterations")
        row = dict(case=name, ranks=n, wall_s=round(s["wall_time_s"], 3), coupled_steps=steps,
                   s_per_coupled_step=round(s["wall_time_s"] / max(1, steps), 4),
                   **{f"share_{k.replace(' ', '_')}": round(v / total, 3) for k, v in stages.items()})
        rows.append(row)
        print(f"{name:20s} np{n}: {row['wall_s']:7.2f} s, {steps} coupled steps, {row['s_per_coupled_step']:.4f} s/step, "
              + ", ".join(f"{k} {v/total:.1%}" for k, v in stages.items()))
keys = sorted({k for r in rows for k in r}, key=lambda k: (k.startswith("share"), k))
with open(os.path.join(root, "docs", "bench_coupled.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=keys); w.writeheader(); w.writerows(rows)
print("wrote docs/bench_coupled.csv")
