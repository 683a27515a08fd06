#!/usr/bin/env python3
"""hexapod_stall_probe as a user runs it: its output file, its counts, its refusals."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

PROBE = sys.argv.pop(1) if len(sys.argv) > 1 else "hexapod_stall_probe"


class StallProbe(unittest.TestCase):
    def test_writes_start_cpu_and_end_lines(self):
        out = tempfile.mktemp(prefix="hexapod_probe_", suffix=".jsonl")
        r = subprocess.run([PROBE, "--duration", "0.5", "--period-us", "1000", "--threshold-us", "200", "--out", out],
                           capture_output=True, text=True, timeout=20)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            rows = [json.loads(l) for l in f]
        self.assertEqual(rows[0]["event"], "start")
        self.assertEqual(rows[-1]["event"], "end")
        cpus = [x for x in rows if x["event"] == "cpu"]
        self.assertEqual(len(cpus), len(rows[0]["cpus"]))
        for c in cpus:
            self.assertGreater(c["wakes"], 300)   # 500 planned in 0.5 s; a stalled one is skipped, not queued
            self.assertLessEqual(c["wakes"], 501)
            stalls = [x for x in rows if x["event"] == "stall" and x["cpu"] == c["cpu"]]
            self.assertEqual(len(stalls), c["stalls"])
            for s in stalls:  # each a wake-up more than the threshold late, inside the run
                self.assertGreater(s["to_ns"] - s["from_ns"], 200_000)
                self.assertGreaterEqual(s["from_ns"], rows[0]["t_ns"])
                self.assertLessEqual(s["to_ns"], rows[-1]["t_ns"])
        os.remove(out)

    def test_sigterm_stops_it_with_its_file_written(self):
        out = tempfile.mktemp(prefix="hexapod_probe_", suffix=".jsonl")
        p = subprocess.Popen([PROBE, "--duration", "60", "--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        try:
            p.wait(timeout=0.5)
        except subprocess.TimeoutExpired:
            p.terminate()
        self.assertEqual(p.wait(timeout=5), 130)  # stopped early: 130, as every tool of the project
        with open(out) as f:
            self.assertEqual(json.loads(f.readlines()[-1])["event"], "end")
        os.remove(out)

    def test_bad_arguments_are_usage_errors(self):
        for args in (["--period-us", "10"], ["--cpus", "0,9999"], ["--threshold-us", "0"], []):
            r = subprocess.run([PROBE, "--duration", "0.1", *args] + ([] if not args else ["--out", "/tmp/x.jsonl"]),
                               capture_output=True, text=True, timeout=10)
            self.assertEqual(r.returncode, 64, (args, r.stderr))

    def test_without_the_privileges_it_says_what_to_give_or_runs_at_normal_scheduling(self):
        # As a user without CAP_SYS_NICE and CAP_IPC_LOCK: setpriv drops them from this root process.
        drop = ["/usr/bin/setpriv", "--inh-caps=-sys_nice,-ipc_lock", "--bounding-set=-sys_nice,-ipc_lock"]
        out = tempfile.mktemp(prefix="hexapod_probe_", suffix=".jsonl")
        r = subprocess.run(drop + [PROBE, "--duration", "0.2", "--out", out], capture_output=True, text=True, timeout=10)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("cannot lock memory: the locked-memory limit is", r.stderr)
        self.assertIn("CAP_IPC_LOCK", r.stderr)
        r = subprocess.run(drop + [PROBE, "--duration", "0.2", "--no-mlockall", "--out", out], capture_output=True, text=True, timeout=10)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("SCHED_FIFO 90 refused", r.stderr)
        r = subprocess.run(drop + [PROBE, "--duration", "0.2", "--allow-normal", "--out", out], capture_output=True, text=True, timeout=10)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            self.assertEqual(json.loads(f.readline())["sched"], "SCHED_OTHER (SCHED_FIFO 90 refused)")
        os.remove(out)

    def test_an_unwritable_file_is_a_configuration_error(self):
        r = subprocess.run([PROBE, "--duration", "0.1", "--out", "/nonexistent-dir/p.jsonl"], capture_output=True, text=True, timeout=10)
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot write /nonexistent-dir/p.jsonl", r.stderr)


if __name__ == "__main__":
    unittest.main()
