#!/usr/bin/env python3
"""The stall benchmark's table (bench/dds/run_stall_bench.sh): per rate and configuration, the
misses and overruns in the steady-state window and how many coincide with a measured stall.
Writes DIR/stall.csv and prints markdown. Usage: stall_bench_report.py DIR"""
import csv
import glob
import json
import os
import sys


def cyclictest(path):
    """Per-CPU max latency and counts of wake-ups later than 0.5/1/2/4 ms, from --histogram output."""
    maxima, over = [], {500: 0, 1000: 0, 2000: 0, 4000: 0}
    for line in open(path):
        if line.startswith("# Max Latencies:"):
            maxima = [int(v) for v in line.split(":")[1].split()]
        if line.startswith("# Histogram Overflows:"):
            n = sum(int(v) for v in line.split(":")[1].split())
            for k in over:
                over[k] += n
        parts = line.split()
        if parts and parts[0].isdigit() and len(parts) > 1:
            us = int(parts[0])
            n = sum(int(v) for v in parts[1:])
            for k in over:
                if us > k:
                    over[k] += n
    return maxima, over


def main():
    d = sys.argv[1]
    cal_probe = os.path.join(d, "calibration-probe.jsonl")
    if os.path.exists(cal_probe):
        cpus = [json.loads(l) for l in open(cal_probe) if '"event":"cpu"' in l]
        print("Calibration, 20 s side by side, every CPU, 1 ms period:")
        print(f"- hexapod_stall_probe (SCHED_FIFO 90): max late " +
              ", ".join(f"cpu {c['cpu']} {c['max_late_us']:.0f} us" for c in cpus) +
              f"; later than 1 ms {sum(c['over_1ms'] for c in cpus)}, 2 ms {sum(c['over_2ms'] for c in cpus)}, "
              f"4 ms {sum(c['over_4ms'] for c in cpus)}")
        try:
            maxima, over = cyclictest(os.path.join(d, "calibration-cyclictest.txt"))
            print(f"- cyclictest (SCHED_FIFO 89): max late " + ", ".join(f"cpu {i} {m} us" for i, m in enumerate(maxima)) +
                  f"; later than 1 ms {over[1000]}, 2 ms {over[2000]}, 4 ms {over[4000]}")
        except (OSError, ValueError) as e:
            print(f"- cyclictest: no result ({e})")
        print()
    rows = []
    for path in sorted(glob.glob(os.path.join(d, "*-attribution.json")), key=lambda p: (int(os.path.basename(p).split("-")[0]), p)):
        tag = os.path.basename(path)[: -len("-attribution.json")]
        hz, config = tag.split("-", 1)
        a = json.load(open(path))
        gw = json.load(open(os.path.join(d, f"{tag}-gateway.json")))
        ctl = json.load(open(os.path.join(d, f"{tag}-control.json")))
        kinds = {}
        for svc in a["services"]:
            for e in svc["events"]:
                k = kinds.setdefault(e["event"], {"n": 0, "coinciding": 0})
                k["n"] += e["count"]
                k["coinciding"] += e["count"] if e["verdict"] in ("explained", "touched") else 0
        t = a["totals"]
        stalls = sum(c["stalls"] for c in a["probe"]["cpus"])
        over4 = sum(c["over_4ms"] for c in a["probe"]["cpus"])
        early = sum(s.get("offered_early_reports", 0) for s in a["services"])
        rows.append({
            "rate_hz": hz, "config": config, "window_s": round(a["window_s"], 1), "ticks": ctl["window"]["ticks"],
            "stalls": stalls, "stalls_over_4ms": over4,
            "requested_missed": kinds.get("requested_deadline_missed", {}).get("n", 0),
            "offered_missed": kinds.get("offered_deadline_missed", {}).get("n", 0),
            "overruns": kinds.get("overrun", {}).get("n", 0), "late_wakes": kinds.get("late_wake", {}).get("n", 0),
            "write_gaps": kinds.get("write_gap", {}).get("n", 0),
            "commands_lost": gw["window"]["commands_lost"], "events": t["events"],
            "coinciding": t["explained"] + t["touched"], "explained": t["explained"], "unexplained": t["unexplained"] + t["no_gap"],
            "chance": round(t["chance_touched"], 2), "offered_early_reports": early})
    if not rows:
        sys.exit(f"stall_bench_report: no runs in {d}")
    with open(os.path.join(d, "stall.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("| rate | config | window s | ticks | probe stalls (over 4 ms) | requested / offered misses | overruns / late wakes | "
          "write gaps | commands lost | events | coinciding with a stall (fully explained) | by chance | unexplained | "
          "early reports filtered |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['rate_hz']} Hz | {r['config']} | {r['window_s']} | {r['ticks']} | {r['stalls']} ({r['stalls_over_4ms']}) | "
              f"{r['requested_missed']} / {r['offered_missed']} | {r['overruns']} / {r['late_wakes']} | {r['write_gaps']} | "
              f"{r['commands_lost']} | {r['events']} | {r['coinciding']} ({r['explained']}) | {r['chance']} | "
              f"**{r['unexplained']}** | {r['offered_early_reports']} |")
    print(f"\nwrote {os.path.join(d, 'stall.csv')}")


if __name__ == "__main__":
    main()
