#!/usr/bin/env python3
"""Steady porous-flow benchmark: prints wall time, unknowns per second, Picard and
linear iterations, and the -log_view breakdown for
  * bench case C of ../shared/bench (100x40x40 Darcy box; OpenFOAM porousSimpleFoam 5.0 s / 2.3 s),
  * a porous slab in a slip channel at 32x16x16, 64x32x32, 128x64x64 (iteration scaling).
Usage: benchmarks/fluid/bench_flow.py [--exe build/fibreperm] [--ranks 1 2] [--quick]
Writes docs/bench_flow.csv. This is a benchmark, not a test: nothing is asserted."""
import argparse, csv, os, re, subprocess, sys, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(root, "jobs"))
import fibrepost  # noqa: E402
ap = argparse.ArgumentParser()
ap.add_argument("--exe", default=os.path.join(root, "build", "fibreperm"))
ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
ap.add_argument("--quick", action="store_true", help="skip the 128x64x64 slab")
ap.add_argument("--csv", default=os.path.join(root, "docs", "bench_flow.csv"))
args = ap.parse_args()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_pml=os.environ.get("OMPI_MCA_pml", "ob1"))  # one node: no UCX/MTL probing (README)

def slab(nx):
    return ["-scene", "porous_slab", "-domain_size", "0.02,0.01,0.01", "-da_grid_x", str(nx),
            "-da_grid_y", str(nx // 2), "-da_grid_z", str(nx // 2), "-zone_porosity", "0.65",
            "-zone_permeability", "1e-9", "-zone_thickness", "0.005"]

cases = [("bench_C_100x40x40", ["-options_file", os.path.join(root, "input", "bench_darcy.opts")])]
for nx in (32, 64) + (() if args.quick else (128,)):
    cases.append((f"slab_{nx}x{nx//2}x{nx//2}", slab(nx)))
    cases.append((f"slab_{nx}x{nx//2}x{nx//2}_stokes", slab(nx) + ["-flow_convection", "false"]))

stage_events = ["FlowCreateMatrix", "FlowDarcyStart", "FlowAssemble", "FlowSchurUpdate", "PCSetUp", "PCApply", "KSPSolve", "MatMult"]
rows = []
for name, opts in cases:
    for n in args.ranks:
        out = tempfile.mkdtemp(prefix="bench_flow_")
        cmd = ["mpirun", "--oversubscribe", "-n", str(n), args.exe] + opts + ["-output_dir", out, "-log_view"]
        t0 = time.time()
        p = subprocess.run(cmd, env=env, capture_output=True, text=True)
        wall = time.time() - t0
        if p.returncode != 0:
            print(f"{name} np{n}: FAILED\n{p.stderr[-2000:]}")
            continue
        s = fibrepost.summary(out)
        ev = {}
        for e in stage_events:
            m = re.search(rf"^{e}\s+\d+\s+\S+\s+(\S+)", p.stdout, re.M)
            ev[e] = float(m.group(1)) if m else 0.0
        nx, ny, nz = s["grid"]
        unknowns = 4 * nx * ny * nz
        row = dict(case=name, ranks=n, cells=nx * ny * nz, unknowns=unknowns, solve_s=round(s["wall_time_s"], 3),
                   process_s=round(wall, 3), unknowns_per_s=round(unknowns / s["wall_time_s"]),
                   picard=s["picard_iterations"], linear=s["linear_iterations"],
                   linear_per_picard=round(s["linear_iterations"] / max(1, s["picard_iterations"]), 1),
                   darcy_rel_error=s.get("darcy_relative_error"), **{f"{k}_s": v for k, v in ev.items()})
        rows.append(row)
        print(f"{name:28s} np{n}: solve {row['solve_s']:7.3f} s  {row['unknowns_per_s']:9.3g} unknowns/s  "
              f"picard {row['picard']:2d}  linear {row['linear']:4d}  dp err {row['darcy_rel_error']:+.2e}  "
              f"[create matrix {ev['FlowCreateMatrix']:.2f} s, assemble {ev['FlowAssemble']:.2f} s, PCSetUp {ev['PCSetUp']:.2f} s, PCApply {ev['PCApply']:.2f} s]")
        sys.stdout.flush()
if rows:
    with open(args.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print("wrote", args.csv)
