#!/usr/bin/env python3
"""Helpers of bench/dds/run_scale_bench.sh (standard library only).

  scale_bench.py stamp                 stdin lines to stdout, each prefixed with the wall time (s)
  scale_bench.py round DIR MODE N M PERIOD_MS
                                       one round's row from DIR into DIR/../rows.jsonl; exit 3 when the
                                       round shows saturation (or an endpoint that never matched)
  scale_bench.py table OUT             OUT/scale.csv, OUT/scale_detail.csv and a Markdown table
  scale_bench.py model OUT             per-participant costs of OUT's unsaturated rounds, and the
                                       model for 100 and 1,000 participants (docs/scale.md)

A round directory holds what the shell script left there: launch.txt ("t0 T", "robot I GW CTL T",
"monitor M NS PID T", "server PID", "launch_cut STARTED CAP_S"), the services' logs and summaries,
the monitors' stamped JSON lines, /proc samples cpu1.txt and cpu2.txt ("PID T TICKS RSS_KB"),
stat1.txt/stat2.txt (/proc/stat's cpu line), loadavg.txt and disc.pcap (the metatraffic of the
domain and the server's port, from t0 to the second sample).
"""
import csv
import datetime
import json
import math
import os
import re
import struct
import sys
import time

DISCOVERY_WINDOW_S = 10.0
LOG_TIME = re.compile(r"^\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3})\]")
ACTIVE = "gateway: joint commands waiting -> active"
# Saturation: a robot's loop p50 beyond this multiple of the lone robot's, or the bench's own
# processes using this share of all cores (the host's own figure includes whatever else runs).
P50_BOUND = 4.0
BUSY_BOUND = 90.0
CSV_COLUMNS = ["robots", "monitors", "discovery", "match_time_s", "loop_p50_us", "loop_p99_us",
               "cpu_pct_per_robot", "rss_mb_per_robot", "discovery_packets"]
DETAIL_COLUMNS = CSV_COLUMNS + [
    "discovery_bytes", "discovery_multicast_packets", "robots_matched", "monitors_matched",
    "robot_match_max_s", "monitor_match_max_s", "match_from_first_launch_s", "last_launch_s", "loop_p50_median_us",
    "p50_vs_lone", "cpu_pct_per_monitor", "rss_mb_per_monitor", "cpu_pct_server", "rss_mb_server",
    "cpu_pct_all_processes", "host_busy_pct", "loadavg_1m", "period_ms", "spdp_packets", "spdp_bytes", "sedp_packets",
    "sedp_bytes", "wlp_packets", "wlp_bytes", "other_packets", "other_bytes", "steady_packets_per_s",
    "steady_bytes_per_s", "saturated"]


def stamp():
    for line in sys.stdin:
        sys.stdout.write("%.3f %s" % (time.time(), line))
        sys.stdout.flush()


def log_time(line):  # spdlog's local time with ms -> epoch s
    m = LOG_TIME.match(line)
    if not m:
        return None
    return datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f").timestamp()


def read_launch(d):
    t0, robots, monitors, server, cut = None, [], [], None, None
    for line in open(os.path.join(d, "launch.txt")):
        f = line.split()
        if f[0] == "t0":
            t0 = float(f[1])
        elif f[0] == "robot":
            robots.append((int(f[1]), int(f[2]), int(f[3]), float(f[4])))
        elif f[0] == "monitor":
            monitors.append((int(f[1]), f[2], int(f[3]), float(f[4])))
        elif f[0] == "server":
            server = int(f[1])
        elif f[0] == "launch_cut":
            cut = (int(f[1]), float(f[2]))
    return t0, robots, monitors, server, cut


def read_proc(path):  # pid -> (t, ticks, rss_kb)
    out = {}
    if os.path.exists(path):
        for line in open(path):
            f = line.split()
            if len(f) == 4:
                out[int(f[0])] = (float(f[1]), int(f[2]), int(f[3]))
    return out


def cpu_rss(pids, p1, p2):
    """CPU in % of one core between the two samples and RSS (MiB) at the second, summed over pids."""
    cpu, rss = 0.0, 0.0
    for p in pids:
        if p not in p1 or p not in p2:
            return None, None
        (t1, c1, _), (t2, c2, r2) = p1[p], p2[p]
        cpu += 100.0 * (c2 - c1) / os.sysconf("SC_CLK_TCK") / (t2 - t1)
        rss += r2 / 1024.0
    return cpu, rss


def host_busy(d):
    def read(name):
        path = os.path.join(d, name)
        if not os.path.exists(path):
            return None
        v = [int(x) for x in open(path).read().split()[1:]]
        return sum(v), v[3] + v[4]  # total, idle + iowait
    a, b = read("stat1.txt"), read("stat2.txt")
    if a is None or b is None or b[0] == a[0]:
        return float("nan")
    return 100.0 * (1.0 - (b[1] - a[1]) / (b[0] - a[0]))


# RTPS submessages that name a writer, and where its entity id sits after the 4-byte header:
# DATA, DATA_FRAG after extra flags and readerId; HEARTBEAT, HEARTBEAT_FRAG, GAP, ACKNACK, NACK_FRAG
# after readerId.
WRITER_AT = {0x15: 8, 0x16: 8, 0x07: 4, 0x13: 4, 0x08: 4, 0x06: 4, 0x12: 4}
BUILTIN = {b"\x00\x01\x00": "spdp", b"\x00\x00\x03": "sedp", b"\x00\x00\x04": "sedp", b"\x00\x02\x00": "wlp"}


def rtps_kind(payload):
    """spdp, sedp, wlp or other: the builtin writer of the first submessage that names one."""
    if payload[:4] != b"RTPS":
        return "other"
    at = 20
    while at + 4 <= len(payload):
        sid, flags = payload[at], payload[at + 1]
        size = int.from_bytes(payload[at + 2:at + 4], "little" if flags & 1 else "big")
        if sid in WRITER_AT:
            w = payload[at + 4 + WRITER_AT[sid]:at + 8 + WRITER_AT[sid]]
            return BUILTIN.get(w[:3], "other") if len(w) == 4 else "other"
        if size == 0:
            break
        at += 4 + size
    return "other"


def pcap_counts(path, t_end, t_begin=0.0):
    """Per kind (all, multicast, spdp, sedp, wlp, other): packets and UDP payload bytes captured
    in [t_begin, t_end) (classic pcap from tcpdump -w)."""
    kinds = ("all", "multicast", "spdp", "sedp", "wlp", "other")
    c = {k: [0, 0] for k in kinds}
    if not os.path.exists(path):
        return None
    with open(path, "rb") as f:
        head = f.read(24)
        if len(head) < 24:
            return c
        magic = struct.unpack("<I", head[:4])[0]
        endian = "<" if magic in (0xA1B2C3D4, 0xA1B23C4D) else ">"
        nano = magic in (0xA1B23C4D, 0x4D3CB2A1)
        link = struct.unpack(endian + "I", head[20:24])[0]
        l2 = {1: 14, 113: 16, 276: 20}.get(link, 14)
        while True:
            rec = f.read(16)
            if len(rec) < 16:
                break
            sec, frac, incl, orig = struct.unpack(endian + "IIII", rec)
            data = f.read(incl)
            ts = sec + frac * (1e-9 if nano else 1e-6)
            if ts >= t_end or ts < t_begin or len(data) < l2 + 20:
                continue
            ihl = (data[l2] & 0x0F) * 4
            size = orig - l2 - ihl - 8
            for k in ("all", rtps_kind(data[l2 + ihl + 8:])) + (("multicast",) if 224 <= data[l2 + 16] <= 239 else ()):
                c[k][0] += 1
                c[k][1] += size
    return c


def monitor_match(path, n_robots):
    """Wall time of the first view with every topic of its robot matched and all N gateways' /diagnostics.

    A line is stamped when the stamper reads it, which on a busy host can be seconds late for the
    first lines; the monitor's elapsed_s is exact. So the monitor's start is the earliest
    (stamp - elapsed_s) of all lines, and a view's time that start plus its elapsed_s."""
    if not os.path.exists(path):
        return None
    views = []
    for line in open(path):
        ts, _, text = line.partition(" ")
        try:
            views.append((float(ts), json.loads(text)))
        except ValueError:
            continue
    if not views:
        return None
    start = min(ts - j["elapsed_s"] for ts, j in views)
    for _, j in views:
        t = j.get("topics", {})
        own = all(t.get(k, {}).get("matched", 0) >= 1 for k in ("joint_states", "imu", "joint_commands", "stability", "gait_state"))
        if own and t.get("diagnostics", {}).get("matched", 0) >= n_robots:
            return start + j["elapsed_s"]
    return None


def fmt(x, digits=1):
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else round(x, digits)


def analyse_round(d, mode, n, m):
    t0, robots, monitors, server, cut = read_launch(d)
    p1, p2 = read_proc(os.path.join(d, "cpu1.txt")), read_proc(os.path.join(d, "cpu2.txt"))
    robot_match, p50s, p99s, cpus, rsss = [], [], [], [], []
    for i, gw, ctl, launched in robots:
        active = None
        log = os.path.join(d, f"gw-{i}.log")
        if os.path.exists(log):
            for line in open(log):
                if ACTIVE in line:
                    active = log_time(line)
                    break
        robot_match.append(None if active is None else (active - launched, active - t0))
        try:
            g = json.load(open(os.path.join(d, f"gw-{i}.json")))
            if g.get("latency_count", 0) > 0:
                p50s.append(g["latency_p50_us"])
                p99s.append(g["latency_p99_us"])
        except (OSError, ValueError):
            pass
        c, r = cpu_rss([gw, ctl], p1, p2)
        if c is not None:
            cpus.append(c)
            rsss.append(r)
    mon_match, mon_cpu, mon_rss = [], [], []
    for k, _, pid, launched in monitors:
        t = monitor_match(os.path.join(d, f"mon-{k}.jsonl"), n)
        mon_match.append(None if t is None else (t - launched, t - t0))
        c, r = cpu_rss([pid], p1, p2)
        if c is not None:
            mon_cpu.append(c)
            mon_rss.append(r)
    srv_cpu, srv_rss = cpu_rss([server], p1, p2) if server else (None, None)
    all_cpu = sum(cpus) + sum(mon_cpu) + (srv_cpu or 0.0)
    traffic = pcap_counts(os.path.join(d, "disc.pcap"), t0 + DISCOVERY_WINDOW_S)
    packets, payload = traffic["all"] if traffic else (None, None)
    # After discovery: from t0+10 s to the second /proc sample, where the capture ends.
    t_steady = max(p[0] for p in p2.values()) if p2 else None
    steady = pcap_counts(os.path.join(d, "disc.pcap"), t_steady, t0 + DISCOVERY_WINDOW_S) if t_steady else None
    matched_r = sum(x is not None for x in robot_match)
    matched_m = sum(x is not None for x in mon_match)
    everything = matched_r == n and matched_m == m
    mean = lambda xs: sum(xs) / len(xs) if xs else None
    median = lambda xs: sorted(xs)[len(xs) // 2] if xs else None
    row = {
        "robots": n, "monitors": m, "discovery": mode,
        # Each process from its own launch; the round's figure is the slowest process's.
        "match_time_s": fmt(max(x[0] for x in robot_match + mon_match) if everything else None, 2),
        "match_from_first_launch_s": fmt(max(x[1] for x in robot_match + mon_match) if everything else None, 2),
        "loop_p50_us": fmt(max(p50s) if p50s else None, 0), "loop_p99_us": fmt(max(p99s) if p99s else None, 0),
        "cpu_pct_per_robot": fmt(mean(cpus), 2), "rss_mb_per_robot": fmt(mean(rsss), 1),
        "discovery_packets": packets if packets is not None else "",
        "discovery_bytes": payload if payload is not None else "",
        "discovery_multicast_packets": traffic["multicast"][0] if traffic else "",
        "robots_matched": matched_r, "monitors_matched": matched_m,
        "robot_match_max_s": fmt(max(x[0] for x in robot_match if x is not None) if matched_r else None, 2),
        "monitor_match_max_s": fmt(max(x[0] for x in mon_match if x is not None) if matched_m else None, 2),
        "last_launch_s": fmt(max(x[3] for x in robots + monitors) - t0, 2),
        "loop_p50_median_us": fmt(median(p50s), 0),
        "cpu_pct_per_monitor": fmt(mean(mon_cpu), 2), "rss_mb_per_monitor": fmt(mean(mon_rss), 1),
        "cpu_pct_server": fmt(srv_cpu, 2), "rss_mb_server": fmt(srv_rss, 1),
        "cpu_pct_all_processes": fmt(all_cpu, 1), "host_busy_pct": fmt(host_busy(d), 1),
    }
    span = (t_steady - t0 - DISCOVERY_WINDOW_S) if steady else 0.0
    row["steady_packets_per_s"] = fmt(steady["all"][0] / span, 1) if span > 0 else ""
    row["steady_bytes_per_s"] = fmt(steady["all"][1] / span, 0) if span > 0 else ""
    for k in ("spdp", "sedp", "wlp", "other"):
        row[f"{k}_packets"], row[f"{k}_bytes"] = traffic[k] if traffic else ("", "")
    load = os.path.join(d, "loadavg.txt")
    row["loadavg_1m"] = float(open(load).read()) if os.path.exists(load) else ""
    row["launch_cut"] = f"launching took more than {cut[1]:g} s: {cut[0]} of {n} robots started" if cut else ""
    return row, len(p50s) == n


def do_round(d, mode, n, m, period_ms):
    rows_path = os.path.join(os.path.dirname(d.rstrip("/")), "rows.jsonl")
    row, all_loops = analyse_round(d, mode, n, m)
    row["period_ms"] = period_ms
    lone = None
    if os.path.exists(rows_path):
        for line in open(rows_path):
            r = json.loads(line)
            if r["discovery"] == mode and r["robots"] == 1 and r["loop_p50_us"] != "":
                lone = r["loop_p50_us"]
    if n == 1 and row["loop_p50_us"] != "":
        lone = row["loop_p50_us"]
    row["p50_vs_lone"] = fmt(row["loop_p50_us"] / lone, 2) if lone and row["loop_p50_us"] != "" else ""
    why = [row["launch_cut"]] if row["launch_cut"] else []
    if not all_loops or row["match_time_s"] == "":
        why.append(f"not every endpoint matched ({row['robots_matched']}/{n} robots, {row['monitors_matched']}/{m} monitors)")
    if row["p50_vs_lone"] != "" and row["p50_vs_lone"] > P50_BOUND:
        why.append(f"loop p50 {row['p50_vs_lone']}x the lone robot's (> {P50_BOUND:g}x)")
    share = row["cpu_pct_all_processes"] / os.cpu_count() if row["cpu_pct_all_processes"] != "" else 0.0
    if share >= BUSY_BOUND:
        why.append(f"the bench's processes use {share:.0f} % of {os.cpu_count()} cores (>= {BUSY_BOUND:g} %)")
    row["saturated"] = "; ".join(why)
    with open(rows_path, "a") as f:
        f.write(json.dumps(row) + "\n")
    print(f"   {mode} N={n}: match {row['match_time_s']} s, loop p50 {row['loop_p50_us']} us (worst robot, "
          f"{row['p50_vs_lone']}x lone) p99 {row['loop_p99_us']} us, CPU {row['cpu_pct_per_robot']} %/robot "
          f"(host {row['host_busy_pct']} % busy), RSS {row['rss_mb_per_robot']} MiB/robot, discovery "
          f"{row['discovery_packets']} packets / {row['discovery_bytes']} bytes in {DISCOVERY_WINDOW_S:g} s"
          + (f"; SATURATED: {row['saturated']}" if why else ""))
    return 3 if why else 0


def table(out):
    rows = [json.loads(l) for l in open(os.path.join(out, "rows.jsonl"))]
    rows.sort(key=lambda r: (r["discovery"] != "simple", r["robots"]))
    for name, cols in (("scale.csv", CSV_COLUMNS), ("scale_detail.csv", DETAIL_COLUMNS)):
        with open(os.path.join(out, name), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
            w.writeheader()
            w.writerows(rows)
    print("| discovery | robots | match s | loop p50 us (x lone) | p99 us | CPU %/robot | RSS MiB/robot | "
          "CPU %/monitor | RSS MiB/monitor | discovery packets / bytes (10 s) | host busy % | saturated |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['discovery']} | {r['robots']} | {r['match_time_s']} | {r['loop_p50_us']} ({r['p50_vs_lone']}) | "
              f"{r['loop_p99_us']} | {r['cpu_pct_per_robot']} | {r['rss_mb_per_robot']} | {r['cpu_pct_per_monitor']} | "
              f"{r['rss_mb_per_monitor']} | {r['discovery_packets']} / {r['discovery_bytes']} | {r['host_busy_pct']} | "
              f"{r['saturated'] or '-'} |")
    goal = [r for r in rows if r["discovery"] == "server" and r["robots"] == 16]
    if goal:
        g = goal[0]
        ok = g["match_time_s"] != "" and g["match_time_s"] <= 5.0 and g["p50_vs_lone"] != "" and g["p50_vs_lone"] <= 2.0
        print(f"\ngoal (16 robots, discovery server: matched within 5 s, loop p50 within 2x a lone robot's): "
              f"{'met' if ok else 'NOT met'} (match {g['match_time_s']} s, p50 {g['p50_vs_lone']}x)")


def slope(points):  # least squares y = a + b x over [(x, y)]: (a, b)
    n = len(points)
    mx, my = sum(x for x, _ in points) / n, sum(y for _, y in points) / n
    b = sum((x - mx) * (y - my) for x, y in points) / sum((x - mx) ** 2 for x, _ in points)
    return my - b * mx, b


def span(xs, f):  # "min-max", or n/a for no values
    return f"{min(xs):{f}}-{max(xs):{f}}" if xs else "n/a"


def model(out):
    """Per-participant discovery costs from an unsaturated run, and what they give for 100 and
    1,000 participants (docs/scale.md). P = 2N + M participants; matched pairs N^2 + NM + M (every
    control and monitor reads every gateway's /diagnostics) or, with per-robot diagnostics, N(1 + M) + M."""
    rows = [json.loads(l) for l in open(os.path.join(out, "rows.jsonl"))]
    rows = [r for r in rows if not r["saturated"]]
    for r in rows:
        r["P"] = 2 * r["robots"] + r["monitors"]
        r["pairs"] = r["robots"] ** 2 + r["robots"] * r["monitors"] + r["monitors"]
        # Steady rates only where everything had matched within the first 10 s.
        r["settled"] = r.get("match_from_first_launch_s", "") != "" and r["match_from_first_launch_s"] < DISCOVERY_WINDOW_S
    simple = [r for r in rows if r["discovery"] == "simple"]
    server = [r for r in rows if r["discovery"] == "server"]
    m = rows[0]["monitors"] if rows else 2
    print("measured, per participant (P = 2N + M):")
    if simple:
        pk = [r["discovery_packets"] / (r["P"] * (r["P"] - 1)) for r in simple]
        by = [r["discovery_bytes"] / (r["P"] * (r["P"] - 1)) for r in simple]
        st_simple = [r["steady_packets_per_s"] / r["P"] ** 2 for r in simple if r["settled"] and r.get("steady_packets_per_s", "") != ""]
        mem_simple = slope([(r["P"], r["rss_mb_per_robot"] / 2) for r in simple])[1]  # MiB per remote participant
        print(f"  simple: first 10 s {min(pk):.0f}-{max(pk):.0f} datagrams, {min(by) / 1e3:.1f}-{max(by) / 1e3:.1f} kB per ordered pair; "
              f"steady {span(st_simple, '.3f')} x P^2 datagrams/s ({len(st_simple)} settled rounds); "
              f"+{mem_simple * 1024:.1f} KiB RSS per remote participant")
    if server:
        def fit(key):  # y = a P + b pairs, no intercept
            s11 = sum(r["P"] ** 2 for r in server); s12 = sum(r["P"] * r["pairs"] for r in server)
            s22 = sum(r["pairs"] ** 2 for r in server)
            t1 = sum(r["P"] * r[key] for r in server); t2 = sum(r["pairs"] * r[key] for r in server)
            det = s11 * s22 - s12 ** 2
            return (t1 * s22 - t2 * s12) / det, (s11 * t2 - s12 * t1) / det
        ap, bp = fit("discovery_packets")
        ab, bb = fit("discovery_bytes")
        st = [r["steady_packets_per_s"] / r["P"] for r in server if r["settled"] and r.get("steady_packets_per_s", "") != ""]
        sb = [r["steady_bytes_per_s"] / r["P"] for r in server if r["settled"] and r.get("steady_bytes_per_s", "") != ""]
        mem = slope([(r["P"], r["rss_mb_per_robot"] / 2) for r in server])[1] * 1024
        s0, s1 = slope([(r["P"], r["rss_mb_server"]) for r in server])
        print(f"  server: first 10 s {ap:.0f} datagrams + {bp:.1f} per matched pair, {ab / 1e3:.1f} kB + {bb / 1e3:.1f} kB per pair; "
              f"steady {span(st, '.2f')} datagrams/s, {span(sb, '.0f')} B/s per participant; clients +{mem:.1f} KiB "
              f"per participant; server {s0:.1f} MiB + {s1 * 1024:.1f} KiB per client")
    print(f"model ({m} monitors, robots of two participants each):")
    for p in (100, 1000):
        n = (p - m) // 2
        line = f"  P={p} ({n} robots):"
        if simple:
            line += (f" simple: steady {max(st_simple, default=math.nan) * p * p:,.0f} datagrams/s; fleet start "
                     f"{min(pk) * p * (p - 1) / 1e6:.2f}-{max(pk) * p * (p - 1) / 1e6:.2f} M datagrams, "
                     f"{min(by) * p * (p - 1) / 1e6:,.0f}-{max(by) * p * (p - 1) / 1e6:,.0f} MB; +{mem_simple * (p - 1):.1f} MiB per process.")
        if server:
            shared, per_robot = n * n + n * m + m, n * (1 + m) + m
            line += (f" server: steady {max(st, default=math.nan) * p:,.0f} datagrams/s; fleet start, shared /diagnostics ({shared:,} pairs) "
                     f"{(ap * p + bp * shared) / 1e6:.2f} M datagrams, {(ab * p + bb * shared) / 1e6:,.0f} MB; per-robot diagnostics "
                     f"({per_robot:,} pairs) {(ap * p + bp * per_robot) / 1e6:.3f} M datagrams, {(ab * p + bb * per_robot) / 1e6:.1f} MB; "
                     f"server {s0 + s1 * p:.0f} MiB.")
        print(line)


def main(argv):
    if len(argv) >= 2 and argv[1] == "stamp":
        stamp()
        return 0
    if len(argv) == 7 and argv[1] == "round":
        return do_round(argv[2], argv[3], int(argv[4]), int(argv[5]), float(argv[6]))
    if len(argv) == 3 and argv[1] == "table":
        table(argv[2])
        return 0
    if len(argv) == 3 and argv[1] == "model":
        model(argv[2])
        return 0
    sys.stderr.write(__doc__)
    return 64


if __name__ == "__main__":
    sys.exit(main(sys.argv))
