#!/usr/bin/python3
"""Tune the linear PD and the fuzzy rule base on the protocol's tuning set, with equal budgets.

Usage: tune_controllers.py OUT_DIR [--build build] [--jobs 2]

The tuning set and the task of config/study_protocol.yaml (slopes 20 and 24 deg, heading 0,
worlds 101-120, randomised): never the test set. Each controller family gets the same 6
candidates' worth of evaluations (40 runs each), around the choice of the first tuning
(docs/experiments/tuning in git history: linear K_p x4, fuzzy K_p x0.5, both K_d x0.5), by the
same factors for both:
  linear PD   the paper's small gains with K_p scaled by 2, 4, 8 and K_d by 0.25, 0.5
  fuzzy PD    config/fuzzy_pd.fll with its K_p output levels scaled by 0.25, 0.5, 1 and its K_d
              levels by 0.25, 0.5 (the rule base's shape kept)
The score of a candidate is the share of tuning runs that did the task, then the shorter mean time
to finish it. Writes OUT_DIR/tuning.csv (every candidate's score), OUT_DIR/tuned.json (the choice)
and OUT_DIR/fuzzy_pd_tuned.fll, keeps every run in OUT_DIR/<candidate>/runs.csv, and writes
OUT_DIR/tuning.md from those runs (--report-only: only that).
"""
import argparse
import csv
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_progress  # noqa: E402

ROOT = study_progress.ROOT
SMALL = (0.2, 0.3, 0.05, 0.05)  # K_p,x, K_p,y, K_d,x, K_d,y (Eqs. 13-14), hexapod_msgs' LINEAR_PD_SMALL
KP_LINEAR, KP_FUZZY, KD = (2, 4, 8), (0.25, 0.5, 1), (0.25, 0.5)
CANDIDATES = len(KP_LINEAR) * len(KD)  # per family; the same for the fuzzy one


def scaled_fll(text, kp, kd):
    """The rule base with the output variables' numbers (range and terms) scaled."""
    out, scale = [], None
    for line in text.splitlines():
        m = re.match(r"^(Input|Output)Variable:\s*(\S+)", line)
        if m:
            scale = (kp if m.group(2).startswith("K_p") else kd) if m.group(1) == "Output" else None
        elif scale is not None and re.match(r"^\s+(range|term):", line):
            head, nums = (line.split("range:")[0] + "range:", line.split("range:")[1]) if "range:" in line else \
                re.match(r"^(\s+term:\s*\S+\s+\S+)(.*)$", line).groups()
            line = head + re.sub(r"-?\d+\.?\d*", lambda n: "%.4f" % (float(n.group(0)) * scale), nums)
        out.append(line)
    return "\n".join(out) + "\n"


def planned_runs(proto):
    return 2 * CANDIDATES * study_progress.runs_of(proto["tuning_set"], 1)


def score(rows):
    done = [r for r in rows if r["climbed"] == "1"]
    times = [float(r["task_time_s"]) for r in done]
    return len(done) / len(rows), sum(times) / len(times) if times else math.nan


def tune(exe, out, proto, progress, jobs=2):
    args = study_progress.set_args(proto["tuning_set"], proto["task"])
    def run(name, extra):
        path = study_progress.run_experiment(exe, os.path.join(out, name), args + extra, progress, "tuning " + name, jobs)
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    os.makedirs(out, exist_ok=True)
    table = []
    linear = {f"linear:{SMALL[0]*p:g}/{SMALL[1]*p:g}/{SMALL[2]*d:g}/{SMALL[3]*d:g}": (p, d) for p in KP_LINEAR for d in KD}
    rows = run("linear", ["--controllers", ",".join(linear)])
    for label, (p, d) in linear.items():
        c, t = score([r for r in rows if r["controller"] == label])
        table.append({"family": "linear", "candidate": label, "kp_scale": p, "kd_scale": d, "task_done": c, "time_s": t})
    base = open(os.path.join(ROOT, "config", "fuzzy_pd.fll")).read()
    for p in KP_FUZZY:
        for d in KD:
            name = f"fuzzy_kp{p:g}_kd{d:g}"
            fll = os.path.join(out, name + ".fll")
            with open(fll, "w") as f:
                f.write(scaled_fll(base, p, d))
            c, t = score(run(name, ["--controllers", "fuzzy", "--fuzzy", fll]))
            table.append({"family": "fuzzy", "candidate": name, "kp_scale": p, "kd_scale": d, "task_done": c, "time_s": t})
    with open(os.path.join(out, "tuning.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    best = {}
    for fam in ("linear", "fuzzy"):
        cands = [t for t in table if t["family"] == fam]
        best[fam] = max(cands, key=lambda t: (t["task_done"], -t["time_s"] if math.isfinite(t["time_s"]) else -math.inf))
    with open(os.path.join(out, "fuzzy_pd_tuned.fll"), "w") as f:
        f.write(scaled_fll(base, best["fuzzy"]["kp_scale"], best["fuzzy"]["kd_scale"]))
    with open(os.path.join(out, "tuned.json"), "w") as f:
        json.dump({"linear": best["linear"], "fuzzy": best["fuzzy"],
                   "evaluations_each": CANDIDATES * study_progress.runs_of(proto["tuning_set"], 1)}, f, indent=2)
    report(out)
    return best


def report(out):
    """OUT_DIR/tuning.md from the candidates' runs (OUT_DIR/<candidate>/runs.csv) and tuned.json."""
    chosen = json.load(open(os.path.join(out, "tuned.json")))
    lines = ["# Tuning on the tuning set", "",
             "Generated by `scripts/tune_controllers.py` from the runs kept beside it. Each candidate: 40 runs (slopes "
             "20 and 24 deg, heading 0, worlds 101-120); score: the share of runs that did the task, then the shorter "
             "mean time to finish it.", "",
             "| family | candidate | K_p scale | K_d scale | task done | mean time to finish (s) | chosen |",
             "|---|---|---:|---:|---:|---:|---|"]
    linear_rows = list(csv.DictReader(open(os.path.join(out, "linear", "runs.csv"), newline="")))
    for fam, kps in (("linear", KP_LINEAR), ("fuzzy", KP_FUZZY)):
        for p in kps:
            for d in KD:
                if fam == "linear":
                    name = f"linear:{SMALL[0]*p:g}/{SMALL[1]*p:g}/{SMALL[2]*d:g}/{SMALL[3]*d:g}"
                    rows = [r for r in linear_rows if r["controller"] == name]
                else:
                    name = f"fuzzy_kp{p:g}_kd{d:g}"
                    rows = list(csv.DictReader(open(os.path.join(out, name, "runs.csv"), newline="")))
                c, t = score(rows)
                mark = "yes" if chosen[fam]["candidate"] == name else ""
                lines.append(f"| {fam} | `{name}` | {p:g} | {d:g} | {round(c * len(rows))}/{len(rows)} | {t:.2f} | {mark} |")
    lines.append("")
    with open(os.path.join(out, "tuning.md"), "w") as f:
        f.write("\n".join(lines))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--report-only", action="store_true", help="rewrite OUT_DIR/tuning.md from the runs already there")
    a = ap.parse_args()
    if a.report_only:
        print(report(a.out))
        return 0
    exe = os.path.join(a.build, "src", "apps", "hexapod_experiment")
    if not os.access(exe, os.X_OK):
        sys.exit(f"tune_controllers: {exe} not found: build first (scripts/build.sh)")
    proto = study_progress.load_protocol()
    best = tune(exe, a.out, proto, study_progress.Progress(planned_runs(proto)), a.jobs)
    print(json.dumps(best, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
