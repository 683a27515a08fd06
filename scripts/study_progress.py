"""Runs hexapod_experiment for a study of several parts with one progress line per run.

Each line gives the run's place in the whole study, the time so far and an estimate of the time
left (from the mean wall time per run so far), then hexapod_experiment's own line about the run.
Its full stderr goes to the part's study.log.
"""
import os
import re
import subprocess
import sys
import time

import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
RUN_LINE = re.compile(r"^\[(\d+)/(\d+) [^\]]*\] (.*)$")


def load_protocol(path=None):
    with open(path or os.path.join(ROOT, "config", "study_protocol.yaml")) as f:
        return yaml.safe_load(f)


def set_args(part, task):
    """hexapod_experiment options of a protocol set (test_set or tuning_set) and the task."""
    seeds = part["seeds"]
    return ["--world", "randomised", "--first-seed", str(seeds["first"]), "--seeds", str(seeds["count"]),
            "--slopes", ",".join("%g" % s for s in part["slopes_deg"]),
            "--slope-directions", ",".join("%g" % h for h in part["headings_deg"]),
            "--task", "%g" % task["distance_m"], "--duration", "%g" % task["time_limit_s"],
            "--csv-every", "0", "--no-plots", "--no-render"]


def runs_of(part, controllers):
    return len(part["slopes_deg"]) * len(part["headings_deg"]) * part["seeds"]["count"] * controllers


class Progress:
    def __init__(self, total, out=sys.stderr):
        self.total, self.done, self.out, self.t0 = total, 0, out, time.monotonic()

    def line(self, label, text):
        self.done += 1
        el = time.monotonic() - self.t0
        left = el * (self.total - self.done) / self.done
        print(f"[{self.done}/{self.total} {el:.0f} s, about {left:.0f} s left] {label}: {text}", file=self.out, flush=True)


def run_experiment(exe, out_dir, args, progress, label, jobs=2):
    """One hexapod_experiment into out_dir (replaced); exits with its log's tail if it fails."""
    os.makedirs(out_dir, exist_ok=True)
    log_path = os.path.join(out_dir, "study.log")
    with open(log_path, "w") as log:
        p = subprocess.Popen([exe, "--jobs", str(jobs), "--out", out_dir] + args, stderr=subprocess.PIPE,
                             stdout=subprocess.DEVNULL, text=True)
        for text in p.stderr:
            log.write(text)
            m = RUN_LINE.match(text.rstrip("\n"))
            if m and progress is not None:
                progress.line(label, m.group(3))
        rc = p.wait()
    if rc != 0:
        tail = open(log_path).read().splitlines()[-20:]
        sys.exit(f"study: hexapod_experiment failed ({rc}) in {out_dir}:\n" + "\n".join(tail))
    return os.path.join(out_dir, "runs.csv")
