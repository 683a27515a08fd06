#!/usr/bin/env bash
# A newcomer's wait for a running robot (issue 28 item 5): for each shipped participant profile, a
# robot (hexapod_gateway --backend loopback + hexapod_control) on a domain of its own, then TRIES
# fresh participants one after another (hexapod_first_sample), each timed from just before its
# participant to its first joint state. With BEFORE_QOS set (e.g. the QoS file of an older
# commit: git show REV:qos/hexapod_qos.xml > /tmp/old.xml), that file is measured too, its robot
# and its newcomers interleaved profile by profile with the current file's, in the same run.
# Usage: bench/dds/run_first_sample_bench.sh [BUILD_DIR] [TRIES]   (default build, 20)
# Environment: BEFORE_QOS (unset: the current file only), PROFILES (robot:newcomer pairs).
# Prints a table (min, median, max in s and tries over 0.5 s) and the raw file's path.
# Exit: 0 done, 1 a robot or a newcomer failed, 2 a tool missing.
set -euo pipefail
if [ "${1:-}" = -h ] || [ "${1:-}" = --help ]; then sed -n '2,/^set -euo/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0; fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
tries="${2:-20}"
apps="$build/src/apps"
probe="$build/bench/dds/hexapod_first_sample"
for exe in "$apps/hexapod_gateway" "$apps/hexapod_control" "$probe"; do
  [ -x "$exe" ] || { echo "run_first_sample_bench: $exe not found: build first (scripts/build.sh)" >&2; exit 2; }
done
pairs="${PROFILES:-hexapod_participant:hexapod_participant hexapod_participant_shm:hexapod_participant_shm \
hexapod_participant_loopback:hexapod_participant_loopback hexapod_participant_loopback_shm:hexapod_participant_loopback_shm \
hexapod_participant_loopback_many:hexapod_participant_loopback_many hexapod_participant_robot_net:hexapod_participant_monitor_net}"
variants=("current:$root/qos/hexapod_qos.xml")
[ -n "${BEFORE_QOS:-}" ] && variants=("before:$BEFORE_QOS" "${variants[@]}")
out="$(mktemp -d /tmp/hexapod_first_sample.XXXXXX)"
raw="$out/first_sample.csv"
echo "variant,robot_profile,newcomer_profile,try,matched_s,first_sample_s" > "$raw"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
domain=$((150 + RANDOM % 60))
for pair in $pairs; do
  robot="${pair%%:*}" newcomer="${pair##*:}"
  for v in "${variants[@]}"; do
    name="${v%%:*}" qos="${v#*:}"
    domain=$(( (domain - 150 + 1) % 60 + 150 ))
    export ROS_DOMAIN_ID=$domain
    common=(--qos "$qos" --profile "$robot" --log-level warn)
    "$apps/hexapod_gateway" --backend loopback "${common[@]}" > "$out/gateway.log" 2>&1 & pids+=($!)
    "$apps/hexapod_control" "${common[@]}" > "$out/control.log" 2>&1 & pids+=($!)
    # The robot is up once a newcomer has had a sample (not counted).
    "$probe" --qos "$qos" --profile "$newcomer" --timeout 20 > /dev/null \
      || { echo "run_first_sample_bench: no robot on $robot ($name)" >&2; tail "$out"/*.log >&2; exit 1; }
    for i in $(seq 1 "$tries"); do
      line="$("$probe" --qos "$qos" --profile "$newcomer" --timeout 10)" \
        || { echo "run_first_sample_bench: a newcomer on $newcomer ($name) got nothing in 10 s" >&2; exit 1; }
      python3 -c 'import json,sys; j=json.loads(sys.argv[1]); print("%s,%s" % (j["matched_s"], j["first_sample_s"]))' "$line" \
        | sed "s/^/$name,$robot,$newcomer,$i,/" >> "$raw"
    done
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
    wait 2>/dev/null || true
    pids=()
  done
done
python3 - "$raw" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
groups = {}
for r in rows:
    groups.setdefault((r["robot_profile"], r["newcomer_profile"], r["variant"]), []).append(float(r["first_sample_s"]))
print("| robot profile -> newcomer | QoS file | tries | min s | median s | max s | over 0.5 s |")
print("|---|---|---|---|---|---|---|")
for (robot, new, var), t in groups.items():
    who = robot if robot == new else f"{robot} -> {new}"
    print(f"| {who} | {var} | {len(t)} | {min(t):.3f} | {statistics.median(t):.3f} | {max(t):.3f} | {sum(x > 0.5 for x in t)} |")
PY
echo "raw results in $raw"
