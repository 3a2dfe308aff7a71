"""Helpers of jobs/accuracy_study.py: the cases and knobs, one timed run, the
reference (additive knob-converged value, Richardson where the order is known),
the tables, the CSV and the Pareto plot. No matplotlib needed except for the plot."""
import csv, json, math, os, re, resource, shutil, subprocess, tempfile

import fibrepost

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LOCK = "/tmp/fibreperm-timing.lock"
GRID = ["-da_grid_x", "-da_grid_y", "-da_grid_z"]


def perm_quantity(summary, outdir, case):
    return summary["dimensionless_permeability"]


def bending_quantity(summary, outdir, case):
    """Largest tip displacement at t* = the case's end time, linear between fluid
    steps in history.csv (the runs end on a whole fluid step at or after t*)."""
    t_star = float(case["case"]["-end_time"])
    h = fibrepost.history(outdir)
    ts = [0.0] + list(h["time_s"])
    qs = [0.0] + list(h["tip_displacement_m"])
    for i in range(1, len(ts)):
        if ts[i] >= t_star - 1e-12:
            w = (t_star - ts[i - 1]) / (ts[i] - ts[i - 1])
            return qs[i - 1] + w * (qs[i] - qs[i - 1])
    raise RuntimeError(f"history ends at {ts[-1]} s before t* = {t_star} s")


# Each knob: values coarse -> fine as (label, {option: value or None}, h); h is the
# step size Richardson uses (None: not a step); order p (None: the finest value is
# the converged one); "base" is the label of the base case's value.
def _grid(label, h, **kw):
    return (label, {f"-da_grid_{k}": str(v) for k, v in kw.items()}, h)


def _tol(opt, vals):
    return [(v, {opt: v}, None) for v in vals]


PERMEABILITY = dict(
    file="input/permeability.opts",
    case={},
    knob_base={},
    quantity=perm_quantity,
    unit="K/d^2",
    knobs=[
        dict(name="grid_x (T/h_x)", base="32", order=None, ref="16", values=[
            _grid("8", 0.015 / 24, x=24), _grid("16", 0.015 / 48, x=48), _grid("32", 0.015 / 96, x=96),
            _grid("64", 0.015 / 192, x=192), _grid("96", 0.015 / 288, x=288)]),
        dict(name="grid_yz (d/h_yz)", base="0.4", order=None, ref="0.1", values=[
            _grid("0.1", 0.8e-3, y=1, z=1), _grid("0.2", 0.4e-3, y=2, z=2), _grid("0.4", 0.2e-3, y=4, z=4), _grid("0.8", 0.1e-3, y=8, z=8),
            _grid("1.6", 0.05e-3, y=16, z=16)]),
        dict(name="voidfraction", base="exact", order=None, ref="exact", values=[
            ("centre", {"-couple_voidfraction": "centre"}, None),
            ("divided", {"-couple_voidfraction": "divided"}, None),
            ("exact", {"-couple_voidfraction": "exact"}, None)]),
        dict(name="flow_picard_rtol", base="1e-8", order=None,
             values=_tol("-flow_picard_rtol", ["1e-2", "1e-3", "1e-4", "1e-6", "1e-8", "1e-10"])),
        dict(name="flow_linear_rtol", base="1e-8", order=None,
             values=_tol("-flow_linear_rtol", ["1e-4", "1e-6", "1e-8", "1e-10"])),
        dict(name="flow_picard_linear_rtol", base="1e-3", order=None,
             values=_tol("-flow_picard_linear_rtol", ["3e-1", "1e-1", "1e-2", "1e-3", "1e-4"])),
        dict(name="flow_convection", base="true", order=None, ref="true", values=[
            ("false", {"-flow_convection": "false"}, None), ("true", {"-flow_convection": "true"}, None)]),
    ],
    # every knob at its converged value in one run: the homogenised grid, tight tolerances
    all_fine={"-da_grid_x": "48", "-da_grid_y": "1", "-da_grid_z": "1", "-flow_picard_rtol": "1e-10",
              "-flow_linear_rtol": "1e-10", "-flow_picard_linear_rtol": "1e-4"},
    # Q_ref: the closed form of a uniform bed of the same spheres at the bundle's achieved
    # porosity (Di Felice, K = mu n^2/(N c(U/n)), through the fluid solver as -bundle_model
    # homogeneous, which couple_uniform_bed checks against the closed form to 1e-13)
    reference={"-bundle_model": "homogeneous", "-fibre_porosity": "0.648141622798", "-da_grid_x": "48",
               "-flow_picard_rtol": "1e-10", "-flow_linear_rtol": "1e-12"},
)

# The reduced bending case: input/bending.opts with fibres of half the length
# (1.6 mm, 20 spheres; box 2 x 0.32 x 1.6 mm, 20 x 4 x 8 cells: the file's h) to
# t* = 1 ms (the tip is at ~80 % of its peak, still moving), the DEM step fixed at
# 2.5e-8 s (0.171 of the critical 1.46e-7 s) and 2000 DEM steps per fluid step
# (5e-5 s), so the intervals divide t*; history every fluid step.
BENDING = dict(
    file="input/bending.opts",
    case={"-domain_size": "0.002,0.00032,0.0016", "-fibre_length": "0.0016", "-da_grid_z": "8",
          "-end_time": "0.001", "-output_interval": "0"},
    knob_base={"-dem_dt": "2.5e-08", "-couple_interval": "2000"},
    quantity=bending_quantity,
    unit="tip m",
    knobs=[
        dict(name="grid_x (T/h_x)", base="3.2", order=None, ref="1.6", values=[
            _grid("0.8", 0.4e-3, x=5), _grid("1.6", 0.2e-3, x=10), _grid("3.2", 0.1e-3, x=20),
            _grid("6.4", 0.05e-3, x=40)]),
        dict(name="grid_y (d/h_y)", base="1", order=None, ref="0.25", values=[
            _grid("0.25", 0.32e-3, y=1), _grid("0.5", 0.16e-3, y=2), _grid("1", 0.08e-3, y=4),
            _grid("2", 0.04e-3, y=8)]),
        dict(name="grid_z (L/h_z)", base="8", order=None, values=[
            _grid("4", 0.4e-3, z=4), _grid("8", 0.2e-3, z=8), _grid("16", 0.1e-3, z=16)]),
        dict(name="couple_interval", base="2000", order=1, values=[
            (str(n), {"-couple_interval": str(n)}, n * 2.5e-8) for n in [20000, 8000, 4000, 2000, 1000, 500]]),
        # the DEM step at a fixed fluid step 5e-5 s (dt x interval constant); label = dt / critical
        dict(name="dem_dt / critical", base="0.171", order=2, values=[
            (f"{dt / 1.46059348668e-07:.3g}", {"-dem_dt": f"{dt:.4g}", "-couple_interval": str(n)}, dt)
            for dt, n in [(1.25e-7, 400), (1e-7, 500), (5e-8, 1000), (2.5e-8, 2000), (1.25e-8, 4000)]]),
        dict(name="voidfraction", base="exact", order=None, ref="exact", values=[
            ("centre", {"-couple_voidfraction": "centre"}, None),
            ("divided", {"-couple_voidfraction": "divided"}, None),
            ("exact", {"-couple_voidfraction": "exact"}, None)]),
        dict(name="flow_linear_rtol", base="1e-8", order=None,
             values=_tol("-flow_linear_rtol", ["1e-3", "1e-4", "1e-6", "1e-8", "1e-10"])),
        dict(name="flow_picard_rtol", base="1e-8", order=None,
             values=_tol("-flow_picard_rtol", ["1e-3", "1e-4", "1e-6", "1e-8", "1e-10"])),
        # the same two time knobs on the homogenised grid (10 x 1 x 8), where the void fraction
        # is cheap and the cost balance differs; not part of Q_ref (additive=False)
        dict(name="couple_interval @10x1", base=None, order=1, additive=False, values=[
            (str(n), {"-couple_interval": str(n), "-da_grid_x": "10", "-da_grid_y": "1"}, n * 2.5e-8)
            for n in [40000, 20000, 8000, 4000, 2000, 1000, 500, 250]]),
        # z along the fibre: 8 and 16 cells agree (3.6e-5); 32 cells (h_z = 50 um < the sphere
        # spacing 80 um) leaves the homogenised regime as x and y do: the plateau is the limit
        dict(name="grid_z @10x1", base=None, order=None, ref="16", additive=False, values=[
            (str(z), {"-da_grid_z": str(z), "-couple_interval": "500", "-da_grid_x": "10", "-da_grid_y": "1"},
             0.0016 / z) for z in (8, 16, 32)]),
        dict(name="dem_dt / critical @10x1", base=None, order=2, additive=False, values=[
            (f"{dt / 1.46059348668e-07:.3g}", {"-dem_dt": f"{dt:.4g}", "-couple_interval": str(n), "-da_grid_x": "10",
                                              "-da_grid_y": "1"}, dt)
            for dt, n in [(1.25e-7, 400), (1e-7, 500), (5e-8, 1000), (2.5e-8, 2000), (1.25e-8, 4000)]]),
    ],
    all_fine={"-da_grid_x": "10", "-da_grid_y": "1", "-da_grid_z": "16", "-dem_dt": "1.25e-8",
              "-couple_interval": "1000", "-flow_linear_rtol": "1e-10", "-flow_picard_rtol": "1e-10"},
    # Q_ref = the all-finest run + (Q_k* - Q_k(its value)) for the knobs whose sweeps give
    # the remaining error at that run's settings (fluid step 1.25e-5 s = 500 x 2.5e-8 s)
    correct_all_fine=[("couple_interval @10x1", "500"), ("dem_dt / critical @10x1", "0.0856"),
                      ("grid_z @10x1", "16")],
)

SCENES = {"permeability": PERMEABILITY, "bending": BENDING}


def parse_stages(path):
    """PetscLogStage name -> (seconds, percent of total) from a -log_view file."""
    out, on = {}, False
    for line in open(path):
        if line.startswith("Summary of Stages"):
            on = True
            continue
        if on:
            m = re.match(r"\s*\d+:\s+(.+?):\s+([0-9.eE+-]+)\s+([0-9.]+)%", line)
            if m:
                out[m.group(1).strip()] = (float(m.group(2)), float(m.group(3)))
            elif out and not line.strip():
                break
    return out


def options_file(case, keep_grid):
    """The case's options file, without its -da_grid lines when a preset is to choose the grid."""
    src = os.path.join(ROOT, case["file"])
    if keep_grid:
        return src
    fd, path = tempfile.mkstemp(prefix="acc_", suffix=".opts")
    with os.fdopen(fd, "w") as f:
        for line in open(src):
            if line.split() and line.split()[0] in GRID:
                continue
            f.write(line)
    return path


def merged(case, opts, keep_grid=True):
    """Options of a point: the case, the knob base values, then the point's own
    (a value None removes an option). Presets (keep_grid False) get only the case."""
    d = dict(case["case"])
    if keep_grid:
        d.update(case["knob_base"])
    for k, v in opts.items():
        if v is None:
            d.pop(k, None)
        else:
            d[k] = v
    # a value equal to the options file's is the same run: drop it (one base run)
    if keep_grid:
        fv = {}
        for line in open(os.path.join(ROOT, case["file"])):
            w = line.split()
            if len(w) >= 2 and w[0].startswith("-"):
                fv[w[0]] = w[1]
        for k in [k for k, v in d.items() if fv.get(k) == v and k not in case["case"]]:
            d.pop(k)
    return d


def run(exe, ranks, case, opts, repeat=1, keep_grid=True, extra=()):
    """One point: `repeat` timed runs under the timing lock; the fastest is kept."""
    d = merged(case, opts, keep_grid)
    argv = []
    for k, v in d.items():
        argv += [k, v]
    argv += list(extra)
    ofile = options_file(case, keep_grid)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    best = None
    for _ in range(repeat):
        out = tempfile.mkdtemp(prefix="acc_run_")
        log = os.path.join(out, "log_view.txt")
        loadf = os.path.join(out, "load.txt")
        cmd = ["mpirun", "--oversubscribe", "-n", str(ranks), exe, "-options_file", ofile] + argv + \
              ["-output_dir", out, "-log_view", ":" + log]
        inner = "cat /proc/loadavg > {0}; {1}; rc=$?; cat /proc/loadavg >> {0}; exit $rc".format(
            loadf, " ".join("'" + c + "'" for c in cmd))
        t0 = __import__("time").time()
        ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        p = subprocess.run(["flock", LOCK, "bash", "-c", inner], env=env, capture_output=True, text=True)
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        ext = __import__("time").time() - t0
        r = dict(argv=" ".join(argv), rc=p.returncode, external_s=ext,
                 cpu_s=(ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime),
                 load=" | ".join(l.split(" ")[0] for l in open(loadf).read().split("\n") if l.strip())
                 if os.path.exists(loadf) else "")
        sp = os.path.join(out, "summary.json")
        if p.returncode == 0 and os.path.exists(sp):
            s = fibrepost.summary(sp)
            r.update(ok=True, Q=case["quantity"](s, out, case), wall_s=s["wall_time_s"],
                     stages=parse_stages(log) if os.path.exists(log) else {},
                     summary={k: v for k, v in s.items() if isinstance(v, (int, float, str, bool))},
                     applied=[l for l in p.stdout.splitlines() if "accuracy" in l])
        else:
            errl = [l for l in p.stderr.splitlines() if "error" in l]
            r.update(ok=False, error_line=(errl[-1] if errl else f"exit {p.returncode}"), wall_s=ext)
        shutil.rmtree(out, ignore_errors=True)
        if best is None or (r["ok"] and (not best["ok"] or r["wall_s"] < best["wall_s"])):
            best = r
        if not r["ok"]:
            break
    if not keep_grid:
        os.unlink(ofile)
    return best


def observed_order(hs, qs):
    """p with (q3-q2)/(q2-q1) = (h3^p-h2^p)/(h2^p-h1^p), h1 < h2 < h3 (bisection); None if not monotone."""
    (h1, h2, h3), (q1, q2, q3) = hs, qs
    if q2 == q1:
        return None
    ratio = (q3 - q2) / (q2 - q1)
    if ratio <= 0:
        return None
    f = lambda p: (h3 ** p - h2 ** p) / (h2 ** p - h1 ** p) - ratio
    lo, hi = 0.05, 8.0
    if f(lo) * f(hi) > 0:
        return None
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def converged_value(knob, pts):
    """Q_k*: Richardson from the two finest (order known) or the finest / the named reference value."""
    by = {p["value"]: p for p in pts if p.get("ok")}
    labels = [v[0] for v in knob["values"] if v[0] in by]
    hs = {v[0]: v[2] for v in knob["values"]}
    if knob.get("ref"):
        return by[knob["ref"]]["Q"], f"= {knob['ref']}", None
    if knob["order"] is None:
        return by[labels[-1]]["Q"], f"finest ({labels[-1]})", None
    f1, f2 = labels[-1], labels[-2]
    q1, q2, h1, h2 = by[f1]["Q"], by[f2]["Q"], hs[f1], hs[f2]
    p = knob["order"]
    qx = q1 + (q1 - q2) / ((h2 / h1) ** p - 1)
    pobs = None
    if len(labels) >= 3:
        f3 = labels[-3]
        pobs = observed_order((h1, h2, hs[f3]), (q1, q2, by[f3]["Q"]))
    return qx, f"Richardson p={p} from {f2}, {f1}", pobs


def pareto(pts):
    """Indices of the points no other point beats in both time and error."""
    order = sorted(range(len(pts)), key=lambda i: (pts[i]["wall_s"], pts[i]["err"]))
    front, best = [], float("inf")
    for i in order:
        if pts[i]["err"] < best:
            front.append(i)
            best = pts[i]["err"]
    return front


def stage_text(st):
    tot = sum(v[1] for v in st.values()) or 1
    return ", ".join(f"{k} {v[1]:.0f}%" for k, v in sorted(st.items(), key=lambda kv: -kv[1][1]) if v[1] >= 1)


def report(results, root):
    lines = []
    plot = {}
    for scene, pts in results.items():
        case = SCENES[scene]
        base_key = None
        # base: the point whose options equal the knob base values exactly
        basepts = [p for p in pts if p.get("ok") and any(k["name"] == p["knob"] and k["base"] == p["value"]
                                                         for k in case["knobs"])]
        if not basepts:
            lines.append(f"{scene}: no base point")
            continue
        qbase = basepts[0]["Q"]
        qadd, parts = qbase, []
        conv = {}
        for knob in case["knobs"]:
            kp = [p for p in pts if p.get("knob") == knob["name"]]
            try:
                qk, how, pobs = converged_value(knob, kp)
            except (KeyError, IndexError):
                continue
            conv[knob["name"]] = qk
            if knob.get("additive", True):
                qadd += qk - qbase
            parts.append((knob["name"], qk, how, pobs, knob.get("additive", True)))
        refp = [p for p in pts if p.get("knob") == "reference" and p.get("ok")]
        allf = [p for p in pts if p.get("knob") == "all_fine" and p.get("ok")]
        how_ref = "reference run" if refp else "additive"
        qref = refp[0]["Q"] if refp else qadd
        if case.get("correct_all_fine") and allf:
            qref = allf[0]["Q"]
            for kn, lab in case["correct_all_fine"]:
                qk = conv[kn]
                ql = [p for p in pts if p.get("knob") == kn and p["value"] == lab][0]["Q"]
                qref += qk - ql
                lines.append(f"correction {kn} at {lab}: {qk - ql:+.3e}")
            how_ref = "all-finest run + Richardson corrections"
        lines.append(f"\n### {scene}: base {case['unit']} = {qbase:.6e}; Q_ref = {qref:.6e} "
                     f"({how_ref}); additive estimate {qadd:.6e} "
                     f"({(qadd / qref - 1):+.2e}); all-finest run "
                     + (f"{allf[0]['Q']:.6e} ({(allf[0]['Q'] / qref - 1):+.2e})" if allf else "-"))
        lines.append("\n| knob | converged value | how | observed order | in Q_ref |\n|---|---|---|---|---|")
        for n, qk, how, pobs, add in parts:
            lines.append(f"| {n} | {qk:.6e} | {how} | {'' if pobs is None else f'{pobs:.2f}'} | {'yes' if add else 'no'} |")
        rows = []
        for p in pts:
            if not p.get("ok"):
                rows.append(dict(knob=p["knob"], value=p["value"], wall_s=p.get("wall_s"), cpu_s=p.get("cpu_s"), Q=None, err=None,
                                 err_knob=None, stages=p.get("error_line", ""), load=p.get("load", ""),
                                 options=p.get("options", "")))
                continue
            e = abs(p["Q"] - qref) / abs(qref)
            ek = abs(p["Q"] - conv[p["knob"]]) / abs(conv[p["knob"]]) if p["knob"] in conv else None
            rows.append(dict(knob=p["knob"], value=p["value"], wall_s=p["wall_s"], cpu_s=p.get("cpu_s"), Q=p["Q"], err=e, err_knob=ek,
                             stages=stage_text(p.get("stages", {})), load=p.get("load", ""),
                             options=p.get("options", "")))
        ok = [r for r in rows if r["Q"] is not None and r["knob"] != "reference"]
        front = set(id(ok[i]) for i in pareto(ok))
        for r in rows:
            r["pareto"] = id(r) in front
        lines.append(f"\n| knob | value | wall s | stages | {case['unit']} | error vs own knob limit | error vs Q_ref | front | load (before, after) |")
        lines.append("|---|---|---|---|---|---|---|---|---|")
        for r in rows:
            if r["Q"] is None:
                lines.append(f"| {r['knob']} | {r['value']} | {r['wall_s']:.2f} | failed: {r['stages']} | | | | | {r['load']} |")
                continue
            ek = "" if r["err_knob"] is None else f"{r['err_knob']:.2e}"
            lines.append(f"| {r['knob']} | {r['value']} | {r['wall_s']:.2f} | {r['stages']} | {r['Q']:.6e} | {ek} | "
                         f"{r['err']:.2e} | {'*' if r['pareto'] else ''} | {r['load']} |")
        with open(os.path.join(root, "docs", f"accuracy_{scene}.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=["knob", "value", "wall_s", "cpu_s", "Q", "err", "err_knob", "pareto", "stages",
                                              "load", "options"])
            w.writeheader()
            w.writerows(rows)
        plot[scene] = (ok, qref, case["unit"])
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        lines.append("(no matplotlib: no plot; /usr/bin/python3 with python3-matplotlib draws it)")
        return "\n".join(lines)
    fig, axes = plt.subplots(1, len(plot), figsize=(6.2 * len(plot), 4.8))
    axes = [axes] if len(plot) == 1 else axes
    for ax, (scene, (ok, qref, unit)) in zip(axes, plot.items()):
        knobs = []
        for r in ok:
            if r["knob"] not in knobs:
                knobs.append(r["knob"])
        marks = "osD^v<>ph"
        for i, k in enumerate(knobs):
            rs = [r for r in ok if r["knob"] == k]
            floor = 1e-9
            if k == "preset":
                ax.scatter([r["wall_s"] for r in rs], [max(r["err"], floor) for r in rs], marker="*", s=180,
                           c="k", zorder=5, label="presets")
                for r in rs:
                    ax.annotate(r["value"], (r["wall_s"], max(r["err"], floor)), textcoords="offset points",
                                xytext=(6, 4), fontsize=8)
            else:
                ax.scatter([r["wall_s"] for r in rs], [max(r["err"], floor) for r in rs], marker=marks[i % len(marks)],
                           s=30, label=k, alpha=0.8)
        fr = sorted([r for r in ok if r["pareto"]], key=lambda r: r["wall_s"])
        ax.step([r["wall_s"] for r in fr], [max(r["err"], 1e-9) for r in fr], where="post", c="r", lw=1.5,
                label="Pareto front")
        ax.set_xscale("log"); ax.set_yscale("log")
        ax.set_xlabel("wall time s (2 ranks, 2-core shared machine)")
        ax.set_ylabel(f"relative error of {unit} vs reference")
        ax.set_title(f"{scene}{' (reduced case)' if scene == 'bending' else ''}: error vs reference {qref:.4g}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(root, "docs", "accuracy_pareto.png"), dpi=110)
    lines.append("wrote docs/accuracy_pareto.png")
    return "\n".join(lines)
