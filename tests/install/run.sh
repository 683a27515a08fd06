#!/usr/bin/env bash
# Installs the build tree into a fresh prefix, builds tests/install/consumer against it alone, and
# runs the consumer from <prefix>/bin, where its default data paths must resolve to the prefix.
#   run.sh BUILD_DIR WORK_DIR
set -euo pipefail
build="$1"; work="$2"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$work"; mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
cmake -S "$here/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" -j2 > "$work/build.log" 2>&1 || { tail -40 "$work/build.log"; exit 1; }
# Nothing of the build or source tree on the consumer's include path.
if grep -q -e "$(cd "$here/../.." && pwd)/include" -e "$build/include-roots" "$work/consumer/compile_commands.json" 2>/dev/null; then
  echo "install consumer: compiled against the source or build tree"; exit 1
fi
cp "$work/consumer/hexapod_consumer" "$prefix/bin/"
for exe in hexapod_gateway hexapod_control hexapod_cmd hexapod_monitor hexapod_experiment hexapod_urdf; do
  [ -x "$prefix/bin/$exe" ] || { echo "install consumer: $exe not installed"; exit 1; }
done
env -u HEXAPOD_DATA_DIR "$prefix/bin/hexapod_consumer"
echo "prefix $prefix"
