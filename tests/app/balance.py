#!/usr/bin/env python3
"""Load balance and rank independence of the permeability scene (issue 6):
  * -balance particles gives the same K as the default decomposition on 2, 3 and 4
    ranks to round-off (1e-10 relative at tight solver tolerances); on 3 and 4 ranks
    it moves the cuts and lowers the particles-per-rank max/mean (on 2 ranks the
    centred bundle is split evenly by both, asserted); on 2 ranks an explicitly
    lopsided -da_ownership_x 30,66 gives the same K too;
  * K is the same on 1, 2, 4 and 8 ranks (oversubscribed) to 1e-8 relative;
  * bad input names the option: -balance with an unknown value, a negative
    -balance_particle_weight, -da_ownership_x not summing to -da_grid_x.
Usage: balance.py (uses up to 8 ranks with --oversubscribe)."""
import os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from apptest import Checks, fibreperm, input_file

check = Checks()


def run(np, *extra):
    s, p, _ = fibreperm(np, "-options_file", input_file("permeability.opts"), *extra)
    return s, p


tight = ["-flow_picard_rtol", "1e-11", "-flow_linear_rtol", "1e-12"]
rel = lambda a, b: abs(a - b) / abs(b)

# Balanced against default, same rank count.
for np in (2, 3, 4):
    d, _ = run(np, *tight)
    b, _ = run(np, *tight, "-balance", "particles", "-balance_particle_weight", "1")
    if not (d and b):
        check(False, f"default and balanced runs on {np} ranks")
        continue
    r = rel(b["permeability_m2"], d["permeability_m2"])
    check(r < 1e-10, f"{np} ranks: K balanced vs default, relative difference {r:.2e} (< 1e-10)")
    print(f"  {np} ranks: ownership_x default {d['ownership_x']} balanced {b['ownership_x']}; particles per rank "
          f"max/mean {d['particle_imbalance']:.3f} -> {b['particle_imbalance']:.3f}")
    if np == 2:
        check(b["ownership_x"] == d["ownership_x"] == [48, 48], "2 ranks: the centred bundle is split evenly by both")
        lop, _ = run(2, *tight, "-da_ownership_x", "30,66", "-da_processors_y", "1", "-da_processors_z", "1")
        if lop:
            r = rel(lop["permeability_m2"], d["permeability_m2"])
            check(lop["ownership_x"] == [30, 66] and r < 1e-10,
                  f"2 ranks: K with -da_ownership_x 30,66 vs default, relative difference {r:.2e} (< 1e-10)")
        else:
            check(False, "2 ranks: run with -da_ownership_x 30,66")
    else:
        check(b["ownership_x"] != d["ownership_x"], f"{np} ranks: the balanced decomposition moves the x cuts")
        check(b["particle_imbalance"] < 0.75 * d["particle_imbalance"],
              f"{np} ranks: particles per rank max/mean {b['particle_imbalance']:.3f} < 0.75 x {d['particle_imbalance']:.3f}")
        check(b["spheres"] == d["spheres"] and abs(b["particles_per_rank_mean"] * np - b["spheres"]) < 1e-9,
              f"{np} ranks: every sphere has one owner in both decompositions")

# Rank independence 1, 2, 4, 8.
K = {}
for np in (1, 2, 4, 8):
    s, p = run(np, *tight)
    if s:
        K[np] = s["permeability_m2"]
    else:
        check(False, f"permeability on {np} ranks ran ({p.stderr.strip()[-200:]})")
if 1 in K:
    for np in (2, 4, 8):
        if np in K:
            r = rel(K[np], K[1])
            check(r < 1e-8, f"K on {np} ranks vs 1 rank: relative difference {r:.2e} (< 1e-8)")

# Bad input: exit 1, one error line naming the option.
for args, name in ((["-balance", "metis"], "-balance"),
                   (["-balance", "particles", "-balance_particle_weight", "-1"], "-balance_particle_weight"),
                   (["-da_ownership_x", "40,50", "-da_processors_y", "1", "-da_processors_z", "1"], "-da_ownership_x")):
    s, p = run(2, *args)
    lines = [l for l in p.stderr.splitlines() + p.stdout.splitlines() if "fibreperm: error:" in l]
    check(s is None and p.returncode == 1 and len(lines) == 1 and name in lines[0],
          f"{' '.join(args)}: exit {p.returncode}, error line names {name}: {lines[0] if lines else '(none)'}")
check.finish()
