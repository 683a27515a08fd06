#!/usr/bin/python3
"""The gait study's tables (scripts/run_gait_study.sh) as Markdown on stdout.

Usage: gait_study_report.py DIR
  DIR/max_slope/max_slope.csv, DIR/grid/summary_ci.csv, DIR/sideways/summary_ci.csv and the
  sideways runs' *_feet.csv (heading drift and distance, mean and 95% CI over seeds here).
"""
import csv
import glob
import math
import os
import re
import statistics
import sys

# Student's t, two-sided 95%, by degrees of freedom.
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228}


def ci(xs):
    m = statistics.fmean(xs)
    if len(xs) < 2:
        return m, m, m
    h = T95.get(len(xs) - 1, 2.0) * statistics.stdev(xs) / math.sqrt(len(xs))
    return m, m - h, m + h


def split(label):
    """'fuzzy ripple' -> ('ripple', 'fuzzy'); 'fuzzy' -> ('tripod', 'fuzzy')."""
    parts = label.split(" ")
    if parts[-1] in ("ripple", "wave"):
        return parts[-1], " ".join(parts[:-1])
    return "tripod", label


def fmt(m, lo, hi, scale=1.0, digits=1):
    return f"{m * scale:.{digits}f} [{lo * scale:.{digits}f}, {hi * scale:.{digits}f}]"


def max_slope(d):
    rows = list(csv.DictReader(open(os.path.join(d, "max_slope", "max_slope.csv"))))
    out = ["| gait | controller | uphill (deg) | across the slope (deg) |", "|---|---|---|---|"]
    table = {}
    for r in rows:
        g, c = split(r["controller"])
        table.setdefault((g, c), {})[float(r["direction_deg"])] = fmt(
            float(r["max_slope_deg"]), float(r["ci_low_deg"]), float(r["ci_high_deg"]))
    for (g, c), v in table.items():
        out.append(f"| {g} | {c} | {v.get(0.0, 'n/a')} | {v.get(90.0, 'n/a')} |")
    return out


def summary(d, name, slope_filter=None):
    rows = list(csv.DictReader(open(os.path.join(d, name, "summary_ci.csv"))))
    out = ["| slope | gait | controller | true min margin (mm) | COM outside the feet down (share of time) | min margin (mm) | "
           "overturned | distance (m/min) |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        g, c = split(r["controller"])
        f = lambda k, s=1.0, n=1: fmt(float(r[k]), float(r[k + "_ci_low"]), float(r[k + "_ci_high"]), s, n)  # noqa: E731
        out.append(f"| {float(r['slope_deg']):g} | {g} | {c} | {f('true_min_margin_m', 1e3)} | "
                   f"{f('true_unstable_fraction', 1, 3)} | {f('min_margin_m', 1e3)} | "
                   f"{f('overturned', 1, 2)} | {f('distance_per_min_m', 1, 3)} |")
    return out


def sideways(d):
    """Heading drift (deg) and left distance (m) per seed, from the simulator's body pose."""
    groups = {}
    for path in sorted(glob.glob(os.path.join(d, "sideways", "*_feet.csv"))):
        m = re.match(r"slope([\d.]+)_dir[\d.]+_(.+)_seed(\d+)_feet\.csv", os.path.basename(path))
        rows = list(csv.DictReader(open(path)))
        first, last = rows[0], rows[-1]
        yaw0 = math.radians(float(first["body_yaw_deg"]))
        dx = float(last["body_x"]) - float(first["body_x"])
        dy = float(last["body_y"]) - float(first["body_y"])
        # Left of the start heading: the heading is {0}'s Y axis at yaw0 in the world.
        left = -(dx * math.cos(yaw0) + dy * math.sin(yaw0))
        drift = float(last["body_yaw_deg"]) - float(first["body_yaw_deg"])
        label = m.group(2).replace("_", " ")
        groups.setdefault((float(m.group(1)), label), []).append((drift, left))
    out = ["| slope | gait | controller | heading drift (deg) | moved left (m) |", "|---|---|---|---|---|"]
    for (slope, label), v in groups.items():
        g, c = split(label)
        out.append(f"| {slope:g} | {g} | {c} | {fmt(*ci([x[0] for x in v]))} | {fmt(*ci([x[1] for x in v]), 1, 3)} |")
    return out


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 64
    d = argv[1]
    lines = ["# Gaits on slopes", "", "Mean and 95% CI over 5 seeds; `scripts/run_gait_study.sh`. True margins are the "
             "simulator's: its centre of mass against the feet actually in contact; the min margin is the "
             "controller's estimate.", "",
             "## Steepest slope climbed", ""] + max_slope(d)
    lines += ["", "## Uphill at 18 and 26 deg", ""] + summary(d, "grid")
    lines += ["", "## A sideways metre (0.03 m/s, 36 s)", ""] + sideways(d) + [""] + summary(d, "sideways")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
