#!/usr/bin/python3
"""Every result table in the docs is the output of a script on committed data (issue 24 item 7):
each committed report regenerates, byte for byte, from the CSVs beside it, and the README's and
docs/experiments.md's embedded tables are those reports' (scripts/embed_reports.py)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPTS = os.path.join(ROOT, "scripts")
STUDY = os.path.join(ROOT, "docs", "experiments", "study")


def run(*args):
    return subprocess.run([sys.executable] + list(args), capture_output=True, text=True, timeout=600)


class Reports(unittest.TestCase):
    def regenerated(self, src, command):
        """command(dir) regenerates src's report in a copy of src; returns (committed, regenerated)."""
        with tempfile.TemporaryDirectory() as tmp:
            d = os.path.join(tmp, os.path.basename(src))
            shutil.copytree(src, d, ignore=shutil.ignore_patterns("*.png", "*.mcap"))
            os.remove(os.path.join(d, os.path.basename(command[1])))
            r = run(*[c.replace("{dir}", d) for c in command[0]])
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(src, command[1])) as a, open(os.path.join(d, command[1])) as b:
                return a.read(), b.read()

    def test_every_part_of_the_nominal_study_regenerates_from_its_runs(self):
        parts = sorted(p for p in os.listdir(STUDY) if os.path.isdir(os.path.join(STUDY, p)))
        self.assertGreaterEqual(len(parts), 7)
        for p in parts:
            with self.subTest(part=p):
                old, new = self.regenerated(os.path.join(STUDY, p), ([os.path.join(SCRIPTS, "study_report.py"), "{dir}"], "report.md"))
                self.assertEqual(old, new, f"docs/experiments/study/{p}/report.md is not what its data give")

    def test_the_gait_study_report_regenerates_from_its_runs(self):
        r = run(os.path.join(SCRIPTS, "gait_study_report.py"), os.path.join(ROOT, "docs", "experiments", "gaits"))
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(ROOT, "docs", "experiments", "gaits", "report.md")) as f:
            self.assertEqual(f.read(), r.stdout)

    def test_the_positional_grid_report_regenerates_from_its_runs(self):
        src = os.path.join(ROOT, "docs", "experiments", "positional")
        old, new = self.regenerated(src, ([os.path.join(SCRIPTS, "run_positional_grid.py"), "{dir}", "--report-only"], "positional.md"))
        self.assertEqual(old, new)


    def test_the_tuning_report_regenerates_from_its_runs(self):
        src = os.path.join(ROOT, "docs", "experiments", "tuning")
        old, new = self.regenerated(src, ([os.path.join(SCRIPTS, "tune_controllers.py"), "{dir}", "--report-only"], "tuning.md"))
        self.assertEqual(old, new)


class Embedded(unittest.TestCase):
    def test_the_docs_tables_are_the_reports(self):
        r = run(os.path.join(SCRIPTS, "embed_reports.py"), "--check", os.path.join(ROOT, "README.md"),
                os.path.join(ROOT, "docs", "experiments.md"), os.path.join(ROOT, "docs", "figures.md"))
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_a_changed_table_is_caught(self):
        with tempfile.TemporaryDirectory() as tmp:
            doc = os.path.join(tmp, "doc.md")
            with open(doc, "w") as f:
                f.write("x\n<!-- embed: docs/experiments/claims/claims.md#The README's table -->\n| made up |\n"
                        "<!-- end embed -->\n")
            self.assertEqual(run(os.path.join(SCRIPTS, "embed_reports.py"), "--check", doc).returncode, 1)
            self.assertEqual(run(os.path.join(SCRIPTS, "embed_reports.py"), doc).returncode, 0)
            self.assertEqual(run(os.path.join(SCRIPTS, "embed_reports.py"), "--check", doc).returncode, 0)
            self.assertNotIn("made up", open(doc).read())


if __name__ == "__main__":
    unittest.main()
