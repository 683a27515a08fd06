#!/usr/bin/env python3
"""Summarises hexapod_safe_stop_matrix's JSON lines (stdin or a file): per slope, the standing
noise floor and, over the moments of the gait cycle at which the control was killed, overturns,
cases whose true margin went negative, the lowest margin, and foot slip (median, max, cases over
5 mm). Prints a Markdown table. Lines with inf/-inf (older output) are read as null."""
import json
import statistics
import sys


def rows(stream):
    for line in stream:
        line = line.strip()
        if line.startswith("{"):
            yield json.loads(line.replace(": -inf", ": null").replace(": inf", ": null"))


def main():
    stream = open(sys.argv[1]) if len(sys.argv) > 1 else sys.stdin
    by_slope = {}
    for r in rows(stream):
        by_slope.setdefault(r["slope_deg"], []).append(r)
    print("| slope | noise floor: slip standing | cases (walked) | overturned | margin below 0 | lowest margin | "
          "slip median | slip max | slip over 5 mm |")
    print("|---|---|---|---|---|---|---|---|---|")
    for slope, rs in sorted(by_slope.items()):
        floor = [r for r in rs if r["phase"] < 0]
        cases = [r for r in rs if r["phase"] >= 0 and r["walked"]]
        margins = [r["min_margin_mm"] for r in cases if r["min_margin_mm"] is not None]
        below = sum(1 for r in cases if r["min_margin_mm"] is None or r["min_margin_mm"] < 0)
        slips = [r["slip_mm"] for r in cases if r["slip_mm"] is not None]
        print(f"| {slope:.0f} deg | {floor[0]['slip_mm'] if floor else '-'} mm | {len(cases)} of "
              f"{sum(1 for r in rs if r['phase'] >= 0)} | {sum(1 for r in cases if r['overturned'])} | {below} | "
              f"{min(margins) if margins else '-'} mm | {statistics.median(slips) if slips else '-'} mm | "
              f"{max(slips) if slips else '-'} mm | {sum(1 for s in slips if s > 5.0)} |")


if __name__ == "__main__":
    main()
