#!/usr/bin/python3
"""Scaling and load-balance study (issue 6). Runs fibreperm and writes tables and a plot.

  jobs/scaling_study.py [--exe build/fibreperm] [--timing-ranks 1,2] [--check-ranks 4,8]
                        [--scenes permeability,bending] [--out docs/scaling] [--mpirun "mpirun --oversubscribe"]
                        [--balance-ranks 3,4] [--max-ranks N] [--no-balance]

What it runs (every run with -log_view :FILE, parsed for stage times and messages):
  strong   fixed problem, ranks in an x-slab split (-da_processors_x P, y and z 1)
           permeability: input/permeability.opts on 96 x 8 x 8 cells, Ly = Lz = 1.6 mm (560 fibres)
           bending:      input/bending.opts to -end_time 0.0025 s (one fluid step, ~92 600 DEM steps)
  weak     the box grows along y with the ranks (Ly and -da_grid_y x P, -da_processors_y P): the same
           cells and fibres per rank (the bundle fills y)
  balance  3 and 4 ranks (--balance-ranks), PETSc's default decomposition against the weighted one (rank grid and
           ranges): the permeability scene with -balance particles; the bending scene with the ranges
           that -balance particles computes for the same bundle (asked of the permeability scene on the
           bending geometry, passed as -da_ownership_x/y/z); its spheres per rank come from that run too
Rows at --timing-ranks are timings (each run under `flock /tmp/fibreperm-timing.lock`, the load
average recorded beside it); rows at --check-ranks run oversubscribed and are correctness checks
(the answer must equal the 1-rank answer), their times are not timings.

--max-ranks N: the most ranks the launcher can start (default: $SLURM_NTASKS inside a Slurm allocation,
otherwise no limit; 0 = no limit). Timing, check or --balance-ranks counts above it are refused before
anything runs; the default balance ranks 3,4 are capped to it (a 2-task allocation runs the balance study
at 2 ranks), and below 2 the balance study is skipped with a message. Outside Slurm nothing changes.
Each run writes into a temporary directory that is removed when the script ends (also on failure, ^C or
SIGTERM, e.g. scancel); so is a --lock file that the script created, except the default
/tmp/fibreperm-timing.lock, which is shared with other studies on the machine (jobs/accuracy_lib.py).

Writes OUT.csv (one row per run), OUT_balance.csv, OUT_tables.md (the tables of docs/scaling.md)
and OUT.png (needs python3-matplotlib; the CSVs are written without it).
Messages and bytes come from PETSc's -log_view: "MPI Msg Count" / "MPI Msg Len" (max per rank and
total) and the per-stage message counts (summed over ranks); PETSc counts the point-to-point calls
of PETSc and of fibreperm's own code (the DEM halo and migration use MPI_Isend, which petsclog.h
counts). Per step: per Picard iteration (permeability), per fluid step and per DEM step (bending)."""
import argparse, atexit, csv, math, os, re, shlex, shutil, signal, subprocess, sys, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(root, "jobs"))
import fibrepost  # noqa: E402
ap = argparse.ArgumentParser()
ap.add_argument("--exe", default=os.path.join(root, "build", "fibreperm"))
ap.add_argument("--timing-ranks", default="1,2")
ap.add_argument("--check-ranks", default="4,8")
ap.add_argument("--scenes", default="permeability,bending")
ap.add_argument("--out", default=os.path.join(root, "docs", "scaling"))
ap.add_argument("--mpirun", default="mpirun --oversubscribe")
SHARED_LOCK = "/tmp/fibreperm-timing.lock"
ap.add_argument("--lock", default=SHARED_LOCK)
ap.add_argument("--balance-ranks", default=None,
                help="rank counts of the balance study (default 3,4, capped to --max-ranks)")
ap.add_argument("--max-ranks", type=int, default=None,
                help="most ranks the launcher can start (default $SLURM_NTASKS if set, else no limit; 0 = no limit)")
ap.add_argument("--bending-weight", type=float, default=65.0,
                help="-balance_particle_weight for the bending balance runs (cells per sphere)")
ap.add_argument("--no-balance", action="store_true")
ap.add_argument("--balance-only", action="store_true", help="rerun only the balance runs; scaling rows from OUT.csv")
ap.add_argument("--plot-only", action="store_true", help="no runs: tables and plot from OUT.csv and OUT_balance.csv")
a = ap.parse_args()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
timing = [int(x) for x in a.timing_ranks.split(",") if x]
checks = [int(x) for x in a.check_ranks.split(",") if x]
scenes = a.scenes.split(",")
# The most ranks the launcher can start: --max-ranks, else $SLURM_NTASKS inside an allocation.
if a.max_ranks is not None:
    limit, where = (a.max_ranks if a.max_ranks > 0 else None), "--max-ranks"
else:
    limit, where = (int(os.environ["SLURM_NTASKS"]) if os.environ.get("SLURM_NTASKS") else None), "SLURM_NTASKS"
if a.no_balance or a.plot_only:
    balance = []
elif a.balance_ranks is not None:
    balance = [int(x) for x in a.balance_ranks.split(",") if x]
    if [P for P in balance if P < 2]:
        sys.exit(f"scaling_study.py: --balance-ranks {a.balance_ranks}: the balance study needs at least 2 ranks")
elif limit is not None and limit < 2:
    balance = []
    print(f"balance study skipped: it needs at least 2 ranks, {where} = {limit}", flush=True)
else:
    balance = [3, 4] if limit is None else sorted({min(P, limit) for P in (3, 4)})
    if balance != [3, 4]:
        print(f"balance study at {','.join(map(str, balance))} ranks instead of 3,4: {where} = {limit}", flush=True)
if limit is not None and not a.plot_only:
    over = sorted({P for P in ([] if a.balance_only else timing + checks) + balance if P > limit})
    if over:
        sys.exit(f"scaling_study.py: {','.join(map(str, over))} ranks asked (--timing-ranks {a.timing_ranks!r}, "
                 f"--check-ranks {a.check_ranks!r}, --balance-ranks {a.balance_ranks!r}), "
                 f"but the launcher can start {limit} ({where})")

# Clean-up, also when a run fails, on ^C and on SIGTERM (scancel, the time limit): the runs'
# temporary directories, and a lock file this script created unless it is the shared default.
work = tempfile.mkdtemp(prefix="fibreperm-scaling-")
lock_is_ours = not os.path.exists(a.lock) and os.path.abspath(a.lock) != SHARED_LOCK

def cleanup():
    shutil.rmtree(work, ignore_errors=True)
    if lock_is_ours:
        try:
            os.remove(a.lock)
        except FileNotFoundError:
            pass
atexit.register(cleanup)
for sig in (signal.SIGTERM, signal.SIGHUP):
    signal.signal(sig, lambda n, f: sys.exit(128 + n))

def loadavg():
    return open("/proc/loadavg").read().split()[0]

def parse_log(path):
    """Stage table and message totals of a -log_view file."""
    txt = open(path).read()
    r = {"stages": {}}
    m = re.search(r"MPI Msg Count:\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)", txt)
    if m:
        r["msg_max_rank"], r["msg_total"] = float(m.group(1)), float(m.group(4))
    else:  # one rank: PETSc prints the line without a total
        r["msg_max_rank"] = r["msg_total"] = 0.0
    m = re.search(r"MPI Msg Len \(bytes\):\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)", txt)
    r["bytes_max_rank"], r["bytes_total"] = (float(m.group(1)), float(m.group(4))) if m else (0.0, 0.0)
    m = re.search(r"MPI Reductions:\s+(\S+)", txt)
    r["reductions"] = float(m.group(1)) if m else 0.0
    sec = txt.split("Summary of Stages:")[1].split("-----------------------------------------")[0]
    for line in sec.splitlines():
        m = re.match(r"\s*\d+:\s+(.+?):\s+(\S+)\s+(\S+)%\s+\S+\s+\S+%\s+(\S+)\s+\S+%\s+(\S+)\s+\S+%\s+(\S+)", line)
        if m:
            r["stages"][m.group(1).strip()] = {"time": float(m.group(2)), "share": float(m.group(3)) / 100,
                                               "messages": float(m.group(4)), "avg_len": float(m.group(5)),
                                               "reductions": float(m.group(6))}
    return r

def stop(p):
    """SIGTERM to a launch's process group, SIGKILL to what is left of it after 10 s."""
    try:
        os.killpg(p.pid, signal.SIGTERM)
        t = time.time() + 10
        while time.time() < t:
            p.poll()  # reaps the leader; the group lives on while any member does
            os.killpg(p.pid, 0)
            time.sleep(0.1)
        os.killpg(p.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    p.wait()

def run(scene, ranks, extra, timed):
    out = tempfile.mkdtemp(prefix=f"{scene}_{ranks}_", dir=work)
    log = os.path.join(out, "log_view.txt")
    cmd = shlex.split(a.mpirun) + ["-n", str(ranks), a.exe, "-options_file",
                                   os.path.join(root, "input", scene + ".opts"), "-output_dir", out,
                                   "-log_view", ":" + log] + extra
    if timed:
        cmd = ["flock", a.lock] + cmd
    la = loadavg()
    t0 = time.time()
    # Own process group: on SIGTERM/^C/a failure here the whole launch (flock, mpirun or srun, the
    # ranks) is stopped, not only its first process (killing flock alone leaves mpirun running).
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                         start_new_session=True)
    try:
        stdout, stderr = p.communicate()
    except BaseException:
        stop(p)
        raise
    el = time.time() - t0
    if p.returncode != 0:
        sys.exit(f"run failed ({p.returncode}): {' '.join(cmd)}\n{stdout[-1000:]}{stderr[-2000:]}")
    try:
        s = fibrepost.summary(out)
        s["_log"] = parse_log(log)
    finally:
        shutil.rmtree(out, ignore_errors=True)
    s["_loadavg"] = la
    s["_elapsed"] = el
    s["_cmd"] = " ".join(shlex.quote(c) for c in cmd)
    return s

def problem(scene, study, P):
    """Options for one run."""
    if scene == "permeability":
        if study == "strong":
            return ["-domain_size", "0.015,0.0016,0.0016", "-da_grid_y", "8", "-da_grid_z", "8",
                    "-da_processors_x", str(P), "-da_processors_y", "1", "-da_processors_z", "1"]
        return ["-domain_size", f"0.015,{0.0008 * P!r},0.0008", "-da_grid_y", str(4 * P),
                "-da_processors_x", "1", "-da_processors_y", str(P), "-da_processors_z", "1"]
    base = ["-end_time", "0.0025", "-output_interval", "0"]
    if study == "strong":
        return base + ["-da_processors_x", str(P), "-da_processors_y", "1", "-da_processors_z", "1"]
    return base + ["-domain_size", f"0.002,{0.00032 * P!r},0.0032", "-da_grid_y", str(4 * P),
                   "-da_processors_x", "1", "-da_processors_y", str(P), "-da_processors_z", "1"]

def answer(scene, s):
    return s["permeability_m2"] if scene == "permeability" else s["tip_displacement_m"]

def steps(scene, s):
    """(step name, count) pairs for per-step figures."""
    if scene == "permeability":
        return [("picard", s["picard_iterations"])]
    return [("fluid step", s["fluid_steps"]), ("DEM step", s["steps"])]

def ghost_cells(scene, study, P, s):
    """Ghost cells a rank exchanges with other ranks (BOX stencil, width 1), largest over ranks."""
    g = s["grid"]
    procs = [P, 1, 1] if study == "strong" else [1, P, 1]
    periodic = [False, True, False]  # both scenes: -boundary_y periodic, z slip
    worst = 0
    for r in range(P):
        n, sides = [], []
        for d in range(3):
            c = r if procs[d] > 1 else 0
            m = g[d] // procs[d] + (1 if c < g[d] % procs[d] else 0)
            n.append(m)
            k = 0
            if procs[d] > 1:
                k += 1 if (c > 0 or periodic[d]) else 0
                k += 1 if (c < procs[d] - 1 or periodic[d]) else 0
            sides.append(k)
        gc = (n[0] + sides[0]) * (n[1] + sides[1]) * (n[2] + sides[2]) - n[0] * n[1] * n[2]
        worst = max(worst, gc)
    return worst

rows = []
def num(v):
    try:
        return int(v)
    except ValueError:
        try:
            return float(v)
        except ValueError:
            return v
if a.balance_only or a.plot_only:
    rows = [{k: num(v) for k, v in r.items()} for r in csv.DictReader(open(a.out + ".csv"))]
for scene in ([] if a.balance_only or a.plot_only else scenes):
    for study in ("strong", "weak"):
        ref = None
        for P in timing + checks:
            timed = P in timing
            s = run(scene, P, problem(scene, study, P), timed)
            lg = s["_log"]
            wall = s["wall_time_s"]
            if P == 1:
                ref = s
            sp = ref["wall_time_s"] / wall * (P if study == "weak" else 1)
            row = {"scene": scene, "study": study, "ranks": P, "kind": "timing" if timed else "check (oversubscribed)",
                   "grid": "x".join(map(str, s["grid"])), "wall_s": wall, "loadavg_before": s["_loadavg"],
                   "speedup": sp, "efficiency": sp / P,
                   "answer": answer(scene, s), "answer_rel_diff_vs_1": abs(answer(scene, s) - answer(scene, ref)) / abs(answer(scene, ref)),
                   "ghost_cells_rank_max": ghost_cells(scene, study, P, s) if P > 1 else 0}
            for st in ("Main Stage", "flow", "drag", "motion"):
                row["share_" + st.replace(" ", "_").lower()] = lg["stages"].get(st, {}).get("share", 0.0)
            name, nst = steps(scene, s)[0]
            row["step"] = name
            row["steps"] = nst
            row["msgs_per_rank_step_mean"] = lg["msg_total"] / P / nst
            row["msgs_per_rank_step_max"] = lg["msg_max_rank"] / nst
            row["bytes_per_rank_step_mean"] = lg["bytes_total"] / P / nst
            row["bytes_per_rank_step_max"] = lg["bytes_max_rank"] / nst
            row["reductions_per_step"] = lg["reductions"] / nst
            if scene == "bending":
                mo = lg["stages"].get("motion", {"messages": 0, "avg_len": 0})
                row["dem_msgs_per_rank_dem_step"] = mo["messages"] / P / s["steps"]
                row["dem_bytes_per_rank_dem_step"] = mo["messages"] * mo["avg_len"] / P / s["steps"]
                row["particles_per_rank_max"] = ""
                row["particles_per_rank_mean"] = ""
            else:
                row["particles_per_rank_max"] = s["particles_per_rank_max"]
                row["particles_per_rank_mean"] = s["particles_per_rank_mean"]
            rows.append(row)
            print(f"{scene:12s} {study:6s} P={P} {row['kind']:24s} wall {wall:7.3f} s  load {row['loadavg_before']}  "
                  f"speed-up {sp:5.2f}  eff {sp / P:5.2f}  msgs/rank/{name} {row['msgs_per_rank_step_mean']:8.1f}  "
                  f"bytes/rank/{name} {row['bytes_per_rank_step_mean']:10.0f}  diff {row['answer_rel_diff_vs_1']:.1e}",
                  flush=True)

if os.path.dirname(a.out):
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
keys = list(rows[0].keys()) if rows else []
for r in rows:
    for k in r:
        if k not in keys:
            keys.append(k)
with open(a.out + ".csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=keys, restval="")
    w.writeheader()
    w.writerows(rows)

# Load balance: PETSc's default decomposition against the weighted one (rank grid chosen too).
def decomp(s):
    return "x".join(map(str, s["procs"])) + " : x " + " ".join(map(str, s["ownership_x"])) + \
        " / y " + " ".join(map(str, s["ownership_y"])) + " / z " + " ".join(map(str, s["ownership_z"]))

brows = []
if a.plot_only and os.path.exists(a.out + "_balance.csv"):
    brows = [{k: num(v) for k, v in r.items()} for r in csv.DictReader(open(a.out + "_balance.csv"))]
if balance:
    for P in balance:
        if "permeability" in scenes:
            for b, wgt in (("none", None), ("particles", None), ("particles", 1.0)):
                extra = ["-balance", b] + (["-balance_particle_weight", str(wgt)] if wgt else [])
                s = run("permeability", P, extra, True)
                brows.append({"scene": "permeability", "ranks": P, "balance": b,
                              "weight": wgt if wgt else s["balance_particle_weight"], "decomposition": decomp(s),
                              "particles_max_mean": s["particle_imbalance"], "work_max_mean": s["work_imbalance"],
                              "cells_max_mean": s["cells_per_rank_max"] / s["cells_per_rank_mean"],
                              "measured_particle_time_max_mean": s["particle_time_imbalance"],
                              "wall_s": s["wall_time_s"], "loadavg_before": s["_loadavg"],
                              "answer": s["permeability_m2"]})
        if "bending" in scenes:
            # The bending bundle's spheres per rank for a decomposition, and the weighted one, from
            # the permeability scene on the bending geometry (same layout function, fibres of length Lz).
            geo = ["-domain_size", "0.002,0.00032,0.0032", "-da_grid_x", "20", "-da_grid_y", "4", "-da_grid_z", "16",
                   "-bundle_thickness", "0.00032", "-fibre_length", "0.0032"]
            q0 = run("permeability", P, geo, False)
            # -balance_min_width: the bending scene's DEM halo (0.096 mm here) must fit in every rank box.
            q = run("permeability", P, geo + ["-balance", "particles", "-balance_particle_weight", str(a.bending_weight),
                                              "-balance_min_width", "0.0001"], False)
            own = ["-da_ownership_" + c + " " + ",".join(map(str, q["ownership_" + c])) for c in "xyz"]
            for b, qq, extra in (("none", q0, []), ("particles (-da_ownership_* from -balance particles)", q,
                                                    [t for o in own for t in o.split()])):
                s = run("bending", P, ["-end_time", "0.0025", "-output_interval", "0"] + extra, True)
                brows.append({"scene": "bending", "ranks": P, "balance": b, "weight": a.bending_weight,
                              "decomposition": decomp(qq), "particles_max_mean": qq["particle_imbalance"],
                              "work_max_mean": "", "cells_max_mean": qq["cells_per_rank_max"] / qq["cells_per_rank_mean"],
                              "measured_particle_time_max_mean": "",
                              "wall_s": s["wall_time_s"], "loadavg_before": s["_loadavg"],
                              "answer": s["tip_displacement_m"]})
    for r in brows:
        print("balance", r, flush=True)
if brows and not a.plot_only:
    with open(a.out + "_balance.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(brows[0].keys()))
        w.writeheader()
        w.writerows(brows)

# Markdown tables.
with open(a.out + "_tables.md", "w") as f:
    f.write("| scene | study | ranks | kind | grid | wall s | load avg | speed-up | efficiency | flow | drag | motion | "
            "msgs/rank/step | bytes/rank/step (mean / max) | reductions/step | particles/rank max / mean | answer vs 1 rank |\n")
    f.write("|" + "---|" * 17 + "\n")
    for r in rows:
        pm = (f"{r['particles_per_rank_max']} / {r['particles_per_rank_mean']:.0f}" if r["particles_per_rank_max"] != "" else "n/a")
        f.write(f"| {r['scene']} | {r['study']} | {r['ranks']} | {r['kind']} | {r['grid']} | {r['wall_s']:.3f} | "
                f"{r['loadavg_before']} | {r['speedup']:.2f} | {r['efficiency']:.2f} | {r['share_flow']:.0%} | "
                f"{r['share_drag']:.0%} | {r['share_motion']:.0%} | {r['msgs_per_rank_step_mean']:.1f} per {r['step']} | "
                f"{r['bytes_per_rank_step_mean']:.0f} / {r['bytes_per_rank_step_max']:.0f} | {r['reductions_per_step']:.1f} | "
                f"{pm} | {(format(r['answer_rel_diff_vs_1'], '.1e') if r['study'] == 'strong' else 'other problem')} |\n")
    bend = [r for r in rows if r["scene"] == "bending" and r["ranks"] > 1]
    if bend:
        f.write("\nDEM (motion stage) per DEM step and rank:\n\n| study | ranks | messages | bytes |\n|---|---|---|---|\n")
        for r in bend:
            f.write(f"| {r['study']} | {r['ranks']} | {r['dem_msgs_per_rank_dem_step']:.2f} | "
                    f"{r['dem_bytes_per_rank_dem_step']:.0f} |\n")
    if brows:
        f.write("\n| scene | ranks | -balance | weight (cells/sphere) | rank grid : cells per rank | particles max/mean | "
                "cells max/mean | work max/mean (model) | measured sphere-work time max/mean | wall s | load avg | answer |\n")
        f.write("|" + "---|" * 12 + "\n")
        fm = lambda v, p=".3f": (format(v, p) if isinstance(v, float) else str(v))
        for r in brows:
            f.write(f"| {r['scene']} | {r['ranks']} | {r['balance']} | {r['weight']} | {r['decomposition']} | "
                    f"{fm(r['particles_max_mean'])} | {fm(r['cells_max_mean'])} | {fm(r['work_max_mean'])} | "
                    f"{fm(r['measured_particle_time_max_mean'])} | "
                    f"{r['wall_s']:.3f} | {r['loadavg_before']} | {r['answer']:.12g} |\n")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib missing (apt-get install python3-matplotlib): no PNG; CSV and tables written")
    sys.exit(0)
fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
for scene, mk in (("permeability", "o"), ("bending", "s")):
    for study, ls in (("strong", "-"), ("weak", "--")):
        rs = [r for r in rows if r["scene"] == scene and r["study"] == study]
        if not rs:
            continue
        P = [r["ranks"] for r in rs]
        ax[0].plot(P, [r["wall_s"] for r in rs], ls, marker=mk, label=f"{scene} {study}")
        step = "Picard it." if scene == "permeability" else "fluid step"
        ax[1].plot([r["ranks"] for r in rs if r["ranks"] > 1], [r["bytes_per_rank_step_mean"] for r in rs if r["ranks"] > 1],
                   ls, marker=mk, label=f"{scene} {study} (per {step})")
for x in ax:
    x.set_xscale("log", base=2)
    x.set_xlabel("ranks")
    x.axvspan(max(timing) + 0.5, max(timing + checks) * 1.2, color="0.9", zorder=0)
    x.legend(fontsize=8)
ax[0].set_ylabel("wall time, s")
ax[0].set_yscale("log")
ax[0].set_title(f"wall time (shaded: oversubscribed on 2 cores, checks not timings)", fontsize=9)
ax[1].set_ylabel("bytes sent per rank per step (PETSc log)")
ax[1].set_yscale("log")
ax[1].set_title("communication volume per rank per step", fontsize=9)
fig.tight_layout()
fig.savefig(a.out + ".png", dpi=110)
print("wrote", a.out + ".csv", a.out + "_tables.md", a.out + ".png")
