#!/usr/bin/env python3
"""The permeability scene through the executable (issue 17: fibres as fibres):
  * the same K on 1, 2 and 3 ranks to 1e-8 relative;
  * the seed's closure (difelice, touching spheres, fibre volume) at n = 0.40, 0.45,
    0.80: within a factor 1.5 of the seed's Fig. 3 (1.7e-3, 2.5e-3, 0.1), rising with
    n, and within 3 % of the closure's own closed form, on the shipped grid and on
    cells of at least 2 fibre spacings;
  * fibre_array, square, creeping flow: within 3 % of Sangani & Acrivos at n = 0.40,
    0.60, 0.80 on the shipped grid; hexagonal: within 5 % of Drummond & Tahir at n >= 0.7;
  * grid independence: K changes by less than 2 % per halving of every cell, from
    about 4 down to 0.5 fibre spacings per cell, for both closures;
  * the fibre's volume: the fluid porosity within 0.5 % of -fibre_porosity for other
    fibre lengths, sphere spacings and diameters; the chain covers the fibre; the
    solid deposited is the cylinders' to round-off; -fibre_volume sphere sees 2/3 of it;
  * the homogeneous bed reproduces the closure's closed form through the solver to 1e-8;
  * the summary's Reynolds number is rho U d / mu;
  * Re = 100 with the default caps converges for both closures, and the homogeneous
    bed meets each closure's closed form at that Re (inertia included) to 1e-6;
  * beetstra: the homogeneous bed meets its closed form (creeping, U = 0.01 m/s,
    Re = 100), the bundle is within 3 % of it, and the summary's closed form is the
    paper's F at the fluid porosity."""
import csv, math, os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from apptest import Checks, fibreperm, input_file

check = Checks()
HERE = os.path.dirname(os.path.abspath(__file__))


def run(np, *extra):
    s, p, _ = fibreperm(np, "-options_file", input_file("permeability.opts"), *extra)
    if s is None:
        print(p.stdout[-2000:], p.stderr[-2000:])
    return s


def rel(a, b):
    return a / b - 1


tight = ["-flow_picard_rtol", "1e-11", "-flow_linear_rtol", "1e-12"]

# Rank independence.
K = {np: run(np, *tight) for np in (1, 2, 3)}
if all(K.values()):
    k1 = K[1]["permeability_m2"]
    for np in (2, 3):
        d = abs(K[np]["permeability_m2"] - k1) / k1
        check(d < 1e-8, f"K on {np} ranks vs 1 rank: relative difference {d:.2e} (< 1e-8)")
    s = K[1]
    check(abs(s["solid_volume_error"]) < 1e-12, f"solid deposited = the cylinders' volume ({s['solid_volume_error']:.1e})")
    check(s["converged"] and s["porosity_floor_hits"] == 0, "converged, no porosity floor hits")
    re = 1000 * 0.01 * 80e-6 / 1e-3
    check(abs(rel(s["reynolds_number"], re)) < 1e-12, f"reynolds_number {s['reynolds_number']} = rho U d / mu = {re}")
    check(s["drag_closure"] == "difelice" and s["fibre_volume"] == "cylinder", "defaults: difelice on the fibre's volume")
else:
    check(False, "permeability scene ran on 1, 2 and 3 ranks")

# The seed's Fig. 3 with the seed's closure.
seed = {0.40: 1.7e-3, 0.45: 2.5e-3, 0.80: 0.1}
coarse = ["-da_grid_x", "30", "-da_grid_y", "2", "-da_grid_z", "2"]  # cells of >= 2 fibre spacings
prev = 0
for n, ref in seed.items():
    for grid, what in ((), "shipped grid"), (coarse, "30x2x2 cells"):
        s = run(2, "-fibre_porosity", str(n), *grid)
        if not s:
            check(False, f"difelice n = {n} on the {what}")
            continue
        r, c = s["dimensionless_permeability"], s["closure_dimensionless_permeability"]
        check(abs(rel(r, c)) < 0.03, f"difelice n = {n} ({what}): K/d^2 {r:.4e} vs its closed form {c:.4e} "
              f"({rel(r, c):+.2%}, within 3 %)")
        if not grid:
            check(1 / 1.5 <= r / ref <= 1.5, f"difelice n = {n}: K/d^2 {r:.4e} within a factor 1.5 of the seed's {ref:.1e} "
                  f"(ratio {r / ref:.3f})")
            check(r > prev, f"difelice n = {n}: K rises with n ({r:.4e} > {prev:.4e})")
            prev = r

# fibre_array against the exact square array (Sangani & Acrivos) and Drummond & Tahir.
sa = {float(row["porosity"]): float(row["K_over_d2"])
      for row in csv.DictReader((l for l in open(os.path.join(HERE, "..", "reference", "sangani_acrivos_square.csv"))
                                 if not l.startswith("#")))}
creeping = ["-inlet_velocity", "1e-4"]
for n in (0.40, 0.60, 0.80):
    s = run(2, "-drag_closure", "fibre_array", "-fibre_porosity", str(n), *creeping)
    if s:
        r = s["dimensionless_permeability"]
        check(abs(rel(r, sa[n])) < 0.03, f"fibre_array square n = {n}: K/d^2 {r:.4e} vs Sangani & Acrivos {sa[n]:.4e} "
              f"({rel(r, sa[n]):+.2%}, within 3 %; fluid porosity {s['fluid_porosity']:.4f})")
    else:
        check(False, f"fibre_array square n = {n}")


def drummond_tahir(n):
    p = 1 - n
    return (-math.log(p) - 1.497 + 2 * p - p * p / 2 - 0.739 * p ** 4 + 2.534 * p ** 5 / (1 + 1.2758 * p)) / (8 * p) / 4


for n in (0.70, 0.80, 0.90):
    s = run(2, "-drag_closure", "fibre_array", "-fibre_arrangement", "hexagonal", "-fibre_porosity", str(n), *creeping)
    if s:
        r, dt = s["dimensionless_permeability"], drummond_tahir(n)
        check(abs(rel(r, dt)) < 0.05, f"fibre_array hexagonal n = {n}: K/d^2 {r:.4e} vs Drummond & Tahir {dt:.4e} "
              f"({rel(r, dt):+.2%}, within 5 %)")
    else:
        check(False, f"fibre_array hexagonal n = {n}")

# Grid independence: every cell halved, 4 -> 0.5 fibre spacings per cell (the bundle faces on cell faces).
grids = [(30, 2, 2), (60, 4, 4), (120, 8, 8), (240, 16, 16)]
for label, extra in (("difelice n = 0.65", []),
                     ("fibre_array square n = 0.4", ["-drag_closure", "fibre_array", "-fibre_porosity", "0.4"] + creeping),
                     ("fibre_array hexagonal n = 0.7", ["-drag_closure", "fibre_array", "-fibre_arrangement", "hexagonal",
                                                        "-fibre_porosity", "0.7"] + creeping)):
    ks = []
    for g in grids:
        s = run(2, "-da_grid_x", str(g[0]), "-da_grid_y", str(g[1]), "-da_grid_z", str(g[2]), *extra)
        ks.append(s["dimensionless_permeability"] if s else float("nan"))
    for a, b, ga, gb in zip(ks, ks[1:], grids, grids[1:]):
        check(abs(rel(b, a)) < 0.02, f"{label}: {ga} -> {gb} cells: K/d^2 {a:.5e} -> {b:.5e} ({rel(b, a):+.3%}, < 2 %)")

# The fibre's volume for other lengths, spacings and diameters.
for extra in (["-fibre_length", "0.0005"], ["-fibre_length", "0.00065"], ["-fibre_sphere_spacing", "0.6666666667"],
              ["-fibre_sphere_spacing", "0.5"], ["-fibre_sphere_spacing", "0.8"], ["-fibre_sphere_spacing", "1.5"],
              ["-fibre_diameter", "60e-6"], ["-fibre_diameter", "100e-6"]):
    s = run(1, *extra)
    if not s:
        check(False, f"run with {' '.join(extra)}")
        continue
    d = s["fibre_diameter"]
    length = float(extra[1]) if extra[0] == "-fibre_length" else 0.0008
    spacing = float(extra[1]) if extra[0] == "-fibre_sphere_spacing" else 1.0
    nf = s["fluid_porosity"]
    check(abs(rel(nf, 0.65)) < 0.005, f"{' '.join(extra)}: fluid porosity {nf:.5f} within 0.5 % of 0.65")
    check(abs(s["solid_volume_error"]) < 1e-12, f"{' '.join(extra)}: solid = cylinder volume ({s['solid_volume_error']:.1e})")
    n, lb = s["spheres_per_fibre"], s["sphere_spacing_m"]
    cover = (n - 1) * lb + d
    fewest = n == 2 or (length - d) / (n - 2) > spacing * d * (1 + 1e-12)
    check(abs(rel(cover, length)) < 1e-12 and lb <= spacing * d * (1 + 1e-12) and fewest,
          f"{' '.join(extra)}: {n} spheres {lb:.6g} m apart cover the {length} m fibre exactly, in the fewest bonds "
          f"no longer than {spacing} d")

s = run(1, "-fibre_volume", "sphere")
if s:
    check(abs(s["solid_volume_error"] + 1 / 3) < 1e-12 and abs(s["fluid_porosity"] - (1 - 2 / 3 * (1 - 0.65))) < 1e-9,
          f"-fibre_volume sphere: the fluid sees 2/3 of the fibre volume (porosity {s['fluid_porosity']:.5f}, solid "
          f"error {s['solid_volume_error']:+.4f})")

def homogeneous_bed(cl, what, tol, digits, *extra):
    """The homogeneous bed through the solver against closure cl's closed form."""
    s = run(2, "-bundle_model", "homogeneous", "-bundle_thickness", "0.015", "-drag_closure", cl, *extra)
    if not s:
        check(False, f"{what}, {cl}")
        return
    e = s["closure_relative_error"]
    check(abs(e) < tol, f"{what}, {cl}: K/d^2 {s['dimensionless_permeability']:.{digits}e} vs the closed form "
          f"{s['closure_dimensionless_permeability']:.{digits}e} ({e:+.2e}, within {tol:g})")


for cl in ("difelice", "fibre_array"):
    homogeneous_bed(cl, "homogeneous bed", 1e-8, 10, *tight)

# Re = 100 (U = 1.25 m/s) with the default solver caps: converged, and on the homogeneous
# bed the closed form of each closure at that Re (its inertial part included) is met.
re100 = ["-inlet_velocity", "1.25"]
for cl in ("difelice", "fibre_array"):
    s = run(2, "-drag_closure", cl, *re100)
    check(s is not None and s["converged"] and abs(s["reynolds_number"] - 100) < 1e-9,
          f"Re = 100, {cl}, default caps: converged (K/d^2 {s and s['dimensionless_permeability']:.5e})")
    homogeneous_bed(cl, "Re = 100 homogeneous bed (the closed form at that Re)", 1e-6, 8, *re100)

# beetstra, the second sphere-bed closure: the homogeneous bed meets its closed form
# n d^2 / (12 (1 - n) F) through the solver, creeping, at the default U and at Re = 100,
# and the particle bundle lies within 3 % of it as difelice's does.
for what, tol, extra in (("homogeneous bed, creeping", 1e-8, creeping + tight), ("homogeneous bed", 1e-8, tight),
                         ("Re = 100 homogeneous bed", 1e-6, re100)):
    homogeneous_bed("beetstra", what, tol, 8, *extra)
s = run(2, "-drag_closure", "beetstra")
if s:
    r, c = s["dimensionless_permeability"], s["closure_dimensionless_permeability"]
    nf, U, d = s["fluid_porosity"], 0.01, 80e-6
    check(s["drag_closure"] == "beetstra" and abs(rel(r, c)) < 0.03,
          f"beetstra n = 0.65 bundle: K/d^2 {r:.4e} vs its closed form {c:.4e} ({rel(r, c):+.2%}, within 3 %)")
    # The summary's closed form is n d^2 / (12 (1 - n) F) at the fluid porosity, F from the paper's form.
    p, re = 1 - nf, 1000 * U * d / 1e-3
    F = (10 * p / nf ** 2 + nf ** 2 * (1 + 1.5 * math.sqrt(p)) + 0.413 * re / (24 * nf ** 2) *
         (1 / nf + 3 * p * nf + 8.4 * re ** -0.343) / (1 + 10 ** (3 * p) * re ** (-(1 + 4 * p) / 2)))
    kc = nf / (12 * p * F)
    check(abs(rel(c, kc)) < 1e-9, f"beetstra closed form in the summary {c:.6e} = n/(12 (1 - n) F) = {kc:.6e}")
else:
    check(False, "permeability scene with -drag_closure beetstra")
check.finish()
