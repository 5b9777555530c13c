#!/usr/bin/python3
"""Force-overlap curve of a single contact written by `tamp contact`.
Usage: plot_contact.py CURVE.csv OUT.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

if len(sys.argv) != 3:
    sys.exit(__doc__)
with open(sys.argv[1], newline="") as f:
    rows = list(csv.DictReader(f))
delta = [float(r["overlap_m"]) * 1e6 for r in rows]
force = [float(r["normal_force_N"]) * 1e3 for r in rows]
fig, ax = plt.subplots(figsize=(6, 4.5), dpi=120)
ax.plot(delta, force, "-", lw=1.2)
ax.axhline(0.0, color="0.6", lw=0.8)
ax.axvline(0.0, color="0.6", lw=0.8)
ax.set_xlabel("overlap δ [µm]")
ax.set_ylabel("normal force F_n [mN] (repulsive > 0)")
ax.set_title(f"Single contact: {sys.argv[1].split('/')[-1]}")
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(sys.argv[2])
print(f"wrote {sys.argv[2]}")
