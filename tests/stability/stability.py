#!/usr/bin/env python3
"""Hard cases that stay stable (issue 5, docs/stability.md), through the executable.
Each case either ends with a bounded, finite, conserving result (rc 0, converged,
every number in summary.json finite, no 'nan'/'inf' in stdout, stderr or history.csv)
or is refused with exactly one 'fibreperm: error:' line, a non-zero exit and no
summary.json. Every run has a timeout.
Usage: stability.py GROUP   (flow | dem | bending)"""
import json, math, os, re, subprocess, sys, tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from apptest import EXE as exe, SRC as src, Checks

check = Checks()
group = sys.argv[1] if len(sys.argv) > 1 else "flow"
BAD = re.compile(r"\b(nan|-?inf|infinity)\b", re.I)



def run(np, opts, *extra, timeout=120):
    out = tempfile.mkdtemp(prefix="stab_")
    cmd = ["mpirun", "--oversubscribe", "-n", str(np), exe, "-options_file",
           os.path.join(src, "input", opts), "-output_dir", out, *extra]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        rc, so, se = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        rc, so, se = "timeout", str(e.stdout or ""), str(e.stderr or "")
    summ = None
    path = os.path.join(out, "summary.json")
    if os.path.exists(path):
        bad = []
        summ = json.load(open(path), parse_constant=lambda c: bad.append(c) or float("nan"))
        if bad:
            summ["_nonfinite_constants"] = bad
    hist = ""
    if os.path.exists(os.path.join(out, "history.csv")):
        hist = open(os.path.join(out, "history.csv")).read()
    return dict(rc=rc, out=so, err=se, s=summ, hist=hist, dir=out, cmd=" ".join(extra))


def finite_numbers(v):
    if isinstance(v, bool) or v is None or isinstance(v, str):
        return True
    if isinstance(v, (int, float)):
        return math.isfinite(v)
    if isinstance(v, list):
        return all(finite_numbers(x) for x in v)
    if isinstance(v, dict):
        return all(finite_numbers(x) for x in v.values())
    return True


def ok_run(name, r):
    """A completed run: rc 0, converged, finite summary, no nan/inf printed."""
    s = r["s"]
    good = r["rc"] == 0 and s is not None and s.get("converged") is True
    check(good, f"{name}: ran to completion (rc {r['rc']}) and converged")
    if not good:
        print(r["out"][-2000:], r["err"][-2000:])
        return None
    check(finite_numbers(s) and "_nonfinite_constants" not in s, f"{name}: every number in summary.json finite")
    check(not BAD.search(r["out"]) and not BAD.search(r["err"]) and not BAD.search(r["hist"]),
          f"{name}: no nan/inf in stdout, stderr or history.csv")
    return s


def refused(name, r, want):
    lines = [l for l in r["err"].splitlines() if "fibreperm: error:" in l]
    ok = (r["rc"] not in (0, "timeout") and len(lines) == 1 and want in lines[0] and r["s"] is None
          and not os.path.exists(os.path.join(r["dir"], "summary.json")) and not BAD.search(r["out"]))
    check(ok, f"{name}: refused with rc {r['rc']}, one error line naming '{want}', no summary: "
              f"{lines[0] if lines else r['err'][-300:]}")


def fluid_checks(name, s, U, h):
    div = s["max_divergence_per_s"]
    check(div < 1e-6 * U / h, f"{name}: max div(nU) {div:.3g} 1/s < 1e-6 U/h = {1e-6 * U / h:.3g}")
    if "solid_volume_error" in s:
        check(abs(s["solid_volume_error"]) < 1e-10, f"{name}: solid volume error {s['solid_volume_error']:.2e} (< 1e-10)")
    check("porosity_floor_hits" in s and s["min_cell_porosity"] > 0,
          f"{name}: porosity floor hits {s.get('porosity_floor_hits')}, min cell porosity {s.get('min_cell_porosity', 0):.4g}")
    check(s["permeability_m2"] > 0 and s["pressure_drop_Pa"] > 0,
          f"{name}: K = {s['permeability_m2']:.4e} m^2 (K/d^2 {s['dimensionless_permeability']:.4e}), dp {s['pressure_drop_Pa']:.4g} Pa")


PERM = "permeability.opts"
EQ = ["-fibre_sphere_spacing", "0.6666666667"]
H = 0.015 / 96  # permeability.opts cell size along x

if group == "flow":
    # Dense and loose bundles.
    for n, extra in (("0.35", EQ), ("0.35", []), ("0.95", EQ), ("0.95", [])):
        name = f"n = {n}" + (" s = 2/3" if extra else " s = 1")
        s = ok_run(name, run(2, PERM, "-fibre_porosity", n, *extra))
        if s:
            fluid_checks(name, s, 0.01, H)
            check(abs(s["achieved_porosity"] - float(n)) < 0.02, f"{name}: achieved porosity {s['achieved_porosity']:.4f}")
    # Inertial flow, Re = rho U d / mu = 100 on the fibre diameter. The Picard iteration
    # contracts slowly (about 0.96 per step near the end; 30 steps to 1e-8): too few
    # steps must be refused, the defaults must converge (they stalled near 2e-6 while
    # the linear tolerance ignored the contraction).
    r = run(1, PERM, "-inlet_velocity", "1.25", "-flow_picard_max_it", "10")
    refused("Re 100 with -flow_picard_max_it 10", r, "flow")
    name = "Re 100 (default caps)"
    s = ok_run(name, run(2, PERM, "-inlet_velocity", "1.25"))
    if s:
        fluid_checks(name, s, 1.25, H)
        check(1e-3 < s["dimensionless_permeability"] < 0.022,
              f"{name}: apparent K/d^2 {s['dimensionless_permeability']:.4e} below the creeping-flow 0.022 (inertia)")
    # Fibres exactly on cell faces (x, y, z), on the periodic boundary y = 0 and on
    # the rank cuts x = 4, 6, 8 mm: pitch 0.2 mm = 2 h, hexagonal rows on y = 0.
    face = ["-domain_size", "0.012,0.0008,0.0008", "-da_grid_x", "120", "-da_grid_y", "8", "-da_grid_z", "20",
            "-bundle_thickness", "0.0042", "-fibre_porosity", "0.87433629386", "-fibre_arrangement", "hexagonal",
            "-da_processors_y", "1", "-da_processors_z", "1"]
    K = {}
    for np in (1, 2, 3):
        name = f"fibres on faces, periodic and rank boundaries, {np} rank(s)"
        s = ok_run(name, run(np, PERM, *face, "-da_processors_x", str(np)))
        if s:
            fluid_checks(name, s, 0.01, 1e-4)
            K[np] = s["permeability_m2"]
    if len(K) == 3:
        d = max(abs(K[n] / K[1] - 1) for n in (2, 3))
        check(d < 1e-8, f"fibres on faces: K on 2 and 3 ranks equals 1 rank to {d:.1e} (< 1e-8)")
    # Ranks that own no particles: a 0.5 mm bundle in a 30 mm domain cut in three along x.
    name = "thin bundle, 3 ranks, 2 without particles"
    s = ok_run(name, run(3, PERM, "-domain_size", "0.03,0.0008,0.0008", "-da_grid_x", "96",
                         "-bundle_thickness", "0.0005", "-da_processors_x", "3", "-da_processors_y", "1",
                         "-da_processors_z", "1"))
    if s:
        fluid_checks(name, s, 0.01, 0.03 / 96)
    # Porosity driven to its floor: centre void fraction on cells (39 um) thinner than the
    # fibre pitch, so whole sphere columns land in one cell (raw porosity < 0), floor 0.25
    # (the bundle's mean solid 0.65 leaves 15 % room below the cap); the floor moves the
    # excess solid to face neighbours (conserving).
    name = "porosity floor (centre, n = 0.35 s = 2/3, 384 x 4 x 4 cells, floor 0.25)"
    s = ok_run(name, run(2, PERM, "-couple_voidfraction", "centre", "-fibre_porosity", "0.35", *EQ,
                         "-da_grid_x", "384", "-couple_porosity_floor", "0.25"))
    if s:
        check(s["porosity_floor_hits"] > 0 and s["min_cell_porosity"] < 0.25,
              f"{name}: {s['porosity_floor_hits']} floor hits, raw min cell porosity {s['min_cell_porosity']:.4g} (before the floor)")
        # The floor conserves: the solid above 1 - floor moved to neighbours, none lost.
        check(abs(s["solid_volume_error"]) < 1e-10,
              f"{name}: conserving floor, solid volume the fluid sees - particle volume = {s['solid_volume_error']:.2e} (< 1e-10)")
        check(s["permeability_m2"] > 0 and s["max_divergence_per_s"] < 1e-6 * 0.01 / (0.015 / 384),
              f"{name}: finite K {s['permeability_m2']:.4e} m^2 (K/d^2 {s['dimensionless_permeability']:.4e}), "
              f"max div {s['max_divergence_per_s']:.2e} 1/s, solid volume error {s['solid_volume_error']:.2e}")
    # One cell thick in z.
    for bz, np in (("periodic", 1), ("slip", 2)):
        name = f"one cell in z, {bz} z, {np} rank(s)"
        r = run(np, PERM, "-da_grid_z", "1", "-boundary_z", bz)
        if r["rc"] == 0:
            s = ok_run(name, r)
            if s:
                fluid_checks(name, s, 0.01, H)
        else:
            refused(name, r, "-da_grid_z")

elif group == "dem":
    # Stiff bonds (100 x k_bn and k_bs) at the automatically chosen step.
    stiff = ["-bond_normal_stiffness", "1.85e13", "-bond_shear_stiffness", "5e13"]
    s = ok_run("tension, 100 x stiffer bonds", run(1, "tension.opts", *stiff))
    if s:
        check(abs(s["modulus_relative_error"]) < 0.01 and s["dem_dt_s"] <= s["critical_dt_s"],
              f"tension stiff: modulus error {s['modulus_relative_error']:.2e}, dt {s['dem_dt_s']:.3e} <= critical {s['critical_dt_s']:.3e}, broke {s['broke']}")
    s = ok_run("cantilever, 100 x stiffer bonds", run(2, "cantilever.opts", *stiff))
    if s:
        check(abs(s["relative_error"]) < 0.01 and s["dem_dt_s"] <= s["critical_dt_s"],
              f"cantilever stiff: tip error {s['relative_error']:.2e} vs beam theory, dt {s['dem_dt_s']:.3e} <= critical {s['critical_dt_s']:.3e}")
    # A step above the critical one is refused before the run starts.
    refused("tension stiff, -dem_dt 1e-7 above critical", run(1, "tension.opts", *stiff, "-dem_dt", "1e-7"), "-dem_dt")
    refused("cantilever stiff, -dem_dt 1e-7 above critical", run(2, "cantilever.opts", *stiff, "-dem_dt", "1e-7"), "-dem_dt")

elif group == "bending":
    L = 0.0032
    soft = ["-bond_normal_stiffness", "1.85e10", "-bond_shear_stiffness", "5e10"]

    def bend_checks(name, s, broken_ok=False):
        check(0 < s["tip_displacement_m"] < L, f"{name}: tip {s['tip_displacement_m']:.4g} m in (0, L = {L} m)")
        check(s["steps"] <= s["fluid_steps"] * s["couple_interval"] and s["min_cell_porosity"] > 0,
              f"{name}: {s['steps']} DEM steps in {s['fluid_steps']} fluid steps of at most {s['couple_interval']}, max "
              f"CFL {s['max_cfl']:.3g}, min cell porosity {s['min_cell_porosity']:.4g}, floor hits {s['porosity_floor_hits']}")
        if not broken_ok:
            check(s.get("broken_bonds", 0) == 0, f"{name}: no broken bonds")

    # Strong drag: spheres 100 x lighter (m/c ~ 1e-6 s) against a 2.9e-4 s coupling step.
    name = "strong drag (-fibre_density 15, -couple_interval 20000)"
    s = ok_run(name, run(2, "bending.opts", "-fibre_density", "15", "-bond_normal_stiffness", "1.85e9",
                         "-bond_shear_stiffness", "5e9", "-couple_interval", "20000", "-end_time", "0.0012"))
    if s:
        bend_checks(name, s)
        d, rho, mu = 80e-6, 15.0, 1e-3
        tau = rho * d * d / (18 * mu)  # Stokes response time, an upper bound with the voidage factor
        check(s["fluid_dt_s"] / tau > 100, f"{name}: fluid step {s['fluid_dt_s']:.3g} s / Stokes response time {tau:.3g} s = {s['fluid_dt_s'] / tau:.0f}")
    # Very long coupling interval: 50 000 DEM steps, fluid step 1.7 x the CFL bound.
    name = "long coupling interval (-couple_interval 50000)"
    s = ok_run(name, run(2, "bending.opts", *soft, "-couple_interval", "50000", "-end_time", "0.004"))
    if s:
        bend_checks(name, s)
    # Fibres break under flow; the fragments move on, across the rank cut at x = 1.4 mm
    # (3 ranks along x; the fibres start at x = 0.933 and 1.067 mm in the middle rank).
    name = "breakage (-bond_tensile_strength 1e3, 0.1 m/s, 3 ranks)"
    s = ok_run(name, run(3, "bending.opts", *soft, "-end_time", "0.004", "-couple_interval", "5000", "-effects", "breakage",
                         "-bond_tensile_strength", "1e3", "-bond_shear_strength", "1e3", "-inlet_velocity", "0.1",
                         "-da_processors_x", "3", "-da_processors_y", "1", "-da_processors_z", "1"))
    if s:
        bend_checks(name, s, broken_ok=True)
        check(s["broken_bonds"] > 0, f"{name}: {s['broken_bonds']} bonds broke")
        check(s["tip_displacement_m"] > 1.4e-3 - 1.0673e-3,
              f"{name}: a fragment moved {s['tip_displacement_m']:.4g} m, past the rank cut at 1.4 mm")
    # Rank boundaries: 2 and 3 ranks cut along x; with 3 the outer ranks start without particles.
    res = {}
    for np in (1, 2, 3):
        name = f"bending on {np} rank(s) cut along x"
        s = ok_run(name, run(np, "bending.opts", *soft, "-end_time", "0.001", "-couple_interval", "5000",
                             "-inlet_velocity", "0.05", "-da_processors_x", str(np), "-da_processors_y", "1",
                             "-da_processors_z", "1", "-flow_linear_rtol", "1e-12", "-flow_picard_rtol", "1e-12"))
        if s:
            bend_checks(name, s)
            res[np] = s["tip_displacement_m"]
    if len(res) == 3:
        d = max(abs(res[n] / res[1] - 1) for n in (2, 3))
        check(d < 1e-6, f"bending: tip on 2 and 3 ranks equals 1 rank to {d:.1e} (< 1e-6)")
else:
    sys.exit(f"unknown group {group}")
check.finish()
