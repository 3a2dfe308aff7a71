#!/usr/bin/env python3
"""Application tests of the DEM scenes through the executable, as a user runs
them: the summary must carry the contract keys and agree with theory
(tension: E = k_bn L_b and the strength within 1 %; cantilever: Euler-Bernoulli
within 3 %). Usage: scenes.py NRANKS"""
import os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from apptest import Checks, fibreperm, input_file

check = Checks()
np = sys.argv[1] if len(sys.argv) > 1 else "1"


def run(opts, *extra):
    s, p, out = fibreperm(np, "-options_file", input_file(opts), *extra)
    if s is None:
        print(p.stdout, p.stderr)
    return s, out

s, out = run("tension.opts")
check(s is not None, "tension scene ran")
if s:
    for k in ("scene", "effects", "ranks", "grid", "wall_time_s", "converged", "youngs_modulus_Pa", "tensile_strength_Pa", "strain_at_break"):
        check(k in s, f"tension summary has '{k}'")
    E = 1.85e11 * 80e-6
    check(abs(s["youngs_modulus_Pa"] / E - 1) < 0.01, f"tension modulus {s['youngs_modulus_Pa']:.6g} vs k_bn L_b {E:.6g} (1 %)")
    check(abs(s["tensile_strength_Pa"] / 3e5 - 1) < 0.01, f"tension strength {s['tensile_strength_Pa']:.6g} vs 3e5 Pa (1 %)")
    check(abs(s["strain_at_break"] / (3e5 / E) - 1) < 0.01, f"strain at break {s['strain_at_break']:.5g} vs sigma_t/E {3e5/E:.5g} (1 %)")
    check(abs(s["stress_after_break_Pa"]) < 1e-9 * 3e5, f"brittle: stress after the break {s['stress_after_break_Pa']:.3g} Pa (< 1e-9 of the strength)")
    rows = open(os.path.join(out, "history.csv")).read().split("\n")
    check(rows[0] == "strain,stress_Pa" and len(rows) > 50, f"history.csv has the stress-strain curve ({len(rows) - 2} rows)")
s, out = run("cantilever.opts")
check(s is not None, "cantilever scene ran")
if s:
    err = s["tip_deflection_m"] / s["beam_theory_deflection_m"] - 1
    check(abs(err) < 0.03, f"cantilever tip {s['tip_deflection_m']:.5g} m vs beam theory {s['beam_theory_deflection_m']:.5g} m ({err:+.2e}, 3 %)")
# The fluid scene with each pressure-block multigrid: Darcy drop within 0.5 %, fields for ParaView.
# A level option (read only when the multigrid is set up) must be accepted, not called unused.
for extra in ([], ["-pressure_pc_type", "mg", "-pressure_pc_mg_levels", "3", "-pressure_mg_levels_pc_type", "jacobi"],
              ["-pressure_pc_type", "gamg"]):
    s, out = run("porous_slab.opts", *extra)
    tag = " ".join(extra) or "default hypre"
    check(s is not None and s["converged"], f"porous_slab ({tag}) converged")
    if s:
        check(abs(s["darcy_relative_error"]) < 5e-3, f"porous_slab ({tag}) Darcy drop error {s['darcy_relative_error']:+.2e} (0.5 %)")
        xmf = open(os.path.join(out, "fields.xmf")).read()
        check(os.path.getsize(os.path.join(out, "fields.h5")) > 0 and "3DCoRectMesh" in xmf and 'Name="velocity"' in xmf,
              f"porous_slab ({tag}) wrote fields.h5 + fields.xmf")
# Other outer solvers, as a user picks them: a direct solve of the whole saddle point
# (MUMPS; ICNTL(14) raised for its pivoting) is a second computation of the same discrete
# solution, and BiCGStab another Krylov method. Both must run (no default left behind as
# an unused option) and give the default solver's pressure drop to 1e-8.
small = ["-da_grid_x", "40", "-da_grid_y", "8", "-da_grid_z", "8"]
ref, _ = run("porous_slab.opts", *small)
for extra in (["-flow_pc_type", "lu", "-flow_pc_factor_mat_solver_type", "mumps", "-flow_mat_mumps_icntl_14", "200"],
              ["-flow_ksp_type", "bcgs"]):
    s, out = run("porous_slab.opts", *small, *extra)
    tag = " ".join(extra)
    check(s is not None and s["converged"], f"porous_slab ({tag}) converged")
    if s and ref:
        rel = abs(s["pressure_drop_Pa"] / ref["pressure_drop_Pa"] - 1)
        check(rel < 1e-8, f"porous_slab ({tag}) dp {s['pressure_drop_Pa']:.12g} vs default solver {ref['pressure_drop_Pa']:.12g} ({rel:.1e} < 1e-8)")
    if s and "lu" in extra:
        check(s["velocity_preconditioner"] == "none", f"porous_slab ({tag}) reports no velocity block ({s['velocity_preconditioner']})")
check.finish()
