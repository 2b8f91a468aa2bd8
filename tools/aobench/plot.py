#!/usr/bin/env python3
"""GPU ms against error for every AO configuration, with the Pareto front (docs/AOBENCH.md).

usage: plot.py aobench.csv aobench_pareto.png   (run by shroud-aobench when matplotlib is present)

The error is the RMS of the held-out views' RMSE. When the CSV has distance classes (shroud-aobench
--suite), the figure has one panel for all views and one for each class; the front is the one marked
over all views.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLES = {"sc2": ("tab:blue", "o"), "sc2_classic": ("tab:green", "^"), "hemisphere": ("tab:orange", "s"),
          "gtao": ("tab:red", "D"), "gtao_bitmask": ("tab:purple", "P"), "sc2_guard": ("tab:cyan", "v"),
          "rtao": ("tab:brown", "*")}


def value(row, column):
    try:
        v = float(row[column])
    except (KeyError, ValueError):
        return math.nan
    return v


def panel(ax, rows, column, title, annotate):
    for tech, (color, marker) in STYLES.items():
        pts = [r for r in rows if r["technique"] == tech and not math.isnan(value(r, column))]
        for blur_none in (True, False):
            sel = [r for r in pts if (r["blur"] == "none") == blur_none]
            if not sel:
                continue
            ax.scatter([value(r, "total_ms") for r in sel], [value(r, column) for r in sel], marker=marker,
                       alpha=0.85, s=30, edgecolors=color, facecolors="none" if blur_none else color,
                       label=f"{tech} ({'raw, no blur' if blur_none else 'blurred'})")
    front = sorted((r for r in rows if r["pareto"] == "1"), key=lambda r: value(r, "total_ms"))
    ax.plot([value(r, "total_ms") for r in front], [value(r, column) for r in front], "k--", lw=1,
            label="Pareto front (all views)")
    if annotate:
        for r in front:
            ax.annotate(r["config"], (value(r, "total_ms"), value(r, column)), fontsize=6, xytext=(4, 3),
                        textcoords="offset points")
    for r in rows:
        if r["fitted"] == "0":
            ax.scatter([value(r, "total_ms")], [value(r, column)], s=140, facecolors="none", edgecolors="red",
                       linewidths=1.5)
            ax.annotate(r["config"], (value(r, "total_ms"), value(r, column)), fontsize=6, color="red",
                        xytext=(4, -10), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_xlabel("GPU ms (thickness + AO + blur passes, median of frames, mean over timed cameras)")
    ax.set_ylabel("RMS of the held-out views' RMSE")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    error = "rmse_views" if rows and "rmse_views" in rows[0] else "rmse"
    classes = [(c, f"rmse_{c}") for c in ("close", "mid", "rts")
               if rows and any(not math.isnan(value(r, f"rmse_{c}")) for r in rows)]
    if len(classes) > 1:
        fig, axes = plt.subplots(2, 2, figsize=(14, 10), dpi=100)
        panels = [("all held-out views", error)] + [(f"{c} views", col) for c, col in classes]
        for ax, (title, column) in zip(axes.flat, panels):
            panel(ax, rows, column, f"AO speed against error: {title}", annotate=column == error)
        axes.flat[0].legend(fontsize=7)
    else:
        fig, ax = plt.subplots(figsize=(9, 6), dpi=110)
        panel(ax, rows, error, "AO speed against error (red rings: presets as shipped / published)", True)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
