#!/usr/bin/env python3
"""GPU ms against RMSE for every AO configuration, with the Pareto front (docs/AOBENCH.md).

usage: plot.py aobench.csv aobench_pareto.png   (run by shroud-aobench when matplotlib is present)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    fig, ax = plt.subplots(figsize=(9, 6), dpi=110)
    styles = {"sc2": ("tab:blue", "o"), "sc2_classic": ("tab:green", "^"), "hemisphere": ("tab:orange", "s"),
              "gtao": ("tab:red", "D")}
    for tech, (color, marker) in styles.items():
        pts = [r for r in rows if r["technique"] == tech]
        for blur_none in (True, False):
            sel = [r for r in pts if (r["blur"] == "none") == blur_none]
            if not sel:
                continue
            ax.scatter([float(r["total_ms"]) for r in sel], [float(r["rmse"]) for r in sel], marker=marker,
                       alpha=0.85, s=36, edgecolors=color, facecolors="none" if blur_none else color,
                       label=f"{tech} ({'raw, no blur' if blur_none else 'blurred'})")
    front = sorted((r for r in rows if r["pareto"] == "1"), key=lambda r: float(r["total_ms"]))
    ax.plot([float(r["total_ms"]) for r in front], [float(r["rmse"]) for r in front], "k--", lw=1,
            label="Pareto front")
    for r in front:
        ax.annotate(r["config"], (float(r["total_ms"]), float(r["rmse"])), fontsize=7, xytext=(4, 3),
                    textcoords="offset points")
    for r in rows:
        if r["fitted"] == "0":
            ax.scatter([float(r["total_ms"])], [float(r["rmse"])], s=160, facecolors="none", edgecolors="red",
                       linewidths=1.5)
            ax.annotate(r["config"], (float(r["total_ms"]), float(r["rmse"])), fontsize=7, color="red",
                        xytext=(4, -10), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_xlabel("GPU ms (thickness + AO + blur passes, median of frames, mean over cameras)")
    ax.set_ylabel("RMSE against the ray-traced reference (held-out cameras)")
    ax.set_title("AO speed against error (red rings: presets as shipped / published)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
