#!/usr/bin/env python3
"""Application test of the bending scene through the executable (seed Fig. 4-5):
the summary carries the contract keys, the run ends at -end_time to within one DEM
step, the final tip displacement agrees with Euler-Bernoulli under the fluid loads
measured on the spheres (within 3 %; the uniform-load q L^4/(8 E I) within 10 %),
and a run on 1 and on 2 ranks agree to 1e-8 relative.
The case is input/bending.opts with stiffer bonds (10 x k_bn: the fibres settle
10 x faster) and a faster inlet, so it is near steady within a few ms.
Usage: bending.py NRANKS (the rank count of this ctest entry; the comparison run
uses the other of 1 and 2)."""
import os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from apptest import Checks, fibreperm, input_file

check = Checks()
np = sys.argv[1] if len(sys.argv) > 1 else "1"
other = "2" if np == "1" else "1"


CASE = ["-bond_normal_stiffness", "1.85e12", "-inlet_velocity", "0.05", "-end_time", "0.007",
        "-couple_interval", "10000", "-output_interval", "0.0005",
        "-flow_linear_rtol", "1e-12", "-flow_picard_rtol", "1e-12"]

def run(ranks, *extra):
    s, p, out = fibreperm(ranks, "-options_file", input_file("bending.opts"), *extra)
    print(p.stdout)
    if s is None:
        print(p.stderr)
    return s, out, p

s, out, _ = run(np, *CASE)
check(s is not None, f"bending scene ran on {np} rank(s)")
if s:
    for k in ("scene", "effects", "ranks", "grid", "wall_time_s", "converged", "tip_displacement_m", "steps",
              "simulated_time_s", "fluid_steps", "dem_dt_s", "fluid_dt_s", "couple_interval",
              "drag_per_length_N_per_m", "load_per_length_N_per_m", "beam_theory_tip_displacement_m",
              "reynolds_number", "drag_closure"):
        check(k in s, f"bending summary has '{k}'")
    check(s["scene"] == "bending" and s["converged"] is True and "damping" not in s["effects"],
          f"scene bending, converged, effects {s['effects']} (no damping by default)")
    check(s["fluid_steps"] * s["couple_interval"] >= s["steps"] and abs(s["fluid_dt_s"] / (s["couple_interval"] * s["dem_dt_s"]) - 1) < 1e-12,
          f"{s['steps']} DEM steps in {s['fluid_steps']} fluid steps of at most {s['couple_interval']}")
    check(abs(s["simulated_time_s"] - 0.007) <= 0.5 * s["dem_dt_s"] * (1 + 1e-9),
          f"simulated {s['simulated_time_s']:.9g} s = end time 0.007 s to within half a DEM step ({s['dem_dt_s']:.3g} s)")
    check("pressure_gradient_force" in s["effects"], "the pressure-gradient force is on by default (Model A)")
    tip, th = s["mean_tip_displacement_x_m"], s["beam_theory_tip_displacement_m"]
    disc = s["beam_theory_discrete_tip_displacement_m"]
    err = tip / th - 1
    check(s["tip_displacement_m"] > 1e-2 * s["fibre_diameter"], f"measurable deflection: tip {s['tip_displacement_m']:.4g} m")
    check(abs(tip / disc - 1) < 0.03, f"mean tip {tip:.5g} m vs Euler-Bernoulli under the measured sphere loads "
          f"{disc:.5g} m ({tip / disc - 1:+.2%}, 3 %)")
    check(abs(err) < 0.10, f"mean tip {tip:.5g} m vs q L^4/(8EI) {th:.5g} m with measured q = "
          f"{s['load_per_length_N_per_m']:.4g} N/m ({err:+.2%}, 10 %)")
    check(0.2 < s["drag_per_length_N_per_m"] / s["load_per_length_N_per_m"] < 1,
          f"the load is drag ({s['drag_per_length_N_per_m']:.4g} N/m) plus the pressure-gradient force")
    rows = open(os.path.join(out, "history.csv")).read().strip().split("\n")
    check(rows[0] == "time_s,tip_displacement_m,mean_tip_displacement_m" and len(rows) == 16,
          f"history.csv has the tip history ({len(rows) - 1} rows)")
    last = [float(v) for v in rows[-1].split(",")]
    check(abs(last[1] / s["tip_displacement_m"] - 1) < 1e-8, "last history row is the final tip displacement")
    times = [float(r.split(",")[0]) for r in rows[1:]]
    check(all(abs(t - 0.0005 * k) <= 0.5 * s["dem_dt_s"] * (1 + 1e-9) for k, t in enumerate(times)),
          "history rows at 0, 0.5, ..., 7 ms (to within half a DEM step)")
    # Near steady: the tip moved less than 3 % over the last 1 ms.
    prev = [float(v) for v in rows[-3].split(",")]
    check(abs(last[2] / prev[2] - 1) < 0.03, f"near steady: mean tip {prev[2]:.5g} -> {last[2]:.5g} m over the last rows")

    s2, _, _ = run(other, *CASE)
    check(s2 is not None, f"bending scene ran on {other} rank(s)")
    if s2:
        for k in ("tip_displacement_m", "mean_tip_displacement_m", "drag_per_length_N_per_m"):
            rel = abs(s2[k] / s[k] - 1)
            check(rel < 1e-8, f"{k} on {np} and {other} ranks: {s[k]:.12g} vs {s2[k]:.12g} (rel {rel:.1e}, 1e-8)")
        check(s2["steps"] == s["steps"], "same DEM step count on both rank counts")

# Divergence is a clear error: a DEM step above the critical one is refused,
# and a blown-up run exits non-zero without a summary.
s, out, p = run(np, "-end_time", "1e-4", "-dem_dt", "1e-6")
check(s is None and p.returncode != 0 and "dem_dt" in p.stderr and not os.path.exists(os.path.join(out, "summary.json")),
      "-dem_dt above critical: non-zero exit naming -dem_dt, no summary")

# The default coupling interval (input/bending.opts as shipped, to 3 ms): a fluid step is
# at most 1/20 of the fibres' first bending period, computed here from the summary's
# E I, the fibre's mass per length and the beam length (cantilever: omega_1 =
# 1.8751^2 sqrt(EI / (rho A L^4))), so a period holds at least 20 fluid steps.
s, out, p = run(np, "-end_time", "0.003")
check(s is not None, "input/bending.opts with the default coupling interval ran")
if s:
    import math
    rho_a = 1500 * math.pi * s["fibre_diameter"] ** 2 / 4
    t1 = 2 * math.pi / (1.8751041 ** 2 * math.sqrt(s["bending_stiffness_N_m2"] / (rho_a * s["beam_length_m"] ** 4)))
    check(abs(s["first_bending_period_s"] / t1 - 1) < 1e-6,
          f"first bending period {s['first_bending_period_s']:.6g} s = 2 pi / omega_1 = {t1:.6g} s")
    check(s["fluid_dt_s"] <= t1 / 20 * (1 + 1e-12) and s["fluid_dt_s"] > t1 / 20 - 2 * s["dem_dt_s"],
          f"default fluid step {s['fluid_dt_s']:.5g} s = T1/20 = {t1 / 20:.5g} s to within a DEM step "
          f"({t1 / s['fluid_dt_s']:.2f} fluid steps per period)")
    check(s["fluid_steps"] >= math.floor(20 * 0.003 / t1), f"{s['fluid_steps']} fluid steps in 3 ms (>= 20 per period)")
check.finish()
