#!/usr/bin/python3
"""Figures of a die-compaction run: the compaction curve (punch pressure versus relative density)
and pressures and bed height versus time. Usage: plot_compaction.py OUTDIR  (writes OUTDIR/*.png)"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_series(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")
    cols = {k: [] for k in rows[0]}
    for r in rows:
        for k, v in r.items():
            cols[k].append(v if k == "stage" else float(v))
    return cols


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    s = read_series(out / "timeseries.csv")
    stages = s["stage"]
    mpa = [p / 1e6 for p in s["upper_punch_pressure_Pa"]]
    lower_mpa = [p / 1e6 for p in s["lower_punch_pressure_Pa"]]
    wall_mpa = [p / 1e6 for p in s["die_wall_pressure_Pa"]]
    t_ms = [t * 1e3 for t in s["time_s"]]

    fig, ax = plt.subplots(figsize=(6, 4.5), dpi=120)
    for stage, colour in (("press", "tab:blue"), ("hold", "tab:green"), ("release", "tab:red")):
        idx = [k for k, st in enumerate(stages) if st == stage]
        if idx:
            ax.plot([s["relative_density"][k] for k in idx], [mpa[k] for k in idx], ".-", ms=2,
                    color=colour, label=stage)
    ax.set_xlabel("relative density of the bed [-]")
    ax.set_ylabel("upper punch pressure [MPa]")
    ax.set_title("Compaction curve")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "compaction_curve.png")

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), dpi=120, sharex=True)
    a1.plot(t_ms, mpa, label="upper punch")
    a1.plot(t_ms, lower_mpa, label="lower punch")
    a1.plot(t_ms, wall_mpa, label="die wall (radial)")
    a1.set_ylabel("pressure [MPa]")
    a1.grid(alpha=0.3)
    a1.legend()
    a2.plot(t_ms, [h * 1e3 for h in s["bed_height_m"]], color="k")
    a2.set_ylabel("bed height [mm]")
    a2.set_xlabel("time [ms]")
    a2.grid(alpha=0.3)
    # Stage boundaries, labelled once.
    for a in (a1, a2):
        for k in range(1, len(stages)):
            if stages[k] != stages[k - 1]:
                a.axvline(t_ms[k], color="0.6", lw=0.8, ls="--")
    # Label each stage at its start, skipping stages too short to see (the instantaneous fill).
    starts = [k for k in range(len(stages)) if k == 0 or stages[k] != stages[k - 1]]
    span = max(t_ms[-1] - t_ms[0], 1e-12)
    for n, k in enumerate(starts):
        end = t_ms[starts[n + 1]] if n + 1 < len(starts) else t_ms[-1]
        if end - t_ms[k] > 0.02 * span:
            a2.text(t_ms[k], a2.get_ylim()[1], " " + stages[k], va="top", fontsize=8, color="0.3")
    fig.suptitle("Pressures and bed height")
    fig.tight_layout()
    fig.savefig(out / "pressures_vs_time.png")
    print(f"wrote {out / 'compaction_curve.png'} and {out / 'pressures_vs_time.png'}")


if __name__ == "__main__":
    main()
