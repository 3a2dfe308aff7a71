#!/usr/bin/python3
"""The files a user opens after a bending run, read with h5py and jobs/fibrepost.py:
  - with -output_interval, particles_series, fields_series and bonds_series hold one
    step per output time (at least 10), each series' XDMF index lists the same times
    as its HDF5 file and as history.csv;
  - particles.h5 holds force_drag and force_pressure_gradient, whose sum over the
    particles is the total fluid force of the summary (1e-10 relative), force_bond,
    and no dataset of an effect that did not run; a run without the pressure-gradient
    force has no force_pressure_gradient;
  - displacement is the position less the start position (zero at the first step; its
    largest horizontal value at the top spheres is the summary's tip displacement),
    fibre_id is id // spheres_per_fibre;
  - bonds.h5 holds every bond of the fibres as a segment between two sphere centres,
    broken ones flagged (as many as the summary's broken_bonds), intact ones below
    their strength;
  - the series on 1 and 2 ranks agree to 1e-8 (sorted by id);
  - fibrepost reads history and summary as the files hold them, compare() finds no
    difference between a run and its copy and finds the missing force in the other,
    and its plots are written.
The case is tests/app/bending.py's with a shorter end."""
import os, re, shutil, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "common"))
from apptest import SRC, Checks, fibreperm, input_file

sys.path.insert(0, os.path.join(SRC, "jobs"))
import h5py
import numpy as np
import fibrepost as fp

check = Checks()
CASE = ["-options_file", input_file("bending.opts"), "-bond_normal_stiffness", "1.85e12", "-inlet_velocity", "0.05",
        "-couple_interval", "10000", "-end_time", "0.001", "-output_interval", "0.0001",
        "-flow_linear_rtol", "1e-12", "-flow_picard_rtol", "1e-12"]
work = tempfile.mkdtemp(prefix="fibreperm_outputs_")


def run(ranks, name, *extra):
    s, p, out = fibreperm(ranks, *CASE, *extra, out=os.path.join(work, name))
    if s is None:
        print(p.stdout[-2000:], p.stderr[-2000:])
    return s, out


def xmf_times(path):
    return [float(t) for t in re.findall(r'<Time Value="([^"]+)"', open(path).read())]


def rel(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


s1, out1 = run(1, "np1")
s2, out2 = run(2, "np2")
check(s1 is not None and s2 is not None, "the bending case ran on 1 and 2 ranks")
if s1 is None or s2 is None:
    check.finish()

# --- series: one step per output time, the index and the file agree.
hist_t = fp.history(out1)["time_s"]
for kind in ("particles", "fields", "bonds"):
    h5 = os.path.join(out1, f"{kind}_series.h5")
    steps = fp.series(h5)
    xt = xmf_times(os.path.join(out1, f"{kind}_series.xmf"))
    check(len(steps) >= 10 and len(steps) == len(xt) == len(hist_t) and
          max(abs(a - b) for a, (b, _) in zip(xt, steps)) < 1e-14 and max(abs(hist_t - [t for t, _ in steps])) < 1e-12,
          f"{kind}_series: {len(steps)} steps, the XDMF index lists the same {len(xt)} times as the HDF5 file and "
          f"history.csv ({len(hist_t)} rows)")
check(s1["series_steps"] == len(hist_t) and s1["series_write_s"] < 0.05 * s1["wall_time_s"],
      f"summary: {s1['series_steps']} series steps, written in {s1['series_write_s']:.3f} s of {s1['wall_time_s']:.2f} s "
      f"({100 * s1['series_write_s'] / s1['wall_time_s']:.1f} %, under 5 %)")

# --- forces per particle: the summary's total, only the effects that ran.
p = fp.particles(out1)
names = set(p)
check({"force_drag", "force_pressure_gradient", "force_bond", "fibre_id", "displacement"} <= names and
      not names & {"force_buoyancy", "force_viscous", "force_contact"},
      f"particles.h5: {', '.join(sorted(n for n in names if n.startswith('force_')))} (no buoyancy, viscous or contact "
      "dataset: those effects did not run)")
total = (p["force_drag"] + p["force_pressure_gradient"]).sum(axis=0)
want = np.array([s1["fluid_force_x_N"], s1["fluid_force_y_N"], s1["fluid_force_z_N"]])
err = np.max(np.abs(total - want)) / np.linalg.norm(want)
check(err < 1e-10, f"sum of force_drag + force_pressure_gradient = the summary's fluid force "
      f"({total[0]:.6e} N along x; difference {err:.1e} of |F|)")
# A bond pushes its two ends apart equally: the bond forces sum to zero.
fb = p["force_bond"]
check(np.max(np.abs(fb)) > 0 and np.max(np.abs(fb.sum(axis=0))) < 1e-9 * np.max(np.abs(fb)),
      f"force_bond: largest {np.max(np.abs(fb)):.3e} N, sum over the spheres {np.max(np.abs(fb.sum(axis=0))):.1e} N")

# --- ids, fibres, displacement.
spf = s1["spheres_per_fibre"]
check(np.array_equal(p["fibre_id"], np.floor(p["id"] / spf)), f"fibre_id = id // {spf} for all {len(p['id'])} spheres")
p0 = fp.particles(out1, step=0)
check(np.max(np.abs(p0["displacement"])) == 0.0, "displacement is zero at the first step")
top = (p["id"] % spf) == spf - 1
tip = np.max(np.hypot(p["displacement"][top, 0], p["displacement"][top, 1]))
check(abs(tip / s1["tip_displacement_m"] - 1) < 1e-12,
      f"largest horizontal displacement of the top spheres {tip:.6e} m = summary tip_displacement_m")
moved = p["position"] - p0["position"]
check(rel(p["displacement"], moved) < 1e-12, "displacement = position - position at the first step")

# --- bonds: every bond of the chains, between two sphere centres.
b = fp.bonds(out1)
nbonds = s1["fibres"] * (spf - 1)
pts = b["position"]
first, second = pts[0::2], pts[1::2]
length = np.linalg.norm(second - first, axis=1)
spacing = s1["fibre_length"] / spf  # a segment per sphere
on = lambda q: np.min(np.linalg.norm(p["position"][None, :, :] - q[:, None, :], axis=2), axis=1)
check(len(b["connectivity"]) == nbonds and np.array_equal(b["connectivity"].ravel(), np.arange(2 * nbonds)) and
      np.max(on(first)) < 1e-15 and np.max(on(second)) < 1e-12 and np.max(np.abs(length / spacing - 1)) < 0.05,
      f"bonds.h5: {len(b['connectivity'])} segments ({s1['fibres']} fibres x {spf - 1}) between sphere centres, "
      f"length {length.min():.4e}-{length.max():.4e} m (segment {spacing:.4e} m)")
check(np.all(b["broken"] == 0) and np.max(np.abs(b["normal_stress"])) > 0,
      f"bond stresses written (largest normal {np.max(np.abs(b['normal_stress'])):.3e} Pa), none broken")

# --- broken bonds stay in bonds.h5 (flagged), intact ones below their strength; 2 ranks.
s4, out4 = run(2, "breakage", "-effects", "breakage", "-bond_tensile_strength", "1.2e5")
if check(s4 is not None and s4["broken_bonds"] > 0, f"a run with breakage broke {s4 and s4['broken_bonds']} bonds"):
    b4 = fp.bonds(out4)
    intact = b4["broken"] == 0
    check(len(b4["broken"]) == nbonds and int(b4["broken"].sum()) == s4["broken_bonds"] and
          np.max(b4["normal_stress_ratio"][intact]) < 1 and np.max(b4["normal_stress_ratio"][intact]) > 0.1,
          f"bonds.h5 after breakage: {len(b4['broken'])} segments, {int(b4['broken'].sum())} flagged broken (summary: "
          f"{s4['broken_bonds']}), intact ones at most {np.max(b4['normal_stress_ratio'][intact]):.3f} of the strength")
    first_step = fp.bonds(out4, step=0)
    check(first_step["broken"].sum() == 0, "no bond is broken at the first series step")

# --- 1 rank = 2 ranks.
worst = 0.0
for k, _ in enumerate(fp.series(os.path.join(out1, "particles_series.h5"))):
    a, c = fp.particles(out1, step=k), fp.particles(out2, step=k)
    worst = max(worst, rel(c["position"], a["position"]), rel(c["force_drag"], a["force_drag"]))
check(worst < 1e-8, f"particles_series on 2 ranks = 1 rank (worst relative difference {worst:.1e})")
f1, f2 = fp.fields(out1, step=5), fp.fields(out2, step=5)
check(rel(f2["velocity"], f1["velocity"]) < 1e-8 and rel(f2["pressure"], f1["pressure"]) < 1e-8,
      "fields_series step 5 on 2 ranks = 1 rank")
b2 = fp.bonds(out2)
check(len(b2["normal_stress"]) == nbonds and
      rel(np.sort(b2["normal_stress"]), np.sort(b["normal_stress"])) < 1e-8,
      "bonds.h5 on 2 ranks holds the same bonds and stresses as on 1 rank")

# --- without the pressure-gradient force, no dataset for it.
s3, out3 = run(1, "no_gradp", "-effects_off", "pressure_gradient_force", "-end_time", "0.0002")
p3 = fp.particles(out3) if s3 else {}
check(s3 is not None and "force_drag" in p3 and "force_pressure_gradient" not in p3,
      "-effects_off pressure_gradient_force: particles.h5 has force_drag and no force_pressure_gradient")

# --- fibrepost: readers, comparison, plots.
raw = open(os.path.join(out1, "history.csv")).read().split("\n")
check(len(hist_t) == len(raw) - 2 and abs(fp.history(out1)["tip_displacement_m"][-1] - float(raw[-2].split(",")[1])) == 0,
      "fibrepost.history reads every row of history.csv")
copy = os.path.join(work, "copy")
shutil.copytree(out1, copy)
same = [r for r in fp.compare(out1, copy) if fp.differs(r, 1e-12)]
diff = {r[0] for r in fp.compare(out1, out3) if fp.differs(r, 1e-8)}
check(not same and {"tip_displacement_m", "simulated_time_s"} <= diff,
      f"compare: a run and its copy agree on every key; the shorter run without the pressure-gradient force "
      f"differs in {len(diff)} keys")
pics = [fp.plot_fibres(out1, os.path.join(work, "fibres.png"), step=3),
        fp.plot_tip([out1, out2], os.path.join(work, "tip.png"))]
check(all(os.path.getsize(x) > 10000 for x in pics), "fibrepost plots the fibres and the tip history (PNG)")
cli = subprocess.run([sys.executable, os.path.join(SRC, "jobs", "fibrepost.py"), "compare", out1, copy],
                     capture_output=True, text=True)
check(cli.returncode == 0 and "0 of" in cli.stdout, "jobs/fibrepost.py compare RUN COPY exits 0")
shutil.rmtree(work, ignore_errors=True)
check.finish()
