#!/usr/bin/python3
"""Reading and plotting fibreperm's results (Debian's python3-numpy, python3-h5py and
python3-matplotlib; the README's commands install them).

As a module (jobs/ on sys.path):
    import fibrepost as fp
    s = fp.summary("output/bending")             # summary.json as a dict
    h = fp.history("output/bending")             # history.csv: column -> numpy array
    p = fp.particles("output/bending")           # particles.h5: dataset -> array, sorted by id
    steps = fp.series("output/bending/particles_series.h5")   # [(time, group), ...]
    p = fp.particles("output/bending/particles_series.h5", step=3)
    b = fp.bonds("output/bending")               # bonds.h5: position, connectivity, stresses
    fp.compare("runA", "runB")                   # [(key, a, b, relative difference)]

From the shell:
    jobs/fibrepost.py tip RUN [RUN ...] -o tip.png        tip displacement against time
    jobs/fibrepost.py sweep SWEEP.csv -o sweep.png        K/d^2 against porosity (permeability_sweep.py's csv)
    jobs/fibrepost.py fibres RUN [--step K] -o fibres.png the fibres in the x-z plane, coloured by |drag|
    jobs/fibrepost.py compare RUN_A RUN_B [--rtol 1e-8]   summary keys side by side; exit 1 if any differ

A RUN is an output directory (-output_dir) or a file in one."""
import argparse, csv, json, math, os, sys

import numpy as np

# Keys that differ between any two runs (wall times, paths): compare() reports them
# but never counts them as differences.
VOLATILE = ("wall", "write_s", "capture_s", "particle_time", "seconds", "restarted_from", "output_dir", "bytes")


def _dir(run):
    return run if os.path.isdir(run) else os.path.dirname(run)


def _file(run, name, step=None):
    """A run's file `name` (NAME_series.h5 for a series step), or `run` if it is a file."""
    if os.path.isfile(run):
        if step is not None and "_series" not in os.path.basename(run):
            raise ValueError(f"{run}: not a series file (a step needs {name.replace('.h5', '_series.h5')})")
        return run
    return os.path.join(run, name.replace(".h5", "_series.h5") if step is not None else name)


def summary(run):
    """summary.json of a run directory (or the file itself) as a dict."""
    with open(_file(run, "summary.json")) as f:
        return json.load(f)


def history(run):
    """history.csv as {column: numpy array}, in file order."""
    with open(_file(run, "history.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{_file(run, 'history.csv')}: no rows")
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def _h5():
    import h5py
    return h5py


def series(path):
    """The steps of a *_series.h5 file as [(time, group name)], in time order."""
    with _h5().File(path, "r") as f:
        steps = [(float(f[g].attrs["time"]), g) for g in f if g.startswith("step_") and "time" in f[g].attrs]
    return sorted(steps)


def _read(path, group):
    with _h5().File(path, "r") as f:
        g = f[group] if group else f
        return {k: g[k][()] for k in g if not isinstance(g[k], _h5().Group)}


def particles(run, step=None):
    """particles.h5 (or step `step` of a particles_series.h5) as {dataset: array}, the
    rows sorted by particle id, plus "time" for a series step."""
    path = _file(run, "particles.h5", step)
    group, time = "", None
    if step is not None:
        steps = series(path)
        time, group = steps[step]
    d = _read(path, group)
    if "id" in d and len(np.unique(d["id"])) == len(d["id"]):
        order = np.argsort(d["id"], kind="stable")
        d = {k: v[order] for k, v in d.items()}
    if time is not None:
        d["time"] = time
    return d


def bonds(run, step=None):
    """bonds.h5 (or a bonds_series.h5 step) as {dataset: array}: position (2 per bond),
    connectivity, broken, normal_stress, shear_stress and their ratios to the strengths."""
    path = _file(run, "bonds.h5", step)
    group = series(path)[step][1] if step is not None else ""
    return _read(path, group)


def fields(run, step=None):
    """fields.h5 (or a fields_series.h5 step) as {dataset: array [z][y][x](, 3)}."""
    path = _file(run, "fields.h5", step)
    group = series(path)[step][1] if step is not None else ""
    return _read(path, group)


def _volatile(key):
    return any(v in key for v in VOLATILE)


def compare(run_a, run_b, rtol=1e-8):
    """Summary keys of two runs side by side: [(key, a, b, relative difference or None
    for equal non-numbers, "missing" where one run lacks the key)]."""
    a, b = summary(run_a), summary(run_b)
    rows = []
    for k in list(a) + [k for k in b if k not in a]:
        va, vb = a.get(k), b.get(k)
        if k not in a or k not in b:
            rows.append((k, va, vb, "missing"))
        elif all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (va, vb)):
            rows.append((k, va, vb, abs(va - vb) / max(abs(va), abs(vb), 1e-300)))
        else:
            rows.append((k, va, vb, None if va == vb else "differs"))
    return rows


def differs(row, rtol):
    k, _, _, d = row
    if _volatile(k):
        return False
    return d in ("missing", "differs") or (isinstance(d, float) and d > rtol)


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_tip(runs, out, columns=("tip_displacement_m",)):
    """Tip displacement (mm) against time (s) of one or more bending runs."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    for run in runs:
        h = history(run)
        t = h[list(h)[0]]
        for c in columns:
            ax.plot(t, h[c] * 1e3, "o-", ms=3, label=(f"{run}: " if len(runs) > 1 else "") + c)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("displacement [mm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def plot_sweep(csv_path, out, x="porosity", y="dimensionless_permeability", by=("drag_closure", "fibre_arrangement")):
    """K/d^2 against porosity from permeability_sweep.py's csv, one line per closure and arrangement."""
    plt = _pyplot()
    with open(csv_path) as f:
        rows = [r for r in csv.DictReader(l for l in f if not l.startswith("#")) if r.get(y) not in ("", None)]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for label in sorted({tuple(r[k] for k in by) for r in rows}):
        pts = sorted((float(r[x]), float(r[y])) for r in rows if tuple(r[k] for k in by) == label)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", ms=3, label=" ".join(label))
    ax.set_yscale("log")
    ax.set_xlabel(x)
    ax.set_ylabel("K / d$^2$" if y == "dimensionless_permeability" else y)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def plot_fibres(run, out, step=None, color="force_drag"):
    """The fibres in the x-z plane (the flow along x, clamped at z = 0), one line per
    fibre through its spheres in id order, coloured by the magnitude of `color` per
    sphere; the x axis stretched so that the deflection shows."""
    plt = _pyplot()
    from matplotlib.collections import LineCollection
    p = particles(run, step)
    if "fibre_id" not in p:
        raise ValueError(f"{run}: no fibre_id (not a DEM scene's particles)")
    value = np.linalg.norm(p[color], axis=1) if color in p and p[color].ndim == 2 else np.zeros(len(p["id"]))
    segs, vals = [], []
    for fib in np.unique(p["fibre_id"]):
        m = p["fibre_id"] == fib
        xz = p["position"][m][:, [0, 2]]
        segs += [xz[i:i + 2] for i in range(len(xz) - 1)]
        v = value[m]
        vals += list(0.5 * (v[:-1] + v[1:]))
    fig, ax = plt.subplots(figsize=(5, 6))
    lc = LineCollection([s * [1e3, 1e3] for s in segs], array=np.array(vals), cmap="viridis", linewidths=2)
    ax.add_collection(lc)
    ax.autoscale()
    cb = fig.colorbar(lc, ax=ax)
    cb.set_label(f"|{color}| [N]")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    title = f"{os.path.basename(os.path.normpath(_dir(run)))}"
    if "time" in p:
        title += f", t = {p['time']:.4g} s"
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="what", required=True)
    t = sub.add_parser("tip", help="tip displacement against time")
    t.add_argument("runs", nargs="+")
    t.add_argument("-o", "--out", default="tip.png")
    t.add_argument("--column", action="append", help="history columns (default tip_displacement_m)")
    s = sub.add_parser("sweep", help="K/d^2 against porosity from a sweep csv")
    s.add_argument("csv")
    s.add_argument("-o", "--out", default="sweep.png")
    f = sub.add_parser("fibres", help="picture of the deflected fibres")
    f.add_argument("run")
    f.add_argument("--step", type=int, default=None, help="series step (default: the final particles.h5)")
    f.add_argument("--color", default="force_drag")
    f.add_argument("-o", "--out", default="fibres.png")
    c = sub.add_parser("compare", help="two runs' summaries key by key")
    c.add_argument("a")
    c.add_argument("b")
    c.add_argument("--rtol", type=float, default=1e-8)
    a = ap.parse_args(argv)
    if a.what == "tip":
        print("wrote", plot_tip(a.runs, a.out, a.column or ("tip_displacement_m",)))
    elif a.what == "sweep":
        print("wrote", plot_sweep(a.csv, a.out))
    elif a.what == "fibres":
        print("wrote", plot_fibres(a.run, a.out, a.step, a.color))
    else:
        rows = compare(a.a, a.b)
        bad = 0
        for row in rows:
            k, va, vb, d = row
            flag = "DIFF" if differs(row, a.rtol) else ("    " if not _volatile(k) else "(t) ")
            bad += flag == "DIFF"
            dd = f"{d:.2e}" if isinstance(d, float) else (d or "")
            print(f"{flag} {k:45s} {str(va):>22s} {str(vb):>22s} {dd}")
        print(f"{bad} of {len(rows)} keys differ beyond {a.rtol:g} (timings and paths, marked (t), not counted)")
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
