#!/usr/bin/python3
"""Tune the linear PD and the fuzzy rule base on the protocol's tuning set, with equal budgets.

Usage: tune_controllers.py OUT_DIR [--build build] [--jobs 2]

The tuning set of config/study_protocol.yaml (slopes 20 and 24 deg, heading 0, worlds 101-120,
randomised): never the test set. Each controller family gets the same 12 candidates' worth of
evaluations (40 runs each):
  linear PD   the paper's small gains with K_p scaled by 1, 4, 16, 32 and K_d by 0.5, 1, 2
  fuzzy PD    config/fuzzy_pd.fll with its K_p output levels scaled by 0.25, 0.5, 1, 2 and its
              K_d levels by 0.5, 1, 2 (the rule base's shape kept)
The score of a candidate is the share of tuning runs climbed, then the mean speed. Writes
OUT_DIR/tuning.csv (every candidate's score), OUT_DIR/tuned.json (the choice) and
OUT_DIR/fuzzy_pd_tuned.fll, and keeps every run in OUT_DIR/<candidate>/runs.csv.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
SMALL = (0.2, 0.3, 0.05, 0.05)  # K_p,x, K_p,y, K_d,x, K_d,y (Eqs. 13-14), hexapod_msgs' LINEAR_PD_SMALL
KP_LINEAR, KP_FUZZY, KD = (1, 4, 16, 32), (0.25, 0.5, 1, 2), (0.5, 1, 2)
TUNING = ["--world", "randomised", "--first-seed", "101", "--seeds", "20", "--slopes", "20,24",
          "--slope-directions", "0", "--duration", "16", "--csv-every", "0", "--no-plots", "--no-render"]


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


def run(exe, out, args, jobs):
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "study.log"), "w") as log:
        r = subprocess.run([exe, "--jobs", str(jobs), "--out", out] + TUNING + args, stderr=log, stdout=subprocess.DEVNULL)
    if r.returncode != 0:
        sys.exit(f"tune_controllers: hexapod_experiment failed in {out} (see its study.log)")
    with open(os.path.join(out, "runs.csv"), newline="") as f:
        return list(csv.DictReader(f))


def score(rows):
    climbed = sum(float(r["climbed"]) for r in rows) / len(rows)
    speeds = [float(r["distance_per_min_m"]) for r in rows if r["distance_per_min_m"] not in ("", "nan")]
    return climbed, sum(speeds) / len(speeds) if speeds else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    exe = os.path.join(a.build, "src", "apps", "hexapod_experiment")
    if not os.access(exe, os.X_OK):
        sys.exit(f"tune_controllers: {exe} not found: build first (scripts/build.sh)")
    os.makedirs(a.out, exist_ok=True)
    table = []
    linear = {f"linear:{SMALL[0]*p:g}/{SMALL[1]*p:g}/{SMALL[2]*d:g}/{SMALL[3]*d:g}": (p, d) for p in KP_LINEAR for d in KD}
    rows = run(exe, os.path.join(a.out, "linear"), ["--controllers", ",".join(linear)], a.jobs)
    for label, (p, d) in linear.items():
        c, s = score([r for r in rows if r["controller"] == label])
        table.append({"family": "linear", "candidate": label, "kp_scale": p, "kd_scale": d, "climbed": c, "speed": s})
        print(f"linear kp x{p:g} kd x{d:g}: climbed {c:.3f}, {s:.3f} m/min", file=sys.stderr)
    base = open(os.path.join(ROOT, "config", "fuzzy_pd.fll")).read()
    for p in KP_FUZZY:
        for d in KD:
            name = f"fuzzy_kp{p:g}_kd{d:g}"
            fll = os.path.join(a.out, name + ".fll")
            with open(fll, "w") as f:
                f.write(scaled_fll(base, p, d))
            c, s = score(run(exe, os.path.join(a.out, name), ["--controllers", "fuzzy", "--fuzzy", fll], a.jobs))
            table.append({"family": "fuzzy", "candidate": name, "kp_scale": p, "kd_scale": d, "climbed": c, "speed": s})
            print(f"fuzzy kp x{p:g} kd x{d:g}: climbed {c:.3f}, {s:.3f} m/min", file=sys.stderr)
    with open(os.path.join(a.out, "tuning.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    best = {}
    for fam in ("linear", "fuzzy"):
        cands = [t for t in table if t["family"] == fam]
        best[fam] = max(cands, key=lambda t: (t["climbed"], t["speed"]))
    with open(os.path.join(a.out, "fuzzy_pd_tuned.fll"), "w") as f:
        f.write(scaled_fll(base, best["fuzzy"]["kp_scale"], best["fuzzy"]["kd_scale"]))
    with open(os.path.join(a.out, "tuned.json"), "w") as f:
        json.dump({"linear": best["linear"], "fuzzy": best["fuzzy"], "evaluations_each": 12 * 40}, f, indent=2)
    print(json.dumps(best, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
