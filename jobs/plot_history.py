#!/usr/bin/python3
"""Plot columns of a run's history.csv against its first column.
  jobs/plot_history.py output/bending/history.csv docs/bending_tip.png [column ...]"""
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
src, dst = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(src)))
x = list(rows[0].keys())[0]
cols = sys.argv[3:] or list(rows[0].keys())[1:]
fig, ax = plt.subplots(figsize=(6, 4))
for c in cols:
    ax.plot([float(r[x]) for r in rows], [float(r[c]) * 1e3 for r in rows], "o-", ms=3, label=c)
ax.set_xlabel(x); ax.set_ylabel("displacement [mm]"); ax.grid(alpha=0.3); ax.legend(fontsize=8)
fig.tight_layout(); fig.savefig(dst, dpi=120)
print("wrote", dst)
