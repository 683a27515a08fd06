#!/usr/bin/python3
"""Report of a hexapod_experiment study (in-process runs over seeds): DIR/report.md and plots.

Usage: study_report.py DIR

Reads DIR/experiment.json, DIR/runs.csv and DIR/summary_ci.csv (grid) or DIR/max_slope.csv
(--max-slope). Every claim is decided from 95% confidence intervals over seeds: a difference
whose interval contains zero is "no difference", never "reproduced". Needs python3-matplotlib.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402

# Two-sided 95% Student t quantiles, df 1..30 (as src/experiment/stats.cpp).
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
       2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def t95(df):
    return math.nan if df < 1 else (T95[df - 1] if df <= len(T95) else 1.96)


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def finite(xs):
    return [x for x in xs if math.isfinite(x)]


def mean_ci(xs):
    xs = finite(xs)
    n = len(xs)
    if n == 0:
        return math.nan, math.nan, math.nan
    m = sum(xs) / n
    if n == 1:
        return m, m, m
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    h = t95(n - 1) * sd / math.sqrt(n)
    return m, m - h, m + h


def diff_ci(a, b):
    """Mean of b - a with a Welch 95% interval (df: Welch-Satterthwaite, floored)."""
    a, b = finite(a), finite(b)
    if len(a) < 2 or len(b) < 2:
        return math.nan, math.nan, math.nan
    ma, mb = sum(a) / len(a), sum(b) / len(b)
    va = sum((x - ma) ** 2 for x in a) / (len(a) - 1) / len(a)
    vb = sum((x - mb) ** 2 for x in b) / (len(b) - 1) / len(b)
    se = math.sqrt(va + vb)
    d = mb - ma
    if se == 0.0:
        return d, d, d
    df = (va + vb) ** 2 / ((va ** 2 / (len(a) - 1) if va else 0.0) + (vb ** 2 / (len(b) - 1) if vb else 0.0))
    h = t95(max(1, int(df))) * se
    return d, d - h, d + h


def verdict(lo, hi, want_positive=True):
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return "undecided (fewer than 2 seeds)"
    if lo > 0.0:
        return "reproduced" if want_positive else "not reproduced"
    if hi < 0.0:
        return "not reproduced" if want_positive else "reproduced"
    return "no difference"


def mm(v):
    return "n/a" if not math.isfinite(v) else f"{1e3 * v:.1f}"


def read_runs(out):
    with open(os.path.join(out, "runs.csv"), newline="") as f:
        return list(csv.DictReader(f))


def group(runs, slope, controller, direction=0.0):
    return [r for r in runs if number(r["slope_deg"]) == slope and r["controller"] == controller
            and number(r["direction_deg"]) == direction and not r.get("error")]


def values(rows, key):
    return [number(r[key]) for r in rows]


def count(rows, key):
    return sum(1 for r in rows if r.get(key) == "1")


def grid_claims(runs):
    """The paper's four claims (Sect. 4), each decided from intervals over seeds."""
    out = []
    g = lambda s, c: group(runs, s, c)  # noqa: E731
    for slope, a, b, title in [(0.0, "none", "fuzzy", "0 deg: fuzzy and no control about equal (Fig. 22a)"),
                               (18.0, "none", "fuzzy", "18 deg: fuzzy margin above no control (Fig. 22b)"),
                               (22.0, "linear-small", "fuzzy", "22 deg: fuzzy margin above small-gain linear PD (Fig. 25)")]:
        ra, rb = g(slope, a), g(slope, b)
        if not ra or not rb:
            continue
        d, lo, hi = diff_ci(values(ra, "min_margin_m"), values(rb, "min_margin_m"))
        dt, lot, hit = diff_ci(values(ra, "true_min_margin_m"), values(rb, "true_min_margin_m"))
        if slope == 0.0:  # the claim is equality: an equivalence test, the bound stated
            bound = 0.1 * abs(mean_ci(values(ra, "min_margin_m"))[0])
            if not (math.isfinite(lo) and math.isfinite(hi)):
                v = "undecided (fewer than 2 seeds)"
            elif -bound < lo and hi < bound:
                v = f"reproduced (equal within +-{mm(bound)} mm, 10 % of no control's)"
            else:
                v = f"not reproduced (differ by more than +-{mm(bound)} mm)"
        else:
            v = verdict(lo, hi)
        out.append((title, v, f"min margin {b} - {a}: {mm(d)} mm [{mm(lo)}, {mm(hi)}]; true min margin: "
                              f"{mm(dt)} mm [{mm(lot)}, {mm(hit)}]; n = {len(ra)}, {len(rb)}"))
    for slope, ctrl, title in [(22.0, "linear-large", "22 deg: large-gain linear PD overturns (Fig. 26)"),
                               (26.0, "none", "26 deg: no control overturns (Fig. 24)")]:
        r = g(slope, ctrl)
        if r:
            k, c = count(r, "overturned"), (count(r, "climbed") if "climbed" in r[0] else None)
            if 2 * k > len(r):
                v = "reproduced"
            elif k:
                v = "partly (some seeds)"
            elif c == 0:
                v = "partly: fails to climb in every seed, without overturning"
            elif c is None:
                v = "not reproduced (did not overturn)"
            else:
                v = "not reproduced"
            m, lo, hi = mean_ci(values(r, "distance_per_min_m"))
            out.append((title, v, f"overturned in {k} of {len(r)} seeds, climbed in {'n/a' if c is None else c}; max IMU X angle "
                                  f"{max(values(r, 'max_imu_x_deg')):.0f} deg; progress {m:.2f} m/min [{lo:.2f}, {hi:.2f}]; "
                                  f"true unstable fraction {mean_ci(values(r, 'true_unstable_fraction'))[0]:.2f}"))
    r = g(26.0, "fuzzy")
    if r:
        k = count(r, "overturned")
        m, lo, hi = mean_ci(values(r, "true_min_margin_m"))
        ok = k == 0 and math.isfinite(lo) and lo > 0.0
        out.append(("26 deg: fuzzy climbs with the margin positive (Figs. 22c, 23)", "reproduced" if ok else "not reproduced",
                    f"overturned in {k} of {len(r)} seeds; true min margin {mm(m)} mm [{mm(lo)}, {mm(hi)}]"))
    return out


def grid_report(out, meta, runs):
    with open(os.path.join(out, "summary_ci.csv"), newline="") as f:
        ci = list(csv.DictReader(f))
    lines = ["# Incline study: stability over seeds", "", f"Command: `{meta['command']}`", "",
             f"{meta['runs']} in-process runs (include/hexapod/experiment/inproc.hpp) in {meta['wall_s']:.0f} s wall; "
             f"{meta['seeds']} seeds, {meta['duration_s']:g} s simulated each, period {meta['period_ms']:g} ms, "
             f"posture law {meta['posture_law']}, compensation {meta['compensation_mode']}, stance height "
             f"{meta['stance_height_m']:.3f} m. Intervals: 95%, Student t over seeds.", "",
             "| slope | dir | controller | overturned | climbed | min margin (mm) | true min margin (mm) | "
             "true unstable fraction | max IMU X (deg) | distance (m/min) | step-2 wait (s) |",
             "|---:|---:|---|---:|---:|---|---|---|---:|---|---|"]
    for r in ci:
        n = int(r["seeds"])

        def c(key, scale=1.0, f="{:.1f}"):
            m, lo, hi = (number(r[key]), number(r[key + "_ci_low"]), number(r[key + "_ci_high"]))
            if not math.isfinite(m):
                return "n/a"
            return (f + " [" + f + ", " + f + "]").format(scale * m, scale * lo, scale * hi)
        lines.append(f"| {r['slope_deg']} | {r['direction_deg']} | {r['controller']} | "
                     f"{round(number(r['overturned']) * n)}/{n} | {round(number(r['climbed']) * n)}/{n} | "
                     f"{c('min_margin_m', 1e3)} | {c('true_min_margin_m', 1e3)} | {c('true_unstable_fraction', 1, '{:.2f}')} | "
                     f"{number(r['max_imu_x_deg']):.1f} | {c('distance_per_min_m', 1, '{:.2f}')} | {c('step2_wait_s')} |")
    lines += ["", "## Against the paper", "", "| paper's result | here | numbers |", "|---|---|---|"]
    for claim, v, detail in grid_claims(runs):
        lines.append(f"| {claim} | {v} | {detail} |")
    lines += gain_sweep_lines(runs)
    fig = plot_margins(out, runs)
    if fig:
        lines += ["", f"![margins against time]({os.path.basename(fig)})", "",
                  "Seed 1 of each slope: the controller's margin S_m (solid) and the true margin (dotted: the "
                  "simulator's centre of mass against the feet in contact), no control and fuzzy PD (cf. Fig. 22).", ""]
    path = plot_grid(out, ci)
    if path:
        lines += ["", f"![true minimum margin]({os.path.basename(path)})", ""]
    return lines


def gain_scale(label):
    """The multiple of the paper's small set (K_p,y = 0.3) of a linear:KPX/KPY/KDX/KDY label."""
    if label == "linear-small":
        return 1.0
    if not label.startswith("linear:"):
        return None
    return number(label.split(":")[1].split("/")[1]) / 0.3


def gain_sweep_lines(runs):
    """Where large linear gains go unstable: per slope, by gain multiple."""
    scaled = sorted({(gain_scale(r["controller"]), r["controller"]) for r in runs if gain_scale(r["controller"])})
    if len(scaled) < 3:
        return []
    lines = ["", "## Gain sweep: where large linear gains go unstable", "",
             "Linear PD with the paper's small set scaled (x1 = K_p 0.2/0.3, K_d 0.05/0.05). Unstable: overturned, "
             "or not climbed (sliding back), or the true margin lost.", "",
             "| slope | gain multiple | overturned | climbed | true unstable fraction | distance (m/min) |",
             "|---:|---:|---:|---:|---|---|"]
    for slope in sorted({number(r["slope_deg"]) for r in runs}):
        for scale, label in scaled:
            r = group(runs, slope, label)
            if not r:
                continue
            u = mean_ci(values(r, "true_unstable_fraction"))
            d = mean_ci(values(r, "distance_per_min_m"))
            lines.append(f"| {slope:g} | {scale:g} | {count(r, 'overturned')}/{len(r)} | {count(r, 'climbed')}/{len(r)} | "
                         f"{u[0]:.2f} [{u[1]:.2f}, {u[2]:.2f}] | {d[0]:.2f} [{d[1]:.2f}, {d[2]:.2f}] |")
    return lines


def plot_margins(out, runs):
    slopes = sorted({number(r["slope_deg"]) for r in runs})
    panels = []
    for slope in slopes:
        files = {c: os.path.join(out, f"slope{slope:g}_dir0_{c}_seed1.csv") for c in ("none", "fuzzy")}
        if all(os.path.exists(f) for f in files.values()):
            panels.append((slope, files))
    if not panels:
        return None
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.6 * len(panels)), sharex=True, squeeze=False)
    for ax, (slope, files) in zip(axes[:, 0], panels):
        for ctrl, colour in (("none", "tab:red"), ("fuzzy", "tab:blue")):
            with open(files[ctrl], newline="") as f:
                rows = list(csv.DictReader(f))
            t = [number(r["time_s"]) for r in rows]
            ax.plot(t, [1e3 * number(r["stability_margin_m"]) for r in rows], color=colour, lw=1.0, label=f"{ctrl} S_m")
            ax.plot(t, [max(-100.0, 1e3 * number(r["true_margin_m"])) for r in rows], color=colour, lw=0.8, ls=":",
                    label=f"{ctrl} true")
        ax.axhline(0.0, color="black", lw=0.6)
        ax.set_ylim(-100, 120)
        ax.set_ylabel("margin (mm)")
        ax.set_title(f"slope {slope:g} deg")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower left", ncol=4)
    axes[-1, 0].set_xlabel("simulated time (s)")
    fig.tight_layout()
    path = os.path.join(out, "fig22_margins.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_grid(out, ci):
    ctrls = sorted({r["controller"] for r in ci})
    fig, ax = plt.subplots(figsize=(9, 4))
    for k, ctrl in enumerate(ctrls):
        rows = [r for r in ci if r["controller"] == ctrl and number(r["direction_deg"]) == 0.0]
        xs = [number(r["slope_deg"]) + 0.3 * (k - len(ctrls) / 2) for r in rows]
        ys = [1e3 * number(r["true_min_margin_m"]) for r in rows]
        lo = [1e3 * (number(r["true_min_margin_m"]) - number(r["true_min_margin_m_ci_low"])) for r in rows]
        hi = [1e3 * (number(r["true_min_margin_m_ci_high"]) - number(r["true_min_margin_m"])) for r in rows]
        ax.errorbar(xs, ys, yerr=[lo, hi], fmt="o", capsize=3, label=ctrl)
    ax.axhline(0.0, color="black", lw=0.6)
    ax.set_xlabel("slope (deg, uphill)")
    ax.set_ylabel("true minimum margin (mm), 95% CI")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "true_margin_ci.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def max_slope_report(out, meta, runs):
    with open(os.path.join(out, "max_slope.csv"), newline="") as f:
        ms = list(csv.DictReader(f))
    lines = ["# Steepest slope climbed, per controller and direction", "", f"Command: `{meta['command']}`", "",
             f"{meta['runs']} in-process runs in {meta['wall_s']:.0f} s wall; {meta['seeds']} seeds; bisection to the "
             f"resolution; climbed = not overturned, gait never held on a fault, at least {meta['min_cycles']} cycles in "
             f"{meta['duration_s']:g} s, and the body advanced at least {meta.get('min_progress', 0.5):g} of the gait's own "
             f"advance (1.5 step lengths a cycle). Posture law {meta['posture_law']}, compensation {meta['compensation_mode']}, "
             f"stance height {meta['stance_height_m']:.3f} m.", "",
             "| controller | direction (deg) | max slope (deg) | 95% CI | seeds |", "|---|---:|---:|---|---:|"]
    for r in ms:
        lines.append(f"| {r['controller']} | {r['direction_deg']} | {number(r['max_slope_deg']):.1f} | "
                     f"[{number(r['ci_low_deg']):.1f}, {number(r['ci_high_deg']):.1f}] | {r['seeds']} |")
    # Per seed results from the runs: the largest climbed slope of each chain.
    per = {}
    for r in runs:
        key = (r["controller"], number(r["direction_deg"]), r["seed"])
        if r["climbed"] == "1":
            per[key] = max(per.get(key, 0.0), number(r["slope_deg"]))
        else:
            per.setdefault(key, 0.0)
    res = meta.get("resolution_deg", 0.5)
    lines += ["", "## What happens above the limit", "",
              "Every bisection run that did not climb, by how it failed: an overturn, or a hold (the step 2 guard "
              "timed out: the legs could not bring the COG within epsilon, and the robot stood still), or too little "
              "progress.", "", "| controller | runs not climbed | overturned | held | too little progress |",
              "|---|---:|---:|---:|---:|"]
    for c in sorted({r["controller"] for r in runs}):
        failed = [r for r in runs if r["controller"] == c and r["climbed"] != "1" and not r.get("error")]
        ov = count(failed, "overturned")
        held = sum(1 for r in failed if r["overturned"] != "1" and r["held"] == "1")
        lines.append(f"| {c} | {len(failed)} | {ov} | {held} | {len(failed) - ov - held} |")
    lines += ["", "## Against the paper's goal", "",
              f"Differences within the bisection's resolution ({res:g} deg) count as no difference.", "",
              "| comparison | direction | difference (deg) | verdict |", "|---|---:|---|---|"]
    dirs = sorted({k[1] for k in per})
    ctrls = sorted({k[0] for k in per})
    linear = [c for c in ctrls if c.startswith("linear")]
    for d in dirs:
        def seeds(c):
            return [v for (cc, dd, _), v in sorted(per.items()) if cc == c and dd == d]
        if "fuzzy" in ctrls and "none" in ctrls:
            m, lo, hi = diff_ci(seeds("none"), seeds("fuzzy"))
            v = "met (>= 4 deg steeper)" if lo >= 4.0 else ("steeper, by less than 4 deg" if lo > res else "no difference")
            lines.append(f"| fuzzy - none | {d:g} | {m:.1f} [{lo:.1f}, {hi:.1f}] | {v} |")
        if "fuzzy" in ctrls and linear:
            best = max(linear, key=lambda c: sum(seeds(c)) / max(1, len(seeds(c))))
            m, lo, hi = diff_ci(seeds(best), seeds("fuzzy"))
            v = "fuzzy steeper" if lo > res else ("fuzzy less steep" if hi < -res else "no difference (within the resolution)")
            lines.append(f"| fuzzy - best linear ({best}) | {d:g} | {m:.1f} [{lo:.1f}, {hi:.1f}] | {v} |")
    fig, ax = plt.subplots(figsize=(9, 4))
    for k, c in enumerate(ctrls):
        rows = [r for r in ms if r["controller"] == c]
        xs = [number(r["direction_deg"]) + 3 * (k - len(ctrls) / 2) for r in rows]
        ys = [number(r["max_slope_deg"]) for r in rows]
        err = [[y - number(r["ci_low_deg"]) for y, r in zip(ys, rows)], [number(r["ci_high_deg"]) - y for y, r in zip(ys, rows)]]
        ax.errorbar(xs, ys, yerr=err, fmt="o", capsize=3, label=c)
    ax.set_xlabel("uphill direction from the heading (deg)")
    ax.set_ylabel("steepest slope climbed (deg), 95% CI")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "max_slope.png"), dpi=110)
    plt.close(fig)
    lines += ["", "![max slope](max_slope.png)", ""]
    return lines


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) == 2 else 64
    out = argv[1]
    try:
        with open(os.path.join(out, "experiment.json")) as f:
            meta = json.load(f)
        runs = read_runs(out)
    except OSError as e:
        print(f"study_report.py: {e} (run hexapod_experiment first)", file=sys.stderr)
        return 2
    lines = max_slope_report(out, meta, runs) if meta.get("mode") == "max_slope" else grid_report(out, meta, runs)
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(os.path.join(out, "report.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
