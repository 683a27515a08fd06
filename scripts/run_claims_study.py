#!/usr/bin/python3
"""The paper's claims on randomised worlds, the whole study in one command (config/study_protocol.yaml):

  1. the tuning set (slopes 20, 24 deg, heading 0, worlds 101-120): the linear PD's gains and the
     fuzzy rule base's output levels, 6 candidates x 40 runs each (scripts/tune_controllers.py),
     into --tuning-dir;
  2. the test set (slopes 18, 22, 26, 28 deg, headings 0, 45, 90, worlds 1-20): no control, the
     step 2 guard alone (guard), the paper's linear gains (linear-small) and rule base (fuzzy) as
     given, the tuned linear PD (linear-tuned) and the tuned rule base (fuzzy-tuned), in-process;
  3. scripts/claims_report.py: paired differences with the SESOI verdicts and P(climb) against
     slope, into OUT_DIR/claims.md (and the README's table for the committed study).
Every run does the protocol's task (walk 0.5 m along the heading within 30 s). One progress line
per run with the time left.

Usage: scripts/run_claims_study.py [OUT_DIR] [--build build] [--tuning-dir DIR] [--keep-tuning]
(default OUT_DIR docs/experiments/claims, tuning docs/experiments/tuning). Exit 0 when every run
completed, 1 when one failed, 2 when the build is missing.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_progress  # noqa: E402
import tune_controllers  # noqa: E402

ROOT = study_progress.ROOT
PAPER = ["none", "guard", "linear-small", "fuzzy"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("out", nargs="?", default=os.path.join(ROOT, "docs", "experiments", "claims"))
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--tuning-dir", default=os.path.join(ROOT, "docs", "experiments", "tuning"))
    ap.add_argument("--keep-tuning", action="store_true", help="use --tuning-dir's tuned.json instead of tuning again")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    exe = os.path.join(a.build, "src", "apps", "hexapod_experiment")
    if not os.access(exe, os.X_OK):
        print(f"run_claims_study: {exe} not found: build first (scripts/build.sh)", file=sys.stderr)
        return 2
    proto = study_progress.load_protocol()
    test = proto["test_set"]
    tune_again = not (a.keep_tuning and os.path.exists(os.path.join(a.tuning_dir, "tuned.json")))
    total = study_progress.runs_of(test, len(PAPER) + 2) + (tune_controllers.planned_runs(proto) if tune_again else 0)
    progress = study_progress.Progress(total)
    t0 = time.monotonic()
    if tune_again:
        tune_controllers.tune(exe, a.tuning_dir, proto, progress, a.jobs)
    with open(os.path.join(a.tuning_dir, "tuned.json")) as f:
        linear = json.load(f)["linear"]["candidate"]
    args = study_progress.set_args(test, proto["task"])
    parts = [("paper", ["--controllers", ",".join(PAPER)], {}),
             ("linear_tuned", ["--controllers", linear], {linear: "linear-tuned"}),
             ("fuzzy_tuned", ["--controllers", "fuzzy", "--fuzzy", os.path.join(a.tuning_dir, "fuzzy_pd_tuned.fll")],
              {"fuzzy": "fuzzy-tuned"})]
    rows, header = [], None
    for name, extra, rename in parts:
        path = study_progress.run_experiment(exe, os.path.join(a.out, name), args + extra, progress, "test " + name, a.jobs)
        with open(path, newline="") as f:
            r = csv.DictReader(f)
            header = header or r.fieldnames
            for row in r:
                row["controller"] = rename.get(row["controller"], row["controller"])
                rows.append(row)
    with open(os.path.join(a.out, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header)
        w.writeheader()
        w.writerows(rows)
    failed = sum(1 for r in rows if r.get("error"))
    report = [sys.executable, os.path.join(ROOT, "scripts", "claims_report.py"), a.out]
    if os.path.realpath(a.out) == os.path.realpath(os.path.join(ROOT, "docs", "experiments", "claims")):
        report += ["--readme", os.path.join(ROOT, "README.md")]  # the committed study writes the README's table
    subprocess.run(report, check=True, stdout=subprocess.DEVNULL)
    print(f"claims study: {len(rows)} test runs ({failed} failed), {os.path.join(a.out, 'claims.md')}, "
          f"{time.monotonic() - t0:.0f} s", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
