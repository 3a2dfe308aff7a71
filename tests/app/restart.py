#!/usr/bin/env python3
"""Checkpoint/restart of the bending scene through the executable:
  - a run stopped half way with a checkpoint (2 ranks) and resumed on 3 ranks with
    -balance particles ends where the uninterrupted 1-rank run ends (tip, drag, step
    count, history: 1e-8), and its particle, field and bond series hold the
    uninterrupted run's steps once each, even where a run had gone on past the
    checkpoint;
  - the run killed (SIGKILL) while checkpointing every step always leaves a
    checkpoint.h5 that restarts (the previous one stays valid while a new one is written);
  - a fluid step that fails keeps the last good state (last_good.h5), and resuming
    from it ends where the uninterrupted run ends;
  - a truncated, bit-flipped, non-HDF5, missing or incompatible checkpoint, and an
    -end_time before the checkpoint, are refused: one error line, non-zero exit,
    no summary.json.
The case is tests/app/bending.py's (input/bending.opts, stiffer bonds, faster inlet)."""
import json, os, shutil, signal, struct, subprocess, sys, tempfile, time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from apptest import EXE, SRC, Checks, fibreperm, input_file

sys.path.insert(0, os.path.join(SRC, "jobs"))
import fibrepost

check = Checks()
CASE = ["-options_file", input_file("bending.opts"), "-bond_normal_stiffness", "1.85e12",
        "-inlet_velocity", "0.05", "-couple_interval", "10000", "-output_interval", "0.0005",
        "-flow_linear_rtol", "1e-12", "-flow_picard_rtol", "1e-12"]
T_END, T_HALF = "0.002", "0.001"
work = tempfile.mkdtemp(prefix="fibreperm_restart_")


def run(ranks, name, *extra):
    """The case on RANKS ranks into WORK/NAME (which may already hold a run to continue)."""
    s, p, out = fibreperm(ranks, *CASE, *extra, out=os.path.join(work, name))
    if s is None:
        print(p.stdout[-3000:], p.stderr[-3000:])
    return s, out, p


def history(out):
    rows = open(os.path.join(out, "history.csv")).read().strip().split("\n")
    return rows[0], {round(float(r.split(",")[0]), 9): [float(v) for v in r.split(",")[1:]] for r in rows[1:]}


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


KEYS = ("tip_displacement_m", "mean_tip_displacement_x_m", "mean_tip_displacement_m", "drag_per_length_N_per_m",
        "simulated_time_s")


def same_end(s, ref, what):
    worst = max(rel(s[k], ref[k]) for k in KEYS)
    check(worst < 1e-8 and s["steps"] == ref["steps"],
          f"{what}: ends where the uninterrupted run ends (worst relative difference {worst:.1e} over {', '.join(KEYS)}; "
          f"{s['steps']} vs {ref['steps']} DEM steps)")


def same_history(out, ref_out, what):
    h0, ref = history(ref_out)
    h1, got = history(out)
    missing = [t for t in ref if t not in got]
    worst = max((rel(a, b) for t in ref if t in got for a, b in zip(ref[t], got[t])), default=1.0)
    check(h0 == h1 and not missing and worst < 1e-8,
          f"{what}: history.csv has every row of the uninterrupted run (missing {len(missing)}, worst {worst:.1e})")


def series_times(out, kind="particles"):
    return [t for t, _ in fibrepost.series(os.path.join(out, f"{kind}_series.h5"))]


def same_series(out, ref_out, what):
    """Every series holds the uninterrupted run's steps, once each, with its particles."""
    for kind in ("particles", "fields", "bonds"):
        got, want = series_times(out, kind), series_times(ref_out, kind)
        xmf = open(os.path.join(out, f"{kind}_series.xmf")).read().count("<Time ")
        check(len(got) == len(want) == xmf and max(abs(a - b) for a, b in zip(got, want)) < 1e-12,
              f"{what}: {kind}_series has the uninterrupted run's {len(want)} steps once each "
              f"({len(got)} in the file, {xmf} in the index)")
    worst = 0.0
    for k in range(len(series_times(ref_out))):
        a, b = fibrepost.particles(ref_out, step=k), fibrepost.particles(out, step=k)
        for name in ("position", "force_drag", "force_bond"):
            worst = max(worst, float(abs(a[name] - b[name]).max() / abs(a[name]).max()))
    check(worst < 1e-8, f"{what}: the series' particles, drag and bond forces are the uninterrupted run's "
          f"(worst {worst:.1e})")


# --- uninterrupted reference on 1 rank; half run on 2 ranks with checkpoints; resume on 3 ranks.
ref, ref_out, _ = run(1, "full", "-end_time", T_END)
check(ref is not None, "uninterrupted run on 1 rank")
half, half_out, _ = run(2, "half", "-end_time", T_HALF, "-checkpoint_interval", "0.0005")
ck = os.path.join(half_out, "checkpoint.h5")
check(half is not None and half["checkpoints_written"] >= 2 and os.path.exists(ck) and
      not os.path.exists(ck + ".partial"),
      f"half run on 2 ranks wrote checkpoints ({half and half['checkpoints_written']}, {half and half['checkpoint_bytes']:.0f} "
      "bytes), no .partial left")
shutil.copytree(half_out, os.path.join(work, "resumed"))
# A run that went on past the checkpoint (as a crashed one would) leaves series steps
# after it: the resumed run must replace them, not keep them twice.
ahead, _, _ = run(2, "resumed", "-end_time", "0.0015", "-restart", ck)
check(ahead is not None and len(series_times(os.path.join(work, "resumed"))) == 4,
      "a run past the checkpoint left series steps after it (to 0.0015 s)")
# The resumed run also balances its decomposition (-balance particles): another
# decomposition than the writer's, and the balanced answer must equal the default one.
s, resumed_out, p = run(3, "resumed", "-end_time", T_END, "-restart", ck, "-balance", "particles")
check(s is not None and "restart from" in p.stdout, "restart on 3 ranks with -balance particles ran")
if s and ref:
    check(abs(s["restart_time_s"] - half["simulated_time_s"]) < 1e-15, f"resumed at t = {s['restart_time_s']:.6g} s")
    check(s["balance"] == "particles" and s["particle_imbalance"] < 1.5,
          f"balanced: spheres per rank max {s['particles_per_rank_max']}, mean {s['particles_per_rank_mean']:.1f} "
          f"(imbalance {s['particle_imbalance']:.3f})")
    same_end(s, ref, "restart 2 -> 3 balanced ranks")
    same_history(resumed_out, ref_out, "restart 2 -> 3 balanced ranks")
    same_series(resumed_out, ref_out, "restart 2 -> 3 balanced ranks")

# --- killed (SIGKILL) while checkpointing every fluid step (1000 DEM steps):
# checkpoint.h5 always restarts. Whether a kill lands inside a write is timing:
# a leftover .partial shows it did. The killed run is long enough to be still
# running at the last kill (end 0.0003 s was reached within 0.83 s on a fast
# phase of this machine), and the resumed one ends after any checkpoint it can leave.
mid_write = 0
KILLS = (0.0, 0.37, 0.83)
for k, delay in enumerate(KILLS):
    out = os.path.join(work, f"killed{k}")
    fast = ["-end_time", "0.0008", "-couple_interval", "1000", "-flow_picard_rtol", "1e-8", "-flow_linear_rtol", "1e-10"]
    proc = subprocess.Popen(["mpirun", "--oversubscribe", "-n", "2", EXE, *CASE, *fast, "-checkpoint_interval", "1e-9",
                             "-output_dir", out],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    ck_k = os.path.join(out, "checkpoint.h5")
    t0 = time.time()
    while not os.path.exists(ck_k) and time.time() - t0 < 120 and proc.poll() is None:
        time.sleep(0.01)
    time.sleep(delay)
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        check(False, f"kill {k}: the run had already stopped (exit {proc.poll()})")
    proc.wait()
    subprocess.run(["pkill", "-KILL", "-f", out])  # ranks outside mpirun's process group
    time.sleep(0.2)
    mid_write += os.path.exists(ck_k + ".partial")
    if not os.path.exists(ck_k):
        check(False, f"kill {k}: no checkpoint.h5 was written within 120 s")
        continue
    s_k, _, p_k = run(1, f"killed{k}_resumed", "-restart", ck_k, *fast, "-end_time", "0.0009")
    check(s_k is not None, f"kill {k} ({delay} s after the first checkpoint, SIGKILL): checkpoint.h5 is valid and "
          f"resumes{' from t = %.4g s' % s_k['restart_time_s'] if s_k else ''}"
          f"{' (killed inside a write: .partial left)' if os.path.exists(ck_k + '.partial') else ''}")
print(f"{mid_write} of {len(KILLS)} kills landed inside a checkpoint write")

# --- a failing fluid step keeps the last good state, which resumes to the uninterrupted end.
_, bad_out, p = run(2, "failing", "-end_time", T_END, "-restart", ck, "-flow_linear_max_it", "1")
lg = os.path.join(bad_out, "last_good.h5")
err = [l for l in (p.stdout + p.stderr).split("\n") if l.startswith("fibreperm: error:")]
check(p.returncode != 0 and len(err) == 1 and "last_good.h5" in err[0] and os.path.exists(lg) and
      not os.path.exists(os.path.join(bad_out, "summary.json")),
      f"failed fluid step: exit {p.returncode}, one error line naming the last good state, no summary ({err[:1]})")
if os.path.exists(lg) and ref:
    s, _, _ = run(2, "from_last_good", "-end_time", T_END, "-restart", lg)
    check(s is not None, "resume from last_good.h5 on 2 ranks ran")
    if s:
        same_end(s, ref, "resume from last_good.h5")


# --- refused checkpoints.
def refused(path, what, expect, *extra):
    _, p, out = fibreperm(2, *CASE, "-end_time", T_END, "-restart", path, *extra,
                          out=os.path.join(work, "refused_" + what.replace(" ", "_")))
    text = p.stdout + p.stderr
    err = [l for l in text.split("\n") if l.startswith("fibreperm: error:")]
    ok = (p.returncode != 0 and len(err) == 1 and expect in err[0] and "-restart" in err[0] and
          not os.path.exists(os.path.join(out, "summary.json")) and "PETSC ERROR" not in text)
    check(ok, f"{what}: refused ({err[0] if err else 'no error line'})")


if os.path.exists(ck):
    data = open(ck, "rb").read()
    trunc = os.path.join(work, "truncated.h5")
    open(trunc, "wb").write(data[: len(data) // 2])
    refused(trunc, "truncated file", "")
    # Flip one byte inside a particle record: the sphere radius 40 um is stored in every record.
    pattern = struct.pack("<d", 80e-6 / 2)
    at = data.find(pattern)
    check(at > 0, "particle radius found in the checkpoint's records")
    flipped = bytearray(data)
    flipped[at + 3] ^= 0x10
    flip = os.path.join(work, "flipped.h5")
    open(flip, "wb").write(bytes(flipped))
    refused(flip, "one flipped byte", "checksum")
    text = os.path.join(work, "text.h5")
    open(text, "w").write("not a checkpoint\n")
    refused(text, "text file", "not an HDF5 file")
    refused(os.path.join(work, "missing.h5"), "missing file", "no such")
    refused(ck, "another grid", "grid", "-da_grid_x", "24")
    refused(ck, "another effect set", "effects", "-effects", "breakage")
    refused(ck, "end time before the checkpoint", "not after the checkpoint", "-end_time", "0.0005")

if check.failed == 0:
    shutil.rmtree(work, ignore_errors=True)
check.finish()
