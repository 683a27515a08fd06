#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang-14 (the main project with -DHEXAPOD_FUZZERS=ON:
# the fuzzers and the libraries they link, -fsanitize=fuzzer,address,undefined) and
# runs each for a bounded time on a copy of its seed corpus in fuzz/corpus/<target>/.
#   FUZZ_SECONDS=30 (per target)  BUILD_DIR=build-fuzz  scripts/run-fuzzers.sh [target...]
# Exit status is non-zero if a target crashes, leaks, hits UB or fails an invariant; the
# reproducer is left in $BUILD_DIR/artifacts/.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build-fuzz}"
FUZZ_SECONDS="${FUZZ_SECONDS:-30}"
CXX_BIN="${FUZZ_CXX:-clang++-14}"
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then TARGETS=(status_parser wit_parser cdr_types); fi

command -v "$CXX_BIN" >/dev/null || { echo "run-fuzzers: $CXX_BIN not found (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }
# A build directory configured from another source folder (fuzz/ was its own project once) is redone.
if [ -f "$BUILD_DIR/CMakeCache.txt" ] && ! grep -qx "CMAKE_HOME_DIRECTORY:INTERNAL=$ROOT" "$BUILD_DIR/CMakeCache.txt"; then
  rm -rf "$BUILD_DIR"
fi
cmake -S "$ROOT" -B "$BUILD_DIR" -DHEXAPOD_FUZZERS=ON -DCMAKE_CXX_COMPILER="$CXX_BIN" -DCMAKE_C_COMPILER="${CXX_BIN/++/}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD_DIR" -j2 --target $(printf "fuzz_%s " "${TARGETS[@]}")

mkdir -p "$BUILD_DIR/artifacts"
status=0
for t in "${TARGETS[@]}"; do
  work="$BUILD_DIR/corpus/$t"
  mkdir -p "$work"
  cp -n "$ROOT/fuzz/corpus/$t/"* "$work/" 2>/dev/null || true
  echo "== fuzz_$t for ${FUZZ_SECONDS}s"
  if ! "$BUILD_DIR/fuzz_$t" -max_total_time="$FUZZ_SECONDS" -max_len=2048 -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$BUILD_DIR/artifacts/$t-" "$work" 2>"$BUILD_DIR/fuzz_$t.log"; then
    echo "run-fuzzers: fuzz_$t FAILED, see $BUILD_DIR/fuzz_$t.log and $BUILD_DIR/artifacts/" >&2
    tail -40 "$BUILD_DIR/fuzz_$t.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$BUILD_DIR/fuzz_$t.log" || true
  fi
done
exit $status
