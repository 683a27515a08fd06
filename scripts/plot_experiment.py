#!/usr/bin/python3
"""Plots and report of a hexapod_experiment output directory (paper Figs. 22, 24, 25, 26).

Usage: plot_experiment.py DIR
       plot_experiment.py --demo DIR   (scripts/demo.sh: DIR/monitor.csv, monitor.jsonl, robot.png)

Reads DIR/summary.csv, DIR/experiment.json and the per-run CSVs hexapod_experiment wrote, and
writes DIR/fig22_margin_vs_time.png, DIR/fig25_fuzzy_vs_linear.png, DIR/fig24_26_imu_x.png and
DIR/report.md. Needs Debian's python3-matplotlib (run it with /usr/bin/python3).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_report  # noqa: E402  (claims decided from intervals over seeds; in-process studies)

COLOURS = {"none": "tab:red", "linear-small": "tab:orange", "linear-large": "tab:purple", "fuzzy": "tab:blue"}
LABELS = {"none": "no control", "linear-small": "linear PD, small gains", "linear-large": "linear PD, large gains",
          "fuzzy": "fuzzy PD"}
PHASE_STEP_3 = 3


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_run(path):
    """Columns of a per-run CSV as lists of floats."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    return {key: [number(r[key]) for r in rows] for key in rows[0]}


def fmt_mm(v):
    return "n/a" if not math.isfinite(v) else f"{1e3 * v:.1f}"


class Experiment:
    def __init__(self, out):
        self.out = out
        with open(os.path.join(out, "experiment.json")) as f:
            self.meta = json.load(f)
        with open(os.path.join(out, "summary.csv"), newline="") as f:
            self.summary = {(float(r["slope_deg"]), r["controller"]): r for r in csv.DictReader(f)}
        self.runs = {}
        for run in self.meta["runs"]:
            key = (float(run["slope_deg"]), run["controller"])
            run["data"] = None
            if run["status"] == "ok":
                run["data"] = read_run(os.path.join(out, run["csv"]))
            self.runs[key] = run
        self.slopes = sorted({k[0] for k in self.runs})

    def data(self, slope, controller):
        run = self.runs.get((slope, controller))
        return None if run is None else run["data"]

    def row(self, slope, controller):
        return self.summary.get((slope, controller))

    def overturned(self, slope, controller):
        r = self.row(slope, controller)
        return r is not None and r["overturned"] == "1"

    def min_margin(self, slope, controller):
        r = self.row(slope, controller)
        return math.nan if r is None else number(r["min_margin_m"])

    def mean_margin(self, slope, controller):
        r = self.row(slope, controller)
        return math.nan if r is None else number(r["mean_margin_m"])


def margin_axes(ax, exp, slope, controllers):
    for ctrl in controllers:
        d = exp.data(slope, ctrl)
        if d is None:
            continue
        t = d["time_s"]
        ax.plot(t, [1e3 * m for m in d["stability_margin_m"]], color=COLOURS[ctrl], lw=1.0, label=LABELS[ctrl])
        run = exp.runs[(slope, ctrl)]
        if run.get("overturned") and run.get("overturn_time_s") is not None:
            ax.axvline(run["overturn_time_s"], color=COLOURS[ctrl], ls="--", lw=1.0)
            ax.text(run["overturn_time_s"], ax.get_ylim()[1], " overturned", color=COLOURS[ctrl], va="top", fontsize=8)
    ax.axhline(0.0, color="black", lw=0.6)
    ax.set_ylabel("stability margin S_m (mm)")
    ax.set_title(f"slope {slope:g} deg")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")


def plot_fig22(exp):
    """Margin against time per slope, with and without control (Fig. 22)."""
    slopes = [s for s in exp.slopes if exp.data(s, "none") is not None or exp.data(s, "fuzzy") is not None]
    if not slopes:
        return None
    fig, axes = plt.subplots(len(slopes), 1, figsize=(9, 2.8 * len(slopes)), sharex=True, squeeze=False)
    for ax, slope in zip(axes[:, 0], slopes):
        margin_axes(ax, exp, slope, ["none", "fuzzy"])
    axes[-1, 0].set_xlabel("simulated time (s)")
    fig.suptitle("Stability margin without control and with the fuzzy PD controller (cf. paper Fig. 22)")
    fig.tight_layout()
    path = os.path.join(exp.out, "fig22_margin_vs_time.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fig25_slope(exp):
    """22 deg if it was run with both controllers, else the steepest slope that was."""
    both = [s for s in exp.slopes if exp.data(s, "fuzzy") is not None and exp.data(s, "linear-small") is not None]
    if not both:
        return None
    return 22.0 if 22.0 in both else max(both)


def plot_fig25(exp):
    """Fuzzy against the small-gain linear PD (Fig. 25)."""
    slope = fig25_slope(exp)
    if slope is None:
        return None
    fig, ax = plt.subplots(figsize=(9, 3.4))
    margin_axes(ax, exp, slope, ["linear-small", "fuzzy"])
    ax.set_xlabel("simulated time (s)")
    ax.set_title(f"Fuzzy PD against linear PD (small gains) at {slope:g} deg (cf. paper Fig. 25)")
    fig.tight_layout()
    path = os.path.join(exp.out, "fig25_fuzzy_vs_linear.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_imu(exp):
    """IMU X angle (gamma, rotation about X_0) of the overturning runs (Figs. 24 and 26)."""
    keys = [k for k, r in sorted(exp.runs.items()) if r.get("overturned")]
    title = "IMU X angle of the runs that overturned (cf. paper Figs. 24 and 26)"
    if not keys:  # nothing overturned: show the runs the paper says overturn, for comparison
        keys = [k for k in [(26.0, "none"), (22.0, "linear-large")] if exp.data(*k) is not None]
        title = "IMU X angle (no run overturned; the paper's overturning cases shown)"
    if not keys:
        return None
    fig, ax = plt.subplots(figsize=(9, 3.6))
    for slope, ctrl in keys:
        d = exp.data(slope, ctrl)
        if d is None:
            continue
        ax.plot(d["time_s"], d["imu_x_deg"], lw=1.0, label=f"{slope:g} deg, {LABELS[ctrl]}",
                color=COLOURS[ctrl], ls="-" if slope >= 26 else "--")
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("IMU X angle (deg)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(exp.out, "fig24_26_imu_x.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def claims(exp):
    """The paper's results decided as study_report.py decides them: from intervals over seeds.
    A grid of one seed gives no interval, so differences are undecided there."""
    return study_report.grid_claims(list(exp.summary.values()))


def write_report(exp, figures):
    m = exp.meta
    lines = ["# Incline experiments: stability margin with and without posture control", ""]
    lines += [f"Command: `{m['command']}`", "",
              f"{len(m['runs'])} runs, {m['sim_s_total']:.1f} s simulated in {m['wall_s']:.1f} s wall time "
              f"({m['sim_s_total'] / max(m['wall_s'], 1e-9):.1f}x real time, {m['jobs']} run(s) at a time), "
              f"control period {m['period_ms']:g} ms, {m['duration_s']:g} s simulated per run, IMU noise seed {m['seed']}. "
              "Every run is real `hexapod_gateway --backend sim --lockstep` and `hexapod_control` processes over DDS; "
              "an overturned run stops "
              f"{m['after_overturn_s']:g} s (simulated) after the overturn latches.", ""]
    g = m["gait"]
    lines += ["Gait parameters (config/robot.yaml, chosen where the paper gives none): "
              f"stance height {g['stance_height_m']:.3f} m, stance radius {g['stance_radius_m']:.3f} m, "
              f"step length {g['step_length_m']:.3f} m, step height {g['step_height_m']:.3f} m, "
              f"gait period {g['period_s']:g} s, epsilon {1e3 * g['epsilon_m']:.1f} mm.", ""]
    lines += ["## Summary", "",
              f"min / mean margin: over {m['margin_window']}. Tilt: body z axis against the slope normal "
              "(ground truth), over the whole run. Distance: chest displacement along the initial heading at the end.", "",
              "| slope (deg) | controller | result | min margin (mm) | mean margin (mm) | max tilt (deg) | distance (m) | cycles | wall (s) |",
              "|---:|---|---|---:|---:|---:|---:|---:|---:|"]
    for key in sorted(exp.runs):
        run = exp.runs[key]
        r = exp.row(*key)
        if run["status"] != "ok" or r is None:
            lines.append(f"| {key[0]:g} | {key[1]} | **{run['status']}** | | | | | | {run['wall_s']:.1f} |")
            continue
        result = f"overturned at {run['overturn_time_s']:.1f} s ({run['overturn_cause']})" if run["overturned"] else "walked"
        lines.append(f"| {key[0]:g} | {key[1]} | {result} | {fmt_mm(number(r['min_margin_m']))} | "
                     f"{fmt_mm(number(r['mean_margin_m']))} | {number(r['max_tilt_deg']):.1f} | "
                     f"{number(r['distance_m']):.3f} | {r['cycles']} | {run['wall_s']:.1f} |")
    failed = [r for r in m["runs"] if r["status"] != "ok"]
    for r in failed:
        lines += ["", f"Run {r['slope_deg']:g} deg / {r['controller']} {r['status']}:", "", "```", r.get("error", ""), "```"]
    gaps = [r for r in m["runs"] if r["status"] == "ok" and (r["rows_missing_imu"] or r["rows_missing_truth"])]
    if gaps:
        lines += ["", "Recording gaps (best-effort topics; rows keep the stability sample): " + "; ".join(
            f"{r['slope_deg']:g}/{r['controller']}: {r['rows_missing_imu']} IMU, {r['rows_missing_truth']} truth of {r['rows']}"
            for r in gaps)]
    lines += ["", "## Against the paper", "", "| paper's result | here | numbers |", "|---|---|---|"]
    for claim, v, detail in claims(exp):
        lines.append(f"| {claim} | {v} | {detail} |")
    lines += ["", "The discussion of agreements and disagreements is in docs/experiments.md.", "", "## Figures", ""]
    captions = {"fig22": "Stability margin against time, no control and fuzzy PD, per slope (paper Fig. 22).",
                "fig25": "Fuzzy PD against linear PD with small gains (paper Fig. 25).",
                "fig24": "IMU X angle (rotation about X_0, gamma) of the overturning runs (paper Figs. 24 and 26)."}
    for key, path in figures:
        if path:
            lines += [f"![{key}]({os.path.basename(path)})", "", captions[key], ""]
    pictures = [(k, r["png"]) for k, r in sorted(exp.runs.items()) if r.get("png") and os.path.exists(os.path.join(exp.out, r["png"]))]
    if pictures:
        steep = max(k[0] for k, _ in pictures)
        shown = [(k, p) for k, p in pictures if k[0] == steep and k[1] in ("fuzzy", "none")] or pictures[-1:]
        for (slope, ctrl), png in shown:
            lines += [f"![{slope:g} deg {ctrl}]({png})", "",
                      f"The simulated robot at the end of the {slope:g} deg run with {LABELS[ctrl]} (MuJoCo, headless).", ""]
        lines += ["Pictures of every run: " + ", ".join(f"[{k[0]:g} deg {k[1]}]({p})" for k, p in pictures), ""]
    lines += ["Per-run recordings (time, margin, projected and ideal COG, e, theta_c, IMU angles, phase, feet in contact): "
              + ", ".join(f"[{r['csv']}]({r['csv']})" for r in m["runs"] if r["status"] == "ok"), ""]
    with open(os.path.join(exp.out, "report.md"), "w") as f:
        f.write("\n".join(lines))


def demo_report(out):
    """Short report of scripts/demo.sh: margin plot from the monitor's recording and the picture."""
    d = read_run(os.path.join(out, "monitor.csv"))
    t0 = d["stamp_s"][0]
    t = [s - t0 for s in d["stamp_s"]]
    walking = [k for k, ph in enumerate(d["phase"]) if 2 <= ph <= 4]
    # Window as in the experiments: walking phases after the first gait cycle (1.6 s, config/robot.yaml).
    start = t[walking[0]] + 1.6 if walking else math.inf
    window = [d["margin_m"][k] for k in walking if t[k] >= start]
    last = {}
    with open(os.path.join(out, "monitor.jsonl")) as f:
        for line in f:
            try:
                last = json.loads(line)
            except ValueError:
                pass
    fig, ax = plt.subplots(figsize=(9, 3.4))
    # -1.0 is what StabilityState carries when there is no margin (relaxed, no support polygon:
    # src/service/convert.cpp): no value, not -1000 mm, which squashed the plot.
    ax.plot(t, [math.nan if m == -1.0 else 1e3 * m for m in d["margin_m"]], color=COLOURS["fuzzy"], lw=1.0,
            label="fuzzy PD (real time)")
    ax.axhline(0.0, color="black", lw=0.6)
    if walking:
        ax.axvspan(t[walking[0]], t[walking[-1]], color="tab:green", alpha=0.07, label="walking")
    ax.set_xlabel("time since the first sample (s)")
    ax.set_ylabel("stability margin S_m (mm)")
    ax.set_title("hexapod_monitor --record: stability margin of the simulated robot walking uphill")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "margin.png"), dpi=110)
    plt.close(fig)
    g = last.get("gait", {})
    errors = last.get("diagnostics_errors", "")
    lines = ["# Demo: the simulated hexapod walking up an incline in real time", "",
             "hexapod_gateway --backend sim (real time), hexapod_control --controller fuzzy and hexapod_monitor "
             "--record, as separate processes over DDS (scripts/demo.sh).", "",
             f"- samples recorded: {len(t)} over {t[-1]:.1f} s; walking samples: {len(walking)}",
             f"- gait cycles completed: {g.get('cycles', 'n/a')}; last phase {g.get('phase', 'n/a')}",
             f"- stability margin over walking after the first cycle: min {fmt_mm(min(window) if window else math.nan)} mm, "
             f"mean {fmt_mm(sum(window) / len(window) if window else math.nan)} mm",
             f"- diagnostics errors at the end: {errors if errors else 'none'}", "",
             "![margin](margin.png)", ""]
    if os.path.exists(os.path.join(out, "robot.png")):
        lines += ["![robot](robot.png)", "", "The robot when the gateway stopped (MuJoCo, headless).", ""]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines))
    print(os.path.join(out, "report.md"))
    return 0


def main(argv):
    if len(argv) == 3 and argv[1] == "--demo":
        return demo_report(argv[2])
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) == 2 else 64
    out = argv[1]
    meta_path = os.path.join(out, "experiment.json")
    if os.path.isfile(meta_path):
        with open(meta_path) as f:
            if json.load(f).get("engine") == "inproc":
                return study_report.main(argv)
    for needed in ("summary.csv", "experiment.json"):
        if not os.path.isfile(os.path.join(out, needed)):
            print(f"plot_experiment.py: {os.path.join(out, needed)} not found (run hexapod_experiment first)", file=sys.stderr)
            return 2
    exp = Experiment(out)
    figures = [("fig22", plot_fig22(exp)), ("fig25", plot_fig25(exp)), ("fig24", plot_imu(exp))]
    write_report(exp, figures)
    for _, path in figures:
        if path:
            print(path)
    print(os.path.join(out, "report.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
