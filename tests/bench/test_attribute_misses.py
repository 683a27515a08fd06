#!/usr/bin/env python3
"""bench/dds/attribute_misses.py on made-up logs whose verdicts are known (docs/stalls.md)."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "bench", "dds", "attribute_misses.py")
S = 1_000_000_000  # ns
MS = 1_000_000


def write(path, rows):
    with open(path, "w") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")


class Attribution(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="hexapod_attr_")
        # One 4 ms stall of CPU 0 at 10 s; the probe wakes every 1 ms.
        write(self.path("probe.jsonl"), [
            {"event": "start", "t_ns": 0, "period_us": 1000, "threshold_us": 500, "cpus": [0, 1], "sched": "SCHED_FIFO 90"},
            {"event": "stall", "cpu": 0, "from_ns": 10 * S, "to_ns": 10 * S + 4 * MS},
            {"event": "cpu", "cpu": 0, "wakes": 30000, "max_late_us": 4000, "over_500us": 1, "over_1ms": 1, "over_2ms": 1,
             "over_4ms": 0, "stalls": 1, "dropped": 0},
            {"event": "cpu", "cpu": 1, "wakes": 30000, "max_late_us": 10, "over_500us": 0, "over_1ms": 0, "over_2ms": 0,
             "over_4ms": 0, "stalls": 0, "dropped": 0},
            {"event": "end", "t_ns": 30 * S}])

        def miss(to, kind="requested_deadline_missed", span=6 * MS, topic="rt/hexapod/joint_states"):
            return {"event": kind, "topic": topic, "from_ns": to - span, "to_ns": to, "count": 1}
        write(self.path("gateway.events"), [
            {"event": "start", "service": "gateway", "pid": 1, "t_ns": S // 2, "period_ms": 2, "cpus": [0, 1], "sched": "SCHED_FIFO 50"},
            miss(1 * S),                                  # start-up: outside the window
            miss(10 * S + 5 * MS),                        # the stall covers 5.25 ms of it, 4 needed: explained
            miss(10 * S + 10 * MS),                       # overlaps the stall's last 0.25 ms: touched
            miss(20 * S),                                 # nothing near: unexplained
            miss(25 * S, "offered_deadline_missed", 4 * MS, "rt/hexapod/imu"),  # no write gap: no_gap
            miss(26 * S, "offered_deadline_missed", 4 * MS, "rt/hexapod/imu"),  # a write gap: unexplained
            {"event": "write_gap", "topic": "rt/hexapod/imu", "from_ns": 26 * S - 5 * MS, "to_ns": 26 * S + MS, "count": 1},
            {"event": "end", "t_ns": 29 * S}])
        write(self.path("control.events"), [
            {"event": "start", "service": "control", "pid": 2, "t_ns": S // 2, "period_ms": 2, "cpus": [1], "sched": "SCHED_FIFO 49"},
            miss(10 * S + 5 * MS),                        # pinned to CPU 1: CPU 0's stall does not explain it
            {"event": "end", "t_ns": 29 * S}])

    def path(self, name):
        return os.path.join(self.dir, name)

    def run_script(self, *extra):
        return subprocess.run([sys.executable, SCRIPT, "--probe", self.path("probe.jsonl"), "--json", self.path("out.json"),
                               *extra, self.path("gateway.events"), self.path("control.events")],
                              capture_output=True, text=True)

    def test_verdicts(self):
        r = self.run_script("--slack-us", "250")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("out.json")) as f:
            out = json.load(f)
        gw = [(e["event"], e["verdict"]) for e in out["services"][0]["events"]]
        self.assertEqual(gw, [("requested_deadline_missed", "explained"), ("requested_deadline_missed", "touched"),
                              ("requested_deadline_missed", "unexplained"), ("offered_deadline_missed", "no_gap"),
                              ("offered_deadline_missed", "unexplained"), ("write_gap", "unexplained")])
        ctl = [e["verdict"] for e in out["services"][1]["events"]]
        self.assertEqual(ctl, ["unexplained"])
        t = out["totals"]
        self.assertEqual((t["events"], t["explained"], t["touched"], t["no_gap"], t["unexplained"]), (7, 1, 1, 1, 4))
        # By chance: about a 10 ms reach around one stall in a 24.5 s window, per event.
        self.assertGreater(t["chance_touched"], 0.0)
        self.assertLess(t["chance_touched"], 0.01)
        self.assertIn("unexplained 4", r.stdout)

    def test_require_explained_fails_on_an_unexplained_event(self):
        self.assertEqual(self.run_script("--require-explained").returncode, 1)

    def test_a_log_without_its_end_is_refused(self):
        with open(self.path("control.events")) as f:
            rows = [l for l in f if '"end"' not in l]
        with open(self.path("control.events"), "w") as f:
            f.writelines(rows)
        r = self.run_script()
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no start or end line", r.stderr)

    def test_a_corrupt_line_names_the_file_and_line(self):
        with open(self.path("gateway.events"), "a") as f:
            f.write("{not json\n")
        r = self.run_script()
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("gateway.events:10: not JSON", r.stderr)  # after its 9 lines


if __name__ == "__main__":
    unittest.main()
