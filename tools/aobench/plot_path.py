#!/usr/bin/env python3
"""Speed against temporal error along a path (docs/AOBENCH.md, "Along a path").

usage: plot_path.py path.csv path.png   (run by shroud-aobench --path when matplotlib is present)

path.csv has one row per graph, size and motion (shroud-aobench --inspect GRAPH --path N). Two panels
side by side: the frame's GPU ms against the converged RMSE, and against the flicker; each point is a
graph, labelled with its ghosting. Rows of another size, path, motion or view count than the last
row's are left out.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(row, column):
    try:
        return float(row[column])
    except (KeyError, ValueError):
        return math.nan


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    columns = ("graph", "width", "height", "frames", "objects", "views", "frame_ms", "converged_rmse", "flicker",
               "ghosting")
    try:
        with open(sys.argv[1], newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        sys.exit(f"{sys.argv[1]}: error: cannot read it as shroud-aobench's path.csv: {e}")
    # Rows another program or a damaged file left (a missing column, a line of other text) are skipped.
    rows = [r for r in rows if all(r.get(c) for c in columns)]
    if not rows:
        sys.exit(f"{sys.argv[1]}: error: no row of shroud-aobench's path.csv")
    last = rows[-1]
    key = ("width", "height", "frames", "objects", "views")
    rows = [r for r in rows if all(r[k] == last[k] for k in key)]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, column, title in ((axes[0], "converged_rmse", "converged RMSE"), (axes[1], "flicker", "flicker")):
        for r in rows:
            x, y = number(r, "frame_ms"), number(r, column)
            if math.isnan(x) or math.isnan(y):
                continue
            temporal = "temporal" in r["graph"]
            ax.scatter([x], [y], s=40, marker="o" if temporal else "s",
                       color="tab:red" if r["graph"].startswith("gtao") else "tab:blue",
                       facecolors="none" if temporal else None)
            ax.annotate(f"{r['graph'].removesuffix('.toml')}\nghosting {number(r, 'ghosting'):.3f}", (x, y),
                        textcoords="offset points", xytext=(5, 4), fontsize=7)
        ax.set_xlabel(f"frame GPU ms at {last['width']}x{last['height']}")
        ax.set_ylabel(title)
        ax.set_title(f"{title} along a path of {last['frames']} frames, objects {last['objects']}")
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
