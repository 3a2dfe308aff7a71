#!/usr/bin/python3
"""Plot columns of a run's history.csv against its first column (jobs/fibrepost.py).
  jobs/plot_history.py output/bending/history.csv docs/bending_tip.png [column ...]"""
import sys

import fibrepost

src, dst = sys.argv[1], sys.argv[2]
cols = sys.argv[3:] or [c for c in fibrepost.history(src) if c != "time_s"]
print("wrote", fibrepost.plot_tip([src], dst, cols))
