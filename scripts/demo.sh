#!/usr/bin/env bash
# The main job. Installs what is missing and builds (scripts/build.sh), then runs the simulated
# robot in REAL TIME behind the same DDS topics as the real one: hexapod_gateway --backend sim on a
# 26 degree incline, hexapod_control with the fuzzy PD posture controller, and hexapod_monitor
# recording every StabilityState to CSV. The robot stands, walks uphill for a fixed time, and a
# short report (margin plot from the recording, rendered picture of the robot) is written.
#
#   scripts/demo.sh                      # 26 deg, 30 s of walking, report in demo-output/
#   SLOPE=18 WALK_S=20 OUT=/tmp/d scripts/demo.sh
#
# Idempotent: every run rebuilds (fast when nothing changed) and recreates the output directory.
# Every process it starts is stopped on exit, on error and on Ctrl-C.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
slope="${SLOPE:-26}"
walk_s="${WALK_S:-30}"
out="${OUT:-$root/demo-output}"
python="${PYTHON:-/usr/bin/python3}"

pids=()
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2> /dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2> /dev/null || true; done
  exit "$rc"
}
trap cleanup EXIT
trap 'echo "demo: interrupted" >&2; exit 130' INT TERM

echo "demo: installing what is missing and building (scripts/build.sh; all output in build.log)"
# Progress on the terminal: the set-up and build steps, and the compile every 10 percent.
progress() {
  awk '/^(setup|build):/ { print "demo: " $0; fflush(); next }
       /^\[ *[0-9]+%\]/ { match($0, /[0-9]+%/); p = substr($0, RSTART, RLENGTH - 1) + 0
                           if (p >= shown + 10) { shown = p - p % 10; print "demo: build " shown "%"; fflush() } }'
}
if ! "$root/scripts/build.sh" 2>&1 | tee "$root/build.log" | progress; then
  tail -40 "$root/build.log"
  echo "demo: build failed, see build.log" >&2
  exit 1
fi
bin="$root/build/src/apps"

rm -rf "$out"
mkdir -p "$out"
# A domain of our own, so the demo does not talk to another robot (or test) on this host.
. "$root/scripts/lease-domain.sh" && lease_domain
common=(--profile hexapod_participant_loopback --log-level info)
settle_s=3
gateway_s=$((walk_s + settle_s + 5))

echo "demo: domain $ROS_DOMAIN_ID; gateway (sim, real time, ${slope} deg), control (fuzzy), monitor"
"$bin/hexapod_control" --controller fuzzy "${common[@]}" > "$out/control.log" 2>&1 &
control=$!
pids+=($control)
"$bin/hexapod_monitor" --json --refresh 1 --record "$out/monitor.csv" "${common[@]}" > "$out/monitor.jsonl" 2> "$out/monitor.log" &
monitor=$!
pids+=($monitor)
"$bin/hexapod_gateway" --backend sim --slope-deg "$slope" --render "$out/robot.png" --duration "$gateway_s" \
  "${common[@]}" > "$out/gateway.log" 2>&1 &
gateway=$!
pids+=($gateway)

"$bin/hexapod_cmd" stand --controller fuzzy --timeout 20 "${common[@]}"
sleep "$settle_s"
"$bin/hexapod_cmd" walk --controller fuzzy --for $((walk_s + 10)) --background --timeout 20 "${common[@]}"  # renews its lease
echo "demo: walking up ${slope} deg for ${walk_s} s (real time)"
for ((s = 0; s < walk_s; s += 5)); do
  sleep 5
  if ! kill -0 "$gateway" 2> /dev/null; then echo "demo: gateway stopped early, see $out/gateway.log" >&2; break; fi
  tail -n 1 "$out/monitor.jsonl" | "$python" -c '
import json, sys
try:
    j = json.loads(sys.stdin.read())
except ValueError:
    sys.exit(0)
s, g = j.get("stability", {}), j.get("gait", {})
nan = float("nan")
print("  margin %6.1f mm  min %6.1f mm  phase %s  cycles %s  %s" % (1e3 * s.get("margin_m", nan), 1e3 * s.get("min_margin_m", nan),
      g.get("phase", "?"), g.get("cycles", "?"), j.get("diagnostics_errors", "")))' || true
done
"$bin/hexapod_cmd" stop --timeout 10 "${common[@]}" > /dev/null 2>&1 || true
wait "$gateway" || { echo "demo: gateway failed, see $out/gateway.log" >&2; exit 1; }
kill -TERM "$monitor" "$control" 2> /dev/null || true
wait "$monitor" "$control" || true

"$python" "$root/scripts/plot_experiment.py" --demo "$out" > "$out/plot.log" 2>&1 \
  || { cat "$out/plot.log" >&2; echo "demo: report failed" >&2; exit 1; }
echo "demo: report: $out/report.md (margin plot $out/margin.png, picture $out/robot.png)"
