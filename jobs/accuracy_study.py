#!/usr/bin/python3
"""What accuracy costs in time (issue 5, first half).

Sweeps each accuracy knob, one at a time from a base case, on the permeability
scene (input/permeability.opts as it is) and on a reduced bending case (see
BENDING_BASE), plus the -accuracy presets. For every point: wall time
(summary.json wall_time_s), the share of each PetscLogStage (-log_view), the load
average of the machine, the result, and its error against the scene's reference.

Reference (no closed form applies to the particle-resolved bundle; the published
square-array values are reported beside it as the model's own distance): the
knob-converged value of every knob, combined additively,

    Q_ref = Q_base + sum_k (Q_k* - Q_base),

Q_k* the converged value of knob k (others at base): Richardson extrapolation from
the two finest points where the order is known (grid p = 2, docs/fluid.md; coupling
interval p = 1, backward-Euler fluid step with the coupling lagged over the step;
DEM step p = 2, velocity Verlet), else the finest point. The observed order from
the three finest points is printed beside it. A run with every knob at its finest
checks the additive assumption ("all_fine" in the tables).

Every timing run is wrapped in `flock /tmp/fibreperm-timing.lock` (the machine has
2 shared cores). Results are cached in jobs/accuracy_runs.json; --fresh reruns.

  /usr/bin/python3 jobs/accuracy_study.py [--exe build-acc/fibreperm] [--ranks 2]
        [--scenes permeability,bending] [--fresh] [--only-report]
Writes docs/accuracy_<scene>.csv, docs/accuracy_pareto.png (needs
python3-matplotlib) and prints the tables that docs/accuracy.md quotes.
"""
import argparse, json, os, sys

import accuracy_lib as L

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--exe", default=os.path.join(root, "build-acc", "fibreperm"))
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--scenes", default="permeability,bending")
ap.add_argument("--cache", default=os.path.join(root, "jobs", "accuracy_runs.json"))
ap.add_argument("--fresh", action="store_true", help="ignore cached points")
ap.add_argument("--only-report", action="store_true", help="no runs; report from the cache")
ap.add_argument("--presets", action="store_true", help="also run the three -accuracy presets")
ap.add_argument("--all-fine", action="store_true", help="also run every knob at its finest value")
ap.add_argument("--retime", default="", help="rerun the cached points of knobs whose name contains this (ALL: every knob)")
ap.add_argument("--repeat", type=int, default=2, help="timing repeats of the permeability points (min taken)")
a = ap.parse_args()

cache = {} if a.fresh or not os.path.exists(a.cache) else json.load(open(a.cache))


def point(scene, knob, value, opts, repeat=1, keep_grid=True):
    """A run keyed by its full option set (the base value of every knob is one run)."""
    case = L.SCENES[scene]
    d = L.merged(case, opts, keep_grid)
    key = f"{scene}|{'grid-from-preset' if not keep_grid else ''}|" + " ".join(f"{k} {v}" for k, v in sorted(d.items()))
    retime = bool(a.retime) and (a.retime == "ALL" or a.retime in knob) and not cache.get(key, {}).get("retimed")
    if a.retime == "FLAGGED":  # the points whose "retimed" flag is False in the cache
        retime = cache.get(key, {}).get("retimed") is False
    if key not in cache or cache[key].get("ok") is None or retime:
        if a.only_report:
            return None
        old = cache.get(key)
        new = L.run(a.exe, a.ranks, case, opts, repeat=repeat, keep_grid=keep_grid)
        # a re-timing keeps the faster of the two runs (the load of the shared machine only adds time)
        if retime and old and old.get("ok") and new.get("ok") and old["wall_s"] < new["wall_s"]:
            new.update({k: old[k] for k in ("wall_s", "cpu_s", "stages", "load") if k in old})
        cache[key] = new
        cache[key]["retimed"] = retime
        os.makedirs(os.path.dirname(a.cache), exist_ok=True)
        json.dump(cache, open(a.cache, "w"), indent=1)
        fresh = True
    else:
        fresh = False
    r = dict(cache[key])
    r.update(scene=scene, knob=knob, value=str(value), options=" ".join(f"{k} {v}" for k, v in opts.items()))
    status = f"Q={r['Q']:.6e}" if r["ok"] else f"FAILED ({r['error_line']})"
    print(f"  {'run ' if fresh else 'cached'} {knob:22s} {str(value):10s} {r.get('wall_s', float('nan')):7.2f} s  "
          f"{status}  load {r['load']}")
    sys.stdout.flush()
    return r


results = {}
for scene in a.scenes.split(","):
    print(f"== {scene}")
    case = L.SCENES[scene]
    pts = []
    rep = a.repeat if scene == "permeability" else 1
    for knob in case["knobs"]:
        for value, opts, h in knob["values"]:
            # the cheap bending points (homogenised grid) get the permeability's repeats too
            r = point(scene, knob["name"], value, opts, repeat=a.repeat if "@10x1" in knob["name"] else rep)
            if r:
                pts.append(r)
    if a.presets:
        for preset in ["fast", "balanced", "accurate"]:
            r = point(scene, "preset", preset, {"-accuracy": preset}, repeat=a.repeat, keep_grid=False)
            if r:
                pts.append(r)
    if case.get("reference"):
        r = point(scene, "reference", "closed form", case["reference"], repeat=1)
        if r:
            pts.append(r)
    if a.all_fine:
        r = point(scene, "all_fine", "all finest", case["all_fine"], repeat=a.repeat if scene == "bending" else 1)
        if r:
            pts.append(r)
    results[scene] = pts

report = L.report(results, root)
print(report)
