# Sourced by the loop benchmarks: one run of the control loop with the stall probe beside it.
#   loop_run OUT TAG SECS PERIOD_MS MONITORS MONITOR_CPUS [SERVICE_ARG ...]
# gateway (loopback) + control (fuzzy) at PERIOD_MS, MONITORS monitors (pinned to MONITOR_CPUS
# unless it is "all"), SECS of steady state after a 4 s start-up, hexapod_stall_probe on every CPU
# for the whole run, waking every half period and recording wake-ups over a quarter period late
# (HEXAPOD_PROBE_THRESHOLD_US overrides that threshold).
# Writes OUT/TAG-{gateway,control}.{json,events}, OUT/TAG-probe.jsonl, OUT/TAG-monitorK.jsonl and
# OUT/TAG-attribution.{txt,json}.
# Needs: build, apps, profile (array), pids (array) set by the caller.
loop_run() {
  local out=$1 tag=$2 secs=$3 period_ms=$4 monitors=$5 monitor_cpus=$6
  shift 6
  local half_us quarter_us
  half_us=$(/usr/bin/python3 -c "print(max(50, int($period_ms * 500)))")
  quarter_us=${HEXAPOD_PROBE_THRESHOLD_US:-$(/usr/bin/python3 -c "print(max(25, int($period_ms * 250)))")}
  pids=()
  "$build/bench/dds/hexapod_stall_probe" --duration $((secs + 9)) --period-us "$half_us" --threshold-us "$quarter_us" --allow-normal \
    --out "$out/$tag-probe.jsonl" > /dev/null &
  local probe=$!
  "$apps/hexapod_control" "${profile[@]}" --period-ms "$period_ms" --controller fuzzy --duration $((secs + 6)) \
    --stats-after 4 --summary "$out/$tag-control.json" --event-log "$out/$tag-control.events" "$@" &
  pids+=($!)
  "$apps/hexapod_gateway" "${profile[@]}" --backend loopback --period-ms "$period_ms" --duration $((secs + 4)) \
    --stats-after 4 --summary "$out/$tag-gateway.json" --event-log "$out/$tag-gateway.events" "$@" &
  pids+=($!)
  local pin=()
  [ "$monitor_cpus" != all ] && pin=(taskset -c "$monitor_cpus")
  for m in $(seq 1 "$monitors"); do
    "${pin[@]}" "$apps/hexapod_monitor" "${profile[@]}" --period-ms "$period_ms" --json --refresh 1 --duration $((secs + 5)) \
      > "$out/$tag-monitor$m.jsonl" &
    pids+=($!)
  done
  sleep 1
  "$apps/hexapod_cmd" stand "${profile[@]}" > /dev/null
  # --for: a WALK lasts one 2 s lease unless renewed (hexapod_msgs 0.6.0)
  "$apps/hexapod_cmd" walk "${profile[@]}" --controller fuzzy --for $((secs + 6)) --background > /dev/null
  for p in "${pids[@]}"; do wait "$p"; done
  pids=()
  wait "$probe"
  /usr/bin/python3 "$root/bench/dds/attribute_misses.py" --probe "$out/$tag-probe.jsonl" --json "$out/$tag-attribution.json" \
    "$out/$tag-gateway.events" "$out/$tag-control.events" > "$out/$tag-attribution.txt"
}
