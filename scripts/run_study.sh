#!/usr/bin/env bash
# The incline study of docs/experiments.md, every figure with 95% intervals over 5 seeds:
#   gain_sweep/   linear gains 2..64x the paper's small set at 22 and 26 deg
#   grid/         the paper's grid (0, 18, 22, 26 deg x 4 controllers), the default posture law
#   positional_*/ the paper's positional law through its leg-angle mapping, at 12 and 15 cm
#                 (fuzzy with config/fuzzy_pd_paper_scale.fll: gains at the paper's scale)
#   integrating_*_15cm/  the integrating law at the paper's 15 cm, both mappings
#   max_slope/    the steepest slope climbed per controller and direction, by bisection
# Usage: scripts/run_study.sh [OUT_DIR] [BUILD_DIR]   (default docs/experiments/study, build)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/docs/experiments/study}"
exe="${2:-$root/build}/src/apps/hexapod_experiment"
[[ -x "$exe" ]] || { echo "run_study.sh: $exe not found: build first (scripts/build.sh)" >&2; exit 2; }
mkdir -p "$out"
paper="none,linear-small,linear-large,fuzzy"
run() {  # name, options...
  local name="$1"; shift
  local t0=$SECONDS
  echo "== $name: hexapod_experiment $*" >&2
  rm -rf "${out:?}/$name"
  "$exe" --world nominal --seeds 5 --jobs 2 --no-render --out "$out/$name" "$@" 2> "$out/$name.log" || { tail -20 "$out/$name.log" >&2; exit 1; }
  tail -1 "$out/$name.log" >&2
  echo "   $((SECONDS - t0)) s" >&2
}
run gain_sweep --gain-sweep 2,4,8,16,24,32,48,64 --controllers "$paper" --slopes 22,26 --csv-every 0
run grid --controllers "$paper" --slopes 0,18,22,26 --csv-every 5
paper_fll="$root/config/fuzzy_pd_paper_scale.fll"
run positional_leg_angles_12cm --controllers "$paper" --slopes 0,18,22,26 --posture-law positional --compensation leg_angles --fuzzy "$paper_fll" --csv-every 0
run positional_leg_angles_15cm --controllers "$paper" --slopes 0,18,22,26 --posture-law positional --compensation leg_angles --stance-height 0.15 --fuzzy "$paper_fll" --csv-every 0
run integrating_leg_angles_15cm --controllers "$paper" --slopes 0,18,22,26 --compensation leg_angles --stance-height 0.15 --csv-every 0
run integrating_body_shift_15cm --controllers "$paper" --slopes 0,18,22,26 --stance-height 0.15 --csv-every 0
run max_slope --max-slope --controllers "$paper,linear:3.2/4.8/0.8/0.8" --slope-directions 0,45,90
echo "study: $out" >&2
