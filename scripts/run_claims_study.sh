#!/usr/bin/env bash
# The paper's claims on randomised worlds under the protocol of config/study_protocol.yaml:
#   1. tuning set only (slopes 20, 24 deg, heading 0, worlds 101-120): the linear PD's gains and
#      the fuzzy rule base's output levels, 12 candidates x 40 runs each (scripts/tune_controllers.py),
#      into TUNING_DIR (kept when its tuned.json exists: TUNE=1 redoes it);
#   2. test set (slopes 18, 22, 26, 28 deg, headings 0, 45, 90, worlds 1-20): no control, the step 2
#      guard alone (guard), the paper's linear gains (small, large) and rule base as given, then the
#      tuned linear PD (linear-tuned) and the tuned rule base (fuzzy-tuned), in-process;
#   3. scripts/claims_report.py: paired differences with the SESOI verdicts and P(climb) against
#      slope, into OUT_DIR/claims.md (and the README's table for the committed study).
# Usage: scripts/run_claims_study.sh [OUT_DIR] [BUILD_DIR]   (default docs/experiments/claims, build)
# Environment: TUNING_DIR (default docs/experiments/tuning), TUNE (1: tune again).
set -euo pipefail
if [ "${1:-}" = -h ] || [ "${1:-}" = --help ]; then sed -n '2,/^set -euo/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0; fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/docs/experiments/claims}"
build="${2:-$root/build}"
exe="$build/src/apps/hexapod_experiment"
tuning="${TUNING_DIR:-$root/docs/experiments/tuning}"
[[ -x "$exe" ]] || { echo "run_claims_study.sh: $exe not found: build first (scripts/build.sh)" >&2; exit 2; }
t0=$SECONDS
if [ "${TUNE:-0}" = 1 ] || [ ! -f "$tuning/tuned.json" ]; then
  echo "== tuning set: $tuning" >&2
  /usr/bin/python3 "$root/scripts/tune_controllers.py" "$tuning" --build "$build" > /dev/null
fi
linear="$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["linear"]["candidate"])' "$tuning/tuned.json")"
test_set=(--world randomised --first-seed 1 --seeds 20 --jobs 2 --no-render --no-plots --csv-every 0
          --slopes 18,22,26,28 --slope-directions 0,45,90 --duration 16)
part() {  # name, options...: one hexapod_experiment run of the test set into OUT_DIR/name
  local name="$1"; shift
  rm -rf "${out:?}/$name"
  mkdir -p "$out/$name"
  echo "== test set: $name" >&2
  "$exe" "${test_set[@]}" --out "$out/$name" "$@" 2> "$out/$name/study.log" || { tail -20 "$out/$name/study.log" >&2; exit 1; }
  tail -1 "$out/$name/study.log" >&2
}
[ "${SKIP_PAPER:-0}" = 1 ] || part paper --controllers none,guard,linear-small,linear-large,fuzzy
part linear_tuned --controllers "$linear"
part fuzzy_tuned --controllers fuzzy --fuzzy "$tuning/fuzzy_pd_tuned.fll"
# One runs.csv, the tuned controllers under their own names.
/usr/bin/python3 - "$out" "$linear" <<'PY'
import csv, os, sys
out, linear = sys.argv[1], sys.argv[2]
rows, header = [], None
for part, rename in (("paper", {}), ("linear_tuned", {linear: "linear-tuned"}), ("fuzzy_tuned", {"fuzzy": "fuzzy-tuned"})):
    with open(os.path.join(out, part, "runs.csv"), newline="") as f:
        r = csv.DictReader(f)
        header = header or r.fieldnames
        for row in r:
            row["controller"] = rename.get(row["controller"], row["controller"])
            rows.append(row)
with open(os.path.join(out, "runs.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=header)
    w.writeheader()
    w.writerows(rows)
PY
readme=()
[ "$out" -ef "$root/docs/experiments/claims" ] && readme=(--readme "$root/README.md")  # the committed study writes the README's table
/usr/bin/python3 "$root/scripts/claims_report.py" "$out" "${readme[@]}" > /dev/null
echo "claims study: $out/claims.md, $((SECONDS - t0)) s" >&2
