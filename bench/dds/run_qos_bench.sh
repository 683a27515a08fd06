#!/usr/bin/env bash
# Best-effort against reliable sensor writers (REP-2003: drivers publish reliable, consumers
# subscribe best effort), measured on the control loop in one run, the variants interleaved:
#   best_effort        the project's profiles (joint_states, imu, joint_commands writers best effort)
#   reliable           those three writers reliable, every reader as before (best effort)
#   reliable+readers   reliable writers and two monitors subscribing reliable, as a ROS 2 node
#                      with the default QoS would (the writers then keep and repair for them)
# Each run: gateway (loopback) + control at 500 Hz with two monitors, SECS of steady state.
# Usage: bench/dds/run_qos_bench.sh [BUILD_DIR] [ROUNDS] [SECS]   (default build, 3, 20)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
rounds="${2:-3}"
secs="${3:-20}"
apps="$build/src/apps"
out="$(mktemp -d /tmp/hexapod_qos_bench.XXXXXX)"
. "$root/scripts/lease-domain.sh" && lease_domain
profile=(--profile hexapod_participant_loopback_many --log-level warn)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

# The variants' QoS files: the project's, with one profile's <reliability><kind> changed.
reliable_kind() {  # reliable_kind IN OUT PROFILE...: those profiles' reliability RELIABLE
  /usr/bin/python3 - "$@" <<'PY'
import re, sys
src, dst, names = sys.argv[1], sys.argv[2], sys.argv[3:]
text = open(src).read()
for name in names:
    m = re.search(r'<data_(writer|reader) profile_name="%s">.*?</data_\1>' % re.escape(name), text, re.S)
    if not m:
        sys.exit(f"run_qos_bench: profile {name} not found in {src}")
    block = m.group(0).replace("<kind>BEST_EFFORT</kind>", "<kind>RELIABLE</kind>", 1)
    text = text[:m.start()] + block + text[m.end():]
open(dst, "w").write(text)
PY
}
stock="$root/qos/hexapod_qos.xml"
reliable_kind "$stock" "$out/reliable.xml" sensor_stream_writer command_stream_writer
reliable_kind "$out/reliable.xml" "$out/reliable_readers.xml" sensor_stream_reader command_stream_reader

# run TAG SERVICES_QOS MONITORS_QOS
run() {
  local tag=$1 qos=$2 mqos=$3
  pids=()
  "$apps/hexapod_control" "${profile[@]}" --qos "$qos" --period-ms 2 --controller fuzzy --duration $((secs + 6)) \
    --stats-after 4 --summary "$out/$tag-control.json" &
  pids+=($!)
  "$apps/hexapod_gateway" "${profile[@]}" --qos "$qos" --backend loopback --period-ms 2 --duration $((secs + 4)) \
    --stats-after 4 --summary "$out/$tag-gateway.json" &
  pids+=($!)
  for m in 1 2; do
    "$apps/hexapod_monitor" "${profile[@]}" --qos "$mqos" --period-ms 2 --json --refresh 1 --duration $((secs + 5)) \
      > "$out/$tag-monitor$m.jsonl" &
    pids+=($!)
  done
  sleep 1
  "$apps/hexapod_cmd" stand "${profile[@]}" --qos "$qos" > /dev/null
  # --for: a WALK lasts one 2 s lease unless renewed (hexapod_msgs 0.6.0)
  "$apps/hexapod_cmd" walk "${profile[@]}" --qos "$qos" --controller fuzzy --for $((secs + 6)) --background > /dev/null
  for p in "${pids[@]}"; do wait "$p"; done
  pids=()
}

for r in $(seq 1 "$rounds"); do
  echo "== round $r of $rounds: best_effort, reliable, reliable+readers (${secs} s each at 500 Hz, two monitors)"
  run "r$r-best_effort" "$stock" "$stock"
  run "r$r-reliable" "$out/reliable.xml" "$stock"
  run "r$r-reliable_readers" "$out/reliable.xml" "$out/reliable_readers.xml"
done

/usr/bin/python3 - "$out" "$rounds" <<'PY'
import json, math, os, statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
variants = ["best_effort", "reliable", "reliable_readers"]
T95 = {1: 12.71, 2: 4.30, 3: 3.18, 4: 2.78, 5: 2.57, 6: 2.45, 7: 2.36, 8: 2.31, 9: 2.26}
def load(r, v):
    g = json.load(open(os.path.join(out, f"r{r}-{v}-gateway.json")))
    c = json.load(open(os.path.join(out, f"r{r}-{v}-control.json")))
    mon = []
    for m in (1, 2):
        lines = [l for l in open(os.path.join(out, f"r{r}-{v}-monitor{m}.jsonl")) if l.strip()]
        mon.append(json.loads(lines[-1])["topics"]["joint_states"])
    return g, c, mon
print("| round | variant | loop p50 us | p99 us | commands lost (window) | gateway cmd deadline missed | control state deadline missed | monitors' joint_states (count, lost) |")
print("|---|---|---|---|---|---|---|---|")
ratios = {v: [] for v in variants[1:]}
for r in range(1, rounds + 1):
    base = None
    for v in variants:
        g, c, mon = load(r, v)
        w, cw = g["window"], c["window"]
        p50 = g["latency_p50_us"]
        if v == "best_effort":
            base = p50
        else:
            ratios[v].append(p50 / base)
        print(f"| {r} | {v} | {p50:.0f} | {g['latency_p99_us']:.0f} | {w['commands_lost']} | {w['command_deadline_missed']} | "
              f"{cw['joint_state_deadline_missed']} | " + ", ".join(f"{m['count']} / {m['lost']}" for m in mon) + " |")
print()
for v, xs in ratios.items():
    mean = statistics.mean(xs)
    half = T95.get(len(xs) - 1, 2.0) * statistics.stdev(xs) / math.sqrt(len(xs)) if len(xs) > 1 else float("nan")
    print(f"loop p50, {v} / best_effort in the same round: {mean:.3f} (95 % CI {mean - half:.3f} to {mean + half:.3f}, {len(xs)} rounds)")
PY
echo "raw results in $out"
