#!/usr/bin/env python3
"""-accuracy presets (src/app/AccuracyPreset.cpp, docs/accuracy.md) through the executable:
  * a preset applies its values: the run prints them and summary.json records them
    (`accuracy`, `accuracy_applied`), and the run used them (grid, couple_interval);
  * an explicit option (command line or options file) overrides the preset;
  * an unknown value is refused: exit 1, one error line naming -accuracy, no summary;
  * on the permeability scene, `accurate` is closer than `fast` to the closure's closed
    form of the uniform bed at the bundle's porosity (closure_dimensionless_permeability),
    and within 1 % of it (the rest is the cells cut by the bundle's faces, docs/accuracy.md)."""
import os, subprocess, sys, tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from apptest import EXE as exe, SRC as src, Checks, fibreperm

check = Checks()



def opts_without_grid(name):
    """input/<name>.opts without its -da_grid lines, so that a preset may choose the grid."""
    fd, path = tempfile.mkstemp(suffix=".opts")
    with os.fdopen(fd, "w") as f:
        for line in open(os.path.join(src, "input", name + ".opts")):
            if not line.startswith("-da_grid"):
                f.write(line)
    return path


def run(ofile, *extra, np=2):
    s, p, _ = fibreperm(np, "-options_file", ofile, *extra)
    return p, s


perm_ng = opts_without_grid("permeability")

# 1. a preset applies its values
p, s = run(perm_ng, "-accuracy", "fast")
check(p.returncode == 0 and s is not None, "permeability -accuracy fast runs")
if s:
    line = [l for l in p.stdout.splitlines() if l.startswith("fibreperm: -accuracy fast applied:")]
    check(len(line) == 1, "the run prints the values the preset applied: " + (line[0] if line else "(none)"))
    applied = dict(a.split(" ", 1) for a in s.get("accuracy_applied", []))
    check(s.get("accuracy") == "fast" and {"-da_grid_x", "-da_grid_y", "-da_grid_z"} <= set(applied),
          f"summary.json records the preset and its grid: {s.get('accuracy_applied')}")
    grid = [int(applied.get(k, -1)) for k in ("-da_grid_x", "-da_grid_y", "-da_grid_z")]
    check(s["grid"] == grid and s["grid"] != [96, 4, 4],
          f"the run used the preset's grid {grid} (summary grid {s['grid']}; scene default 96 x 4 x 4)")
    check(all(a in p.stdout for a in s["accuracy_applied"]), "printout and summary.json list the same values")

# 2. explicit options override it: command line, and the options file's grid
p, s = run(perm_ng, "-accuracy", "balanced", "-da_grid_x", "30", "-flow_picard_rtol", "1e-5")
ok = s is not None
check(ok and s["grid"][0] == 30, f"-da_grid_x 30 on the command line beats the preset (grid {s['grid'] if ok else '-'})")
if ok:
    names = [a.split(" ")[0] for a in s["accuracy_applied"]]
    check("-da_grid_x" not in names and "-flow_picard_rtol" not in names and "-da_grid_y" in names,
          f"the preset applied only what was not given: {s['accuracy_applied']}")
    check("kept as given: -da_grid_x -flow_picard_rtol" in p.stdout, "the run says which given options it kept")
p, s = run(os.path.join(src, "input", "permeability.opts"), "-accuracy", "fast")
check(s is not None and s["grid"] == [96, 4, 4], f"the options file's grid beats the preset (grid {s['grid'] if s else '-'})")

# bending: the preset's coupling interval, and an explicit one
bend = ["-end_time", "2e-4", "-output_interval", "0"]
bend_ng = opts_without_grid("bending")
p, s = run(bend_ng, "-accuracy", "fast", *bend)
ok = s is not None
check(ok and "-couple_interval 400" in s["accuracy_applied"] and s["couple_interval"] == 400,
      f"bending -accuracy fast: couple_interval {s['couple_interval'] if ok else '-'} from the preset")
p, s = run(bend_ng, "-accuracy", "fast", "-couple_interval", "3000", *bend)
check(s is not None and s["couple_interval"] == 3000, "bending: -couple_interval 3000 beats the preset")

# 3. a bad value is refused
out = tempfile.mkdtemp()
p = subprocess.run(["mpirun", "--oversubscribe", "-n", "2", exe, "-options_file", perm_ng, "-accuracy", "precise",
                    "-output_dir", out], capture_output=True, text=True)
err = [l for l in p.stderr.splitlines() if l.startswith("fibreperm: error:")]
check(p.returncode == 1 and len(err) == 1 and "-accuracy" in err[0] and "fast|balanced|accurate" in err[0]
      and not os.path.exists(os.path.join(out, "summary.json")),
      f"-accuracy precise refused (exit {p.returncode}): {err[0] if err else p.stderr.strip()[-200:]}")

# 4. accurate is closer to the reference than fast. The box is 3 T' long (T' the built
# bundle's thickness, which holds a whole number of fibres at the porosity asked), so the
# preset grids put the bundle faces on cell faces: on the shipped 15 mm box the faces cut
# a 13 um sliver off the cells beside the bundle, whose solid then sees the clear cell's
# porosity, and K is +0.8 % for every grid of the presets (docs/accuracy.md).
K = {}
aligned = ["-domain_size", "0.01507964473722,0.0008,0.0008"]
for preset in ("fast", "accurate"):
    p, s = run(perm_ng, *aligned, "-accuracy", preset)
    if s:
        K[preset] = s
if len(K) == 2:
    check(abs(K["accurate"]["fluid_porosity"] - K["fast"]["fluid_porosity"]) < 1e-12, "both presets build the same bundle")
    check(abs(3 * K["fast"]["bundle_thickness"] / 0.01507964473722 - 1) < 1e-10,
          f"the box is 3 x the built bundle thickness {K['fast']['bundle_thickness']:.12g} m")
    kr = K["accurate"]["closure_dimensionless_permeability"]
    e = {k: abs(v["dimensionless_permeability"] - kr) / kr for k, v in K.items()}
    print(f"closed form K/d^2 {kr:.9e}; fast {K['fast']['dimensionless_permeability']:.9e} (error {e['fast']:.2e}, "
          f"{K['fast']['wall_time_s']:.2f} s); accurate {K['accurate']['dimensionless_permeability']:.9e} "
          f"(error {e['accurate']:.2e}, {K['accurate']['wall_time_s']:.2f} s)")
    check(e["accurate"] < e["fast"], f"accurate error {e['accurate']:.2e} < fast error {e['fast']:.2e}")
    check(e["accurate"] < 1e-2, f"accurate within 1 % of the closed form ({e['accurate']:.2e})")
else:
    check(False, "permeability fast and accurate ran")

check.finish()
