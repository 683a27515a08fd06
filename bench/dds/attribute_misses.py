#!/usr/bin/env python3
"""Attributes the services' timing events to the machine's stalls (docs/stalls.md).

Inputs: the stall probe's JSON lines (hexapod_stall_probe --out) and the services' event logs
(--event-log). Every event has a span [from_ns, to_ns] in which a stall would have to fall to cause
it, and a delay it needs: a deadline miss needs its gap beyond one period (D - P), an overrun its
work beyond the period (W - P), a late wake-up its lateness. A probe stall seen as a wake-up late
over [planned, actual] may have begun up to one probe period before `planned`, so it is taken at
its longest, [planned - probe period, actual], and --slack-us longer: after a stall the CPU first
runs what queued behind it (the probe before the services). An event is

  explained    when the stalls on the CPUs its service may run on cover, inside its span, at least
               the delay it needs;
  touched      when some stall overlaps its span, but covers less than that;
  no_gap       an offered deadline miss the writer's own log contradicts: it wrote the topic with
               no gap longer than the deadline across the span (no "write_gap" event);
  unexplained  when none of these.

Misses coinciding with a stall are the explained and the touched ones.

Also printed: how many events would be touched by chance, were they placed at random in the
window: the fraction of time within reach of a stall, summed over the events.

Usage: attribute_misses.py --probe probe.jsonl [--after S] [--tail S] [--json OUT] LOG [LOG ...]
Exit status 0, or 1 when an event is unexplained and --require-explained is given.
"""
import argparse
import json
import sys

# write_gap: the writer's own record of a gap over its deadline between two writes, which the
# middleware's report may miss or mistime.
DELAY_EVENTS = ("requested_deadline_missed", "offered_deadline_missed", "write_gap", "overrun", "late_wake", "command_lost")


def read_lines(path):
    out = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError as e:
                sys.exit(f"{path}:{n}: not JSON ({e})")
    return out


def union(spans):
    merged = []
    for a, b in sorted(spans):
        if merged and a <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    return merged


def covered(merged, a, b):
    return sum(max(0, min(y, b) - max(x, a)) for x, y in merged)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--probe", required=True, help="hexapod_stall_probe --out file")
    ap.add_argument("--after", type=float, default=4.0, help="s after the last service started: start-up excluded")
    ap.add_argument("--tail", type=float, default=1.0, help="s before the first service's loop ended: shutdown excluded")
    ap.add_argument("--slack-us", type=float, default=250.0, help="us a stall is taken to last past the probe's wake-up")
    ap.add_argument("--json", help="write the classification here")
    ap.add_argument("--require-explained", action="store_true", help="exit 1 when an event is unexplained")
    ap.add_argument("logs", nargs="+", help="services' --event-log files")
    a = ap.parse_args()

    probe = read_lines(a.probe)
    head = next((r for r in probe if r.get("event") == "start"), None)
    tail = next((r for r in probe if r.get("event") == "end"), None)
    if head is None or tail is None:
        sys.exit(f"{a.probe}: no start or end line: did the probe finish?")
    p_ns = head["period_us"] * 1000
    stalls = {}
    for r in probe:
        if r.get("event") == "stall":
            stalls.setdefault(r["cpu"], []).append((r["from_ns"] - p_ns, r["to_ns"] + int(a.slack_us * 1000)))
    cpu_lines = [r for r in probe if r.get("event") == "cpu"]

    services = []
    for path in a.logs:
        rows = read_lines(path)
        start = next((r for r in rows if r.get("event") == "start"), None)
        # The loop's end ("stop"), before the teardown; a log cut short has neither.
        end = next((r for r in rows if r.get("event") == "stop"), None) or next((r for r in rows if r.get("event") == "end"), None)
        if start is None or end is None:
            sys.exit(f"{path}: no start or end line: did the service stop cleanly?")
        services.append((path, start, end, [r for r in rows if r.get("event") in DELAY_EVENTS],
                         [r for r in rows if r.get("event") == "write_gap"], [r for r in rows if r.get("event") == "input_gap"],
                         [r for r in rows if r.get("event") == "offered_deadline_early"]))
    w0 = max(max(s[1]["t_ns"] for s in services), head["t_ns"]) + int(a.after * 1e9)
    w1 = min(min(s[2]["t_ns"] for s in services), tail["t_ns"]) - int(a.tail * 1e9)
    if w1 <= w0:
        sys.exit(f"the window is empty: the probe and the services overlap for less than --after + --tail")
    window_s = (w1 - w0) / 1e9

    result = {"window_s": window_s, "probe": {"period_us": head["period_us"], "threshold_us": head["threshold_us"],
                                              "sched": head["sched"], "cpus": cpu_lines}, "services": []}
    totals = {"events": 0, "explained": 0, "touched": 0, "no_gap": 0, "unexplained": 0, "chance_touched": 0.0}
    for path, start, end, events, write_gaps, input_gaps, early in services:
        cpus = start["cpus"]
        merged = union([s for c in cpus for s in stalls.get(c, [])])
        period_ns = int(start["period_ms"] * 1e6)
        inside = lambda r: w0 <= r["to_ns"] <= w1
        svc = {"log": path, "service": start["service"], "sched": start["sched"], "cpus": cpus, "events": [],
               "write_gaps": sum(map(inside, write_gaps)), "input_gaps": sum(map(inside, input_gaps)),
               "offered_early_reports": sum(r.get("count", 1) for r in early if inside(r))}
        for e in events:
            if e["to_ns"] < w0 or e["to_ns"] > w1:
                continue
            span = e["to_ns"] - e["from_ns"]
            need = span if e["event"] == "late_wake" else max(0, span - period_ns)
            if e["event"] == "command_lost":
                need = 0
            got = covered(merged, e["from_ns"], e["to_ns"])
            touched = any(x < e["to_ns"] and y > e["from_ns"] for x, y in merged)
            verdict = "explained" if touched and got >= need else "touched" if touched else "unexplained"
            if verdict == "unexplained" and e["event"] == "offered_deadline_missed" and not any(
                    g["topic"] == e["topic"] and g["from_ns"] < e["to_ns"] and g["to_ns"] > e["from_ns"] for g in write_gaps):
                verdict = "no_gap"
            # By chance: a span of this length placed at random overlaps a stall with the probability of
            # its end falling within [x, y + span] of one.
            reach = union([(x, y + span) for x, y in merged])
            chance = covered(reach, w0, w1) / (w1 - w0)
            n = e.get("count", 1)
            totals["events"] += n
            totals[verdict] += n
            totals["chance_touched"] += n * chance
            svc["events"].append({"event": e["event"], "topic": e["topic"], "t_s": (e["to_ns"] - w0) / 1e9,
                                  "from_ns": e["from_ns"], "to_ns": e["to_ns"],
                                  "span_ms": span / 1e6, "needs_ms": need / 1e6, "stalled_ms": got / 1e6,
                                  "count": n, "verdict": verdict})
        result["services"].append(svc)
    result["totals"] = totals

    print(f"window {window_s:.1f} s; probe every {head['period_us']} us at {head['sched']}, stall = wake-up over "
          f"{head['threshold_us']} us late")
    for c in cpu_lines:
        print(f"  cpu {c['cpu']}: {c['wakes']} wake-ups, {c['stalls']} stalls, late over 1 ms {c['over_1ms']}, over 2 ms "
              f"{c['over_2ms']}, over 4 ms {c['over_4ms']}, max {c['max_late_us']:.0f} us")
    for svc in result["services"]:
        kinds = {}
        for e in svc["events"]:
            k = kinds.setdefault(e["event"], {"explained": 0, "touched": 0, "no_gap": 0, "unexplained": 0})
            k[e["verdict"]] += e["count"]
        print(f"{svc['service']} ({svc['sched']}, CPUs {svc['cpus']}; write gaps {svc['write_gaps']}, input gaps "
              f"{svc['input_gaps']}, offered misses reported early {svc['offered_early_reports']}): " +
              ("; ".join(f"{k} {sum(v.values())} (explained {v['explained']}, touched {v['touched']}, no gap {v['no_gap']}, "
                         f"unexplained {v['unexplained']})" for k, v in sorted(kinds.items())) or "no events"))
        for e in svc["events"]:
            if e["verdict"] == "unexplained":
                print(f"  {e['verdict']}: {e['event']} {e['topic']} at {e['t_s']:.3f} s, span {e['span_ms']:.2f} ms, needs "
                      f"{e['needs_ms']:.2f} ms of stall, stalls cover {e['stalled_ms']:.2f} ms")
    print(f"events {totals['events']}: coinciding with a stall {totals['explained'] + totals['touched']} (explained "
          f"{totals['explained']}, touched {totals['touched']}); offered misses with no write gap {totals['no_gap']}; "
          f"unexplained {totals['unexplained']}; expected to coincide by chance, were they at random times: "
          f"{totals['chance_touched']:.2f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=1)
    return 1 if a.require_explained and totals["unexplained"] > 0 else 0


if __name__ == "__main__":
    sys.exit(main())
