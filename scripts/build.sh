#!/usr/bin/env bash
# Configures and builds into build/ (warnings are errors). Fast when nothing changed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
echo "build: configuring build/ (cmake)"
# -O2 without debug info: the CI machine has 2 cores and the build is most of its time.
cmake -S "$root" -B "$root/build" -DHEXAPOD_WERROR=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" > "$root/build.cmake.log" 2>&1 \
  || { cat "$root/build.cmake.log"; exit 1; }
echo "build: compiling with $(nproc) jobs"
cmake --build "$root/build" -j"$(nproc)"
echo "build: done"
