#!/usr/bin/env bash
# The control loop's round trip against a plain Fast DDS ping-pong, in one run (issue 3):
#  1. bench_dds_pingpong: JointState -> JointCommand sized ping-pong between two processes, back
#     to back and paced at the loop's period (sleeping between round trips costs wake-ups);
#  2. gateway (loopback) + control at 500 Hz for 10,000 cycles: state -> command round trip
#     measured by the gateway (send time of each JointState, reception time of the command);
#  3. the same loop for 60 s at 500 Hz with two monitors attached: deadline misses, lost commands;
#  both loop runs with hexapod_stall_probe beside them, every miss, overrun and late wake-up
#  classified as coinciding with a measured stall of the machine or not (docs/stalls.md;
#  bench/dds/run_stall_bench.sh does this at 500 Hz and 1 kHz in three configurations).
# Usage: bench/dds/run_loop_bench.sh [BUILD_DIR] [SOAK_SECONDS]   (default build, 60)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
soak="${2:-60}"
apps="$build/src/apps"
out="$(mktemp -d /tmp/hexapod_loop_bench.XXXXXX)"
. "$root/scripts/lease-domain.sh" && lease_domain
profile=(--profile hexapod_participant_loopback --log-level error)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

echo "== plain ping-pong (10,000 round trips, loopback), back to back and paced at the loop's 2 ms"
"$build/bench/dds/bench_dds_pingpong" --participant loopback --round-trips 10000 --json > "$out/pingpong.json"
"$build/bench/dds/bench_dds_pingpong" --participant loopback --round-trips 10000 --interval-us 2000 --json > "$out/pingpong-paced.json"
cat "$out/pingpong.json" "$out/pingpong-paced.json"

# shellcheck source=loop_run.sh
. "$root/bench/dds/loop_run.sh"

echo "== control loop, 500 Hz, 10,000+ cycles"
loop_run "$out" loop 20 2 0 all
cat "$out/loop-gateway.json"
echo "== control loop, 500 Hz, ${soak} s, two monitors"
loop_run "$out" soak "$soak" 2 2 all
cat "$out/soak-gateway.json" "$out/soak-control.json"
echo "== the soak's misses against the machine's stalls"
cat "$out/soak-attribution.txt"
for m in 1 2; do tail -n 1 "$out/soak-monitor$m.jsonl" | /usr/bin/python3 -c '
import json, sys
t = json.load(sys.stdin)["topics"]
for k in ("joint_states", "joint_commands", "stability"):
    print("monitor: %s %d samples, %d lost" % (k, t[k]["count"], t[k]["lost"]))'; done

/usr/bin/python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
def shaped(name):  # the loop's shape: JointState -> JointCommand
    pp = [json.loads(l) for l in open(os.path.join(out, name)) if l.strip()]
    return next(c for c in pp if c["case"].startswith("joint_state->joint_command"))
case, paced = shaped("pingpong.json"), shaped("pingpong-paced.json")
loop = json.load(open(os.path.join(out, "loop-gateway.json")))
soak = json.load(open(os.path.join(out, "soak-gateway.json")))
ctl = json.load(open(os.path.join(out, "soak-control.json")))
ratio = loop["latency_p50_us"] / case["p50_us"]
ratio_paced = loop["latency_p50_us"] / paced["p50_us"]
att = json.load(open(os.path.join(out, "soak-attribution.json")))["totals"]
print(f"\nsoak against the stall probe: {att['events']} misses, overruns and late wake-ups, "
      f"{att['explained'] + att['touched']} coinciding with a stall, {att['unexplained'] + att['no_gap']} not "
      f"({att['chance_touched']:.2f} would coincide by chance)")
print()
print("| measure | p50 us | p99 us | max us |")
print("|---|---|---|---|")
print(f"| plain ping-pong JointState -> JointCommand, back to back | {case['p50_us']:.0f} | {case['p99_us']:.0f} | {case['max_us']:.0f} |")
print(f"| plain ping-pong JointState -> JointCommand, one every 2 ms | {paced['p50_us']:.0f} | {paced['p99_us']:.0f} | {paced['max_us']:.0f} |")
print(f"| control loop round trip ({loop['latency_count']} cycles, 500 Hz) | {loop['latency_p50_us']:.0f} | {loop['latency_p99_us']:.0f} | {loop['latency_max_us']:.0f} |")
print(f"\nloop p50 / ping-pong p50: {ratio:.2f} back to back, {ratio_paced:.2f} paced like the loop (target <= 1.5)")
w, cw = soak["window"], ctl["window"]
print(f"soak, whole run: {soak['cycles']} cycles, commands lost {soak['commands_lost']}, superseded {soak['commands_superseded']}, "
      f"gateway command deadline missed {soak['command_deadline_missed']}, control joint-state deadline missed "
      f"{ctl['joint_state_deadline_missed']}, imu {ctl['imu_deadline_missed']}")
print(f"soak, steady state from {w['from_s']:.0f} s ({cw['ticks']} ticks): commands lost {w['commands_lost']}, superseded "
      f"{w['commands_superseded']}, gateway command deadline missed {w['command_deadline_missed']}, state deadline offered "
      f"missed {w['state_deadline_offered_missed']}, cycle overruns {w['overruns']}; control joint-state deadline missed "
      f"{cw['joint_state_deadline_missed']}, imu {cw['imu_deadline_missed']}, command deadline offered missed "
      f"{cw['command_deadline_offered_missed']}")
PY
echo "raw results in $out"
