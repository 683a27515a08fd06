#!/usr/bin/env bash
# Deadline misses attributed to the machine's stalls (issue 17, docs/stalls.md), in one run:
#  1. the probe checked against cyclictest: both on every CPU, side by side, 20 s;
#  2. for each rate (500 Hz, 1 kHz) and each configuration, SECS of the control loop with two
#     monitors and hexapod_stall_probe beside it, every deadline miss, overrun and late wake-up
#     classified by bench/dds/attribute_misses.py:
#       default   the services as shipped (SCHED_FIFO 50 and 49, any CPU)
#       locked    + --mlockall --prefault-kib 8192
#       pinned    + --cpus 1 for both services, the monitors on CPU 0
#  3. a table of the misses, and the ones that coincide with no stall.
# Usage: bench/dds/run_stall_bench.sh [BUILD_DIR] [SECS] [RATES_HZ] [CONFIGS]
#        (default build, 60, "500 1000", "default locked pinned"); the results' directory is printed last.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
secs="${2:-60}"
rates="${3:-500 1000}"
configs="${4:-default locked pinned}"
apps="$build/src/apps"
out="$(mktemp -d /tmp/hexapod_stall_bench.XXXXXX)"
. "$root/scripts/lease-domain.sh" && lease_domain
profile=(--profile hexapod_participant_loopback --log-level error)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
# shellcheck source=loop_run.sh
. "$root/bench/dds/loop_run.sh"
ncpu=$(nproc)

if [ "${HEXAPOD_SKIP_CALIBRATION:-0}" != 1 ]; then
  echo "== the probe against cyclictest, side by side on every CPU, 20 s, 1 ms period"
  "$build/bench/dds/hexapod_stall_probe" --duration 20 --period-us 1000 --threshold-us 500 --allow-normal --out "$out/calibration-probe.jsonl" &
  pids+=($!)
  cyclictest --quiet --smp --priority 89 --interval 1000 --duration 20 --histogram=20000 > "$out/calibration-cyclictest.txt" 2>&1 \
    || echo "cyclictest failed (rt-tests installed? scripts/setup.sh installs it)" >&2
  wait "${pids[@]}"
  pids=()
fi

for hz in $rates; do
  period_ms=$(/usr/bin/python3 -c "print(1000 / $hz)")
  for config in $configs; do
    case $config in
      default) args=(); mon=all ;;
      locked) args=(--mlockall --prefault-kib 8192); mon=all ;;
      pinned) args=(--mlockall --prefault-kib 8192 --cpus $((ncpu - 1))); mon=0-$((ncpu - 2)) ;;
      *) echo "run_stall_bench: unknown configuration '$config' (default, locked, pinned)" >&2; exit 64 ;;
    esac
    echo "== $hz Hz, $config, ${secs} s, two monitors"
    loop_run "$out" "$hz-$config" "$secs" "$period_ms" 2 "$mon" "${args[@]}"
    tail -n 1 "$out/$hz-$config-attribution.txt"
  done
done

/usr/bin/python3 "$root/bench/dds/stall_bench_report.py" "$out"
echo "raw results in $out"
