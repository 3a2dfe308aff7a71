#!/usr/bin/env python3
"""The permeability scene through the executable:
  * the same K on 1, 2 and 3 ranks to 1e-8 relative;
  * the seed's Fig. 3 level with spheres whose volume equals the cylinders'
    (-fibre_sphere_spacing 2/3): K/d^2 at n = 0.4 within 30 % of 1.7e-3, and
    inside the seed's 2.5e-3 .. 1e-1 band at n = 0.45, 0.6, 0.75;
  * the particle bundle conserves the solid volume (void fraction) to 1e-12."""
import os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from apptest import Checks, fibreperm, input_file

check = Checks()


def run(np, *extra):
    s, p, _ = fibreperm(np, "-options_file", input_file("permeability.opts"), *extra)
    if s is None:
        print(p.stderr)
    return s

tight = ["-flow_picard_rtol", "1e-11", "-flow_linear_rtol", "1e-12"]
K = {np: run(np, *tight) for np in (1, 2, 3)}
if all(K.values()):
    k1 = K[1]["permeability_m2"]
    for np in (2, 3):
        d = abs(K[np]["permeability_m2"] - k1) / k1
        check(d < 1e-8, f"K on {np} ranks vs 1 rank: relative difference {d:.2e} (< 1e-8)")
    check(abs(K[1]["solid_volume_error"]) < 1e-12, f"void fraction conserves the sphere volume ({K[1]['solid_volume_error']:.1e})")
    check(K[1]["converged"] and K[1]["porosity_floor_hits"] == 0, "converged, no porosity floor hits")
else:
    check(False, "permeability scene ran on 1, 2 and 3 ranks")

eq = ["-fibre_sphere_spacing", "0.6666666667"]
s = run(2, "-fibre_porosity", "0.4", *eq)
if s:
    r = s["dimensionless_permeability"]
    check(abs(r / 1.7e-3 - 1) < 0.3, f"K/d^2 at n = 0.4: {r:.4e} vs the seed's 1.7e-3 ({r / 1.7e-3 - 1:+.1%}, within 30 %)")
for n in (0.45, 0.6, 0.75):
    s = run(2, "-fibre_porosity", str(n), *eq)
    if s:
        r = s["dimensionless_permeability"]
        check(2.5e-3 <= r <= 1e-1, f"K/d^2 at n = {n}: {r:.4e} inside the seed's band 2.5e-3 .. 1e-1")
    else:
        check(False, f"run at n = {n}")
check.finish()
