#!/usr/bin/env bash
# Where each cycle's microseconds go (issue "A 1 kHz loop that costs a fifth of a core", item 1):
# the gateway (loopback backend) and the control service (fuzzy) walking at each RATE, with 0 and
# with 2 monitors, on the loopback profile (UDP on 127.0.0.1, no SHM). For each service, over a
# window of SECS in steady state:
#   CPU per cycle      utime + stime from /proc/PID/stat (no tracing on)
#   syscalls per cycle perf stat -e raw_syscalls:sys_enter, context switches, in the same window
#   which syscalls     strace -c -f over a separate 3 s window (strace slows the process: its
#                      counts per cycle are kept, its times are not)
#   bytes per cycle    lo's tx_bytes over the window (every participant on the host: the loop
#                      alone when no monitor runs)
# Usage: bench/dds/run_loop_cost.sh [BUILD_DIR] [SECS] ["RATES_HZ"]   (defaults: build 10 "500 1000")
# Prints a Markdown table per rate, and writes the raw numbers to BUILD_DIR/loop-cost/results.json.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
secs="${2:-10}"
rates="${3:-500 1000}"
apps="$build/src/apps"
out="$build/loop-cost"
mkdir -p "$out"
for tool in perf strace; do command -v "$tool" > /dev/null || { echo "run_loop_cost.sh: needs $tool (apt install linux-perf strace)" >&2; exit 2; }; done
. "$root/scripts/lease-domain.sh" && lease_domain
profile=(--profile hexapod_participant_loopback --log-level warn)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done; wait 2> /dev/null || true; }
trap cleanup EXIT

cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
tx_bytes() { cat /sys/class/net/lo/statistics/tx_bytes; }
hz_ticks=$(getconf CLK_TCK)
results="["
for hz in $rates; do
  period_ms=$(/usr/bin/python3 -c "print(1000 / $hz)")
  for monitors in 0 2; do
    run=$((secs + 20))
    pids=()
    "$apps/hexapod_control" "${profile[@]}" --period-ms "$period_ms" --controller fuzzy --duration "$run" > "$out/control-$hz-$monitors.log" 2>&1 &
    control=$!; pids+=("$control")
    "$apps/hexapod_gateway" "${profile[@]}" --backend loopback --period-ms "$period_ms" --duration "$run" > "$out/gateway-$hz-$monitors.log" 2>&1 &
    gateway=$!; pids+=("$gateway")
    for m in $(seq 1 "$monitors"); do
      "$apps/hexapod_monitor" "${profile[@]}" --period-ms "$period_ms" --json --refresh 1 --duration "$run" > /dev/null 2>&1 &
      pids+=($!)
    done
    "$apps/hexapod_cmd" stand "${profile[@]}" --timeout 10 > /dev/null
    "$apps/hexapod_cmd" walk "${profile[@]}" --controller fuzzy --for "$run" > /dev/null 2>&1 &
    pids+=($!)
    sleep 3  # steady walking
    g0=$(cpu_ticks "$gateway"); c0=$(cpu_ticks "$control"); b0=$(tx_bytes); t0=$(date +%s.%N)
    perf stat -x, -e raw_syscalls:sys_enter,context-switches -p "$gateway" -o "$out/perf-gateway.txt" -- sleep "$secs" &
    perf_gateway=$!
    perf stat -x, -e raw_syscalls:sys_enter,context-switches -p "$control" -o "$out/perf-control.txt" -- sleep "$secs"
    wait "$perf_gateway"
    g1=$(cpu_ticks "$gateway"); c1=$(cpu_ticks "$control"); b1=$(tx_bytes); t1=$(date +%s.%N)
    timeout 3 strace -c -f -q -p "$gateway" -o "$out/strace-gateway.txt" 2> /dev/null || true
    timeout 3 strace -c -f -q -p "$control" -o "$out/strace-control.txt" 2> /dev/null || true
    for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
    for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
    pids=()
    row=$(/usr/bin/python3 - "$out" "$hz" "$monitors" "$t0" "$t1" "$g0" "$g1" "$c0" "$c1" "$b0" "$b1" "$hz_ticks" << 'EOF'
import json, re, sys
out, hz, mons, t0, t1, g0, g1, c0, c1, b0, b1, tick = sys.argv[1:]
hz, mons, tick = int(hz), int(mons), int(tick)
window = float(t1) - float(t0)
cycles = window * hz
def perf(name):
    got = {}
    for line in open(f"{out}/perf-{name}.txt"):
        f = line.strip().split(",")
        if len(f) > 2 and f[0].replace(".", "").isdigit():
            got[f[2]] = float(f[0])
    return got
def strace_top(name, n=5):
    rows = []
    for line in open(f"{out}/strace-{name}.txt"):
        f = line.split()
        if len(f) >= 5 and f[0][0].isdigit() and f[-1] != "total":
            rows.append((int(f[3]), f[-1]))
    total = sum(c for c, _ in rows) or 1
    rows.sort(reverse=True)
    return [(s, round(100.0 * c / total)) for c, s in rows[:n]]
r = {"hz": hz, "monitors": mons, "window_s": round(window, 2)}
for name, a, b in (("gateway", g0, g1), ("control", c0, c1)):
    p = perf(name)
    r[name] = {"cpu_us_per_cycle": round((int(b) - int(a)) / tick * 1e6 / cycles, 1),
               "cpu_share": round((int(b) - int(a)) / tick / window, 3),
               "syscalls_per_cycle": round(p.get("raw_syscalls:sys_enter", 0) / cycles, 1),
               "context_switches_per_cycle": round(p.get("context-switches", 0) / cycles, 2),
               "top_syscalls_pct": strace_top(name)}
r["lo_bytes_per_cycle"] = round((int(b1) - int(b0)) / cycles)
# Did the gait hold during the run (a starved loop: a sensor deadline missed)? Then the figures are
# those of a robot holding its stance, which publishes and computes the same per cycle.
r["control_hold_lines"] = sum(1 for line in open(f"{out}/control-{hz}-{mons}.log") if "hold" in line)
print(json.dumps(r))
EOF
)
    echo "$row"
    results="$results$row,"
  done
done
echo "${results%,}]" > "$out/results.json"
/usr/bin/python3 - "$out/results.json" << 'EOF'
import json, sys
rs = json.load(open(sys.argv[1]))
print("\n| rate | monitors | service | CPU per cycle | share of a CPU | syscalls per cycle | context switches per cycle | most frequent syscalls (share of calls) | lo bytes per cycle | control log lines about a hold |")
print("|---|---|---|---|---|---|---|---|---|---|")
for r in rs:
    for s in ("gateway", "control"):
        d = r[s]
        top = ", ".join(f"{n} {p} %" for n, p in d["top_syscalls_pct"])
        print(f"| {r['hz']} Hz | {r['monitors']} | {s} | {d['cpu_us_per_cycle']} us | {d['cpu_share']} | {d['syscalls_per_cycle']} | "
              f"{d['context_switches_per_cycle']} | {top} | {r['lo_bytes_per_cycle'] if s == 'gateway' else ''} | "
              f"{r['control_hold_lines'] if s == 'control' else ''} |")
EOF
echo "raw: $out/results.json"
