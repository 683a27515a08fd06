#!/usr/bin/env bash
# The paper's claims on randomised worlds, the protocol's test set (config/study_protocol.yaml):
# slopes 18, 22, 26, 28 deg, headings 0, 45, 90, worlds (seeds) 1-20, controllers none, guard
# (the step 2 guard alone), the paper's linear PD gains (small, large) and fuzzy rule base as
# given, in-process (hexapod_experiment --world randomised). Then scripts/claims_report.py:
# paired differences with the SESOI verdicts and P(climb) against slope, into OUT_DIR/claims.md.
# Nothing here was tuned on these data: the tuning set (seeds 101-120, slopes 20 and 24) is kept
# for the tuned controllers still to come.
# Usage: scripts/run_claims_study.sh [OUT_DIR] [BUILD_DIR]   (default docs/experiments/claims, build)
set -euo pipefail
if [ "${1:-}" = -h ] || [ "${1:-}" = --help ]; then sed -n '2,/^set -euo/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0; fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/docs/experiments/claims}"
exe="${2:-$root/build}/src/apps/hexapod_experiment"
[[ -x "$exe" ]] || { echo "run_claims_study.sh: $exe not found: build first (scripts/build.sh)" >&2; exit 2; }
rm -rf "${out:?}"
mkdir -p "$out"
t0=$SECONDS
"$exe" --world randomised --first-seed 1 --seeds 20 --jobs 2 --no-render --no-plots --csv-every 0 \
  --controllers none,guard,linear-small,linear-large,fuzzy --slopes 18,22,26,28 --slope-directions 0,45,90 \
  --duration 16 --out "$out" 2> "$out/study.log" || { tail -20 "$out/study.log" >&2; exit 1; }
tail -1 "$out/study.log" >&2
readme=()
[ "$out" -ef "$root/docs/experiments/claims" ] && readme=(--readme "$root/README.md")  # the committed study writes the README's table
/usr/bin/python3 "$root/scripts/claims_report.py" "$out" "${readme[@]}" > /dev/null
echo "claims study: $out/claims.md, $((SECONDS - t0)) s" >&2
