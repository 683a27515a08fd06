#!/usr/bin/python3
"""Draws what RViz shows of hexapod_state_publisher: the robot's legs from /tf and /tf_static and
the stability markers, in the gravity-aligned frame G (paper Figs. 13-15).

Usage: plot_markers.py DUMP.jsonl OUT.png [PREFIX]
  DUMP.jsonl is hexapod_cyclone_viz --dump (the last /tf_static, /tf and marker array it saw);
  PREFIX is the frame prefix (default hexapod/). Needs Debian's python3-matplotlib.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LINE_STRIP, SPHERE, ARROW, TEXT = 4, 2, 0, 9


def rotation(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def frames_in(root, transforms):
    """{frame: (R, p)} of every frame reachable from root."""
    pose = {root: (np.eye(3), np.zeros(3))}
    pending = list(transforms)
    while pending:
        rest = [t for t in pending if t["parent"] not in pose]
        for t in pending:
            if t["parent"] in pose:
                R0, p0 = pose[t["parent"]]
                pose[t["child"]] = (R0 @ rotation(t["q"]), R0 @ np.array(t["t"]) + p0)
        if len(rest) == len(pending):
            break
        pending = rest
    return pose


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    prefix = sys.argv[3] if len(sys.argv) == 4 else "hexapod/"
    last = {}
    with open(sys.argv[1], encoding="utf-8") as f:
        for line in f:
            last.update(json.loads(line))
    for key in ("tf_static", "tf", "markers"):
        if key not in last:
            sys.exit(f"plot_markers: {sys.argv[1]} holds no {key}")
    pose = frames_in(prefix + "G", last["tf_static"] + last["tf"])
    legs = sorted({t["child"][len(prefix):-len("_foot")] for t in last["tf_static"] if t["child"].endswith("_foot")})
    fig, (top, side) = plt.subplots(1, 2, figsize=(11, 5))
    for ax, (i, j), title in ((top, (0, 1), "top view (X, Y of G)"), (side, (1, 2), "side view (Y, Z of G; Z against gravity)")):
        for leg in legs:
            chain = ["base_link", f"{leg}_mount_link", f"{leg}_coxa_link", f"{leg}_femur_link", f"{leg}_tibia_link", f"{leg}_foot"]
            pts = np.array([pose[prefix + c][1] for c in chain if prefix + c in pose])
            ax.plot(pts[:, i], pts[:, j], "-o", color="0.35", markersize=2, linewidth=1.5)
        for m in last["markers"]:
            c = m["color"]
            if m["type"] == LINE_STRIP:
                p = np.array(m["points"])
                ax.plot(p[:, i], p[:, j], color=c, linewidth=2, label="support polygon")
            elif m["type"] == SPHERE:
                ax.plot(m["position"][i], m["position"][j], "o", color=c, markersize=8,
                        label="projected COG" if c[2] < 0.5 else "ideal COG (centroid)")
            elif m["type"] == ARROW and len(m["points"]) == 2:
                a, b = np.array(m["points"])
                ax.annotate("", xy=(b[i], b[j]), xytext=(a[i], a[j]), arrowprops={"arrowstyle": "->", "color": c})
            elif m["type"] == TEXT and ax is top:
                ax.set_title(f"{title}\n{m['text']}")
        if ax is side:
            ax.set_title(title)
        ax.set_aspect("equal")
        ax.grid(True, linewidth=0.3)
        ax.set_xlabel("m")
    top.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3, fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)
    print(f"plot_markers: {sys.argv[2]}")


if __name__ == "__main__":
    main()
