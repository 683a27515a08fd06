#!/usr/bin/env bash
# Gaits compared on slopes (issue 16), every figure with 95% intervals over 5 seeds, in-process:
#   max_slope/   the steepest slope climbed per gait x controller, uphill and across the slope
#   grid/        18 and 26 deg uphill, every gait x controller: margins, speed, overturns
#   sideways/    a sideways metre at 0.03 m/s on flat ground and on 18 deg: heading drift, margin
#   footprints/  a curve (0.025 m/s, 0.1 rad/s) on flat ground in each gait: every foot's world
#                position, drawn by scripts/plot_footprints.py into footprints/footprints.png
# Usage: scripts/run_gait_study.sh [OUT_DIR] [BUILD_DIR]   (default docs/experiments/gaits, build)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/docs/experiments/gaits}"
exe="${2:-$root/build}/src/apps/hexapod_experiment"
[[ -x "$exe" ]] || { echo "run_gait_study.sh: $exe not found: build first (scripts/build.sh)" >&2; exit 2; }
mkdir -p "$out"
gaits="tripod,ripple,wave"
controllers="none,linear-small,fuzzy"
run() {  # name, options...
  local name="$1"; shift
  local t0=$SECONDS
  echo "== $name: hexapod_experiment $*" >&2
  rm -rf "${out:?}/$name"
  "$exe" --engine inproc --world nominal --jobs 2 --no-render --no-plots --gaits "$gaits" --out "$out/$name" "$@" 2> "$out/$name.log" \
    || { tail -20 "$out/$name.log" >&2; exit 1; }
  tail -1 "$out/$name.log" >&2
  echo "   $((SECONDS - t0)) s" >&2
}
run max_slope --seeds 5 --max-slope --controllers "$controllers" --slope-directions 0,90
run grid --seeds 5 --controllers "$controllers" --slopes 18,26 --csv-every 0
run sideways --seeds 5 --controllers "$controllers" --slopes 0,18 --vy 0.03 --duration 36 --footprints --csv-every 0
run footprints --controllers fuzzy --slopes 0 --vx 0.025 --yaw-rate 0.1 --duration 24 --footprints --csv-every 0
/usr/bin/python3 "$root/scripts/gait_study_report.py" "$out" > "$out/report.md"
f="$out/footprints"
/usr/bin/python3 "$root/scripts/plot_footprints.py" "$f/footprints.png" \
  "tripod=$f/slope0_dir0_fuzzy_seed1_feet.csv" "ripple=$f/slope0_dir0_fuzzy_ripple_seed1_feet.csv" \
  "wave=$f/slope0_dir0_fuzzy_wave_seed1_feet.csv" >&2
rm -f "$out"/sideways/*_feet.csv  # 90 runs x 0.4 MB: the report keeps what they show
echo "gait study: $out" >&2
