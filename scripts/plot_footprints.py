#!/usr/bin/python3
"""Draws the footprints of walks: where each foot stood on the ground, from the simulator's
world foot positions (hexapod_experiment --footprints, one *_feet.csv per run).

Usage: plot_footprints.py OUT.png TITLE=FEET.csv [TITLE=FEET.csv ...]
  Each panel is one run, seen from above: one mark per stance (the foot's mean position while in
  contact), coloured by leg, and the chest's path. Needs python3-matplotlib.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]


def stances(path):
    """{leg: [(x, y), ...]} one point per contact period, and the chest's path."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    legs = [k[:-8] for k in rows[0] if k.endswith("_contact")]
    out = {leg: [] for leg in legs}
    for leg in legs:
        run = []
        for r in rows:
            if r[leg + "_contact"] == "1":
                run.append((float(r[leg + "_x"]), float(r[leg + "_y"])))
            elif run:
                out[leg].append(tuple(sum(c) / len(run) for c in zip(*run)))
                run = []
        if run:
            out[leg].append(tuple(sum(c) / len(run) for c in zip(*run)))
    chest = [(float(r["body_x"]), float(r["body_y"])) for r in rows]
    return out, chest


def main(argv):
    if len(argv) < 3 or any("=" not in a for a in argv[2:]):
        sys.stderr.write(__doc__)
        return 64
    panels = [a.split("=", 1) for a in argv[2:]]
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 5), squeeze=False)
    for ax, (title, path) in zip(axes[0], panels):
        feet, path_xy = stances(path)
        for k, (leg, pts) in enumerate(feet.items()):
            if pts:
                xs, ys = zip(*pts)
                ax.plot(xs, ys, "o", ms=4, color=COLOURS[k % len(COLOURS)], label=leg)
        if path_xy:
            xs, ys = zip(*path_xy)
            ax.plot(xs, ys, "-", color="0.4", lw=1.2, label="chest")
            ax.plot(xs[:1], ys[:1], "k>", ms=7, label="start")
        ax.set_title(title)
        ax.set_xlabel("world x (m)")
        ax.set_ylabel("world y (m)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, lw=0.3)
    axes[0][0].legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(argv[1], dpi=110)
    print(argv[1])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
