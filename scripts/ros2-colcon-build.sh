#!/usr/bin/env bash
# Builds the ROS 2 packages of ros2/ with Debian 12's colcon and rosidl (C and C++ generators; no
# ROS 2 distro) in a throwaway colcon workspace, against the CI stand-ins of
# ros2/debian_stand_ins, and proves the result: the generated C and C++ headers are installed, a
# package built against the installed hexapod_msgs (tests/ros2/hexapod_msgs_check) prints the
# values it set, and hexapod_viz's RViz config and launch file parse and name the robot's topics
# and frames. Debian CI only: on a ROS 2 machine follow docs/interop.md instead.
#
#   scripts/ros2-colcon-build.sh [WORK_DIR]
#
# WORK_DIR (default: a temporary directory, removed at the end) gets src/ build/ install/ log/,
# replaced on every run. Exit 0 when all held, 1 with the failed step on stderr.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
t0=$(date +%s%N)
say() { echo "ros2-colcon-build: $(( ($(date +%s%N) - t0) / 1000000 )) ms: $*"; }
fail() { echo "ros2-colcon-build: FAIL: $*" >&2; exit 1; }

# The Python that runs colcon has Debian's ament_package and rosidl; a python3 earlier on PATH
# (pyenv) may not, and CMake would pick that one for ament and the generators.
colcon_bin="$(command -v colcon)" || fail "no colcon: install the ROS 2 build tools of scripts/debian-packages.txt (scripts/setup.sh)"
py="$(sed -nE '1s/^#![[:space:]]*([^[:space:]]+).*/\1/p' "$colcon_bin")"
"$py" -c 'import ament_package, rosidl_parser, colcon_ros, colcon_bash, colcon_parallel_executor, colcon_output, yaml' \
  || fail "$py lacks a module the build needs (ament_package, rosidl, colcon extensions, yaml): run scripts/setup.sh"

if [ $# -ge 1 ]; then
  work="$1"
  mkdir -p "$work"
  rm -rf "${work:?}/src" "$work/build" "$work/install" "$work/log"
else
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
fi
work="$(cd "$work" && pwd)"

# Links to the package folders themselves: colcon does not look below a folder whose CMakeLists.txt
# calls project(), so a link to the checkout would find only the root project.
mkdir "$work/src"
linked=()
for pkg in "$repo"/ros2/hexapod_msgs "$repo"/ros2/hexapod_viz "$repo"/ros2/debian_stand_ins/* \
           "$repo"/tests/ros2/hexapod_msgs_check; do
  if [ -f "$pkg/package.xml" ]; then
    ln -s "$pkg" "$work/src/$(basename "$pkg")"
    linked+=("$(basename "$pkg")")
  fi
done
say "workspace $work, packages: ${linked[*]}"

# At most 2 packages at a time, make -j2 each (the chain of dependencies keeps it near 2 jobs).
cd "$work"
if ! MAKEFLAGS=-j2 colcon --log-base log build --base-paths src --build-base build --install-base install \
    --parallel-workers 2 --event-handlers console_cohesion+ \
    --cmake-args -DHEXAPOD_IDL_DIR="$repo/idl" -DPython3_EXECUTABLE="$py" --no-warn-unused-cli; then
  fail "colcon build (log: $work/log/latest_build)"
fi
say "colcon build done"

# Headers of every type in idl/hexapod_msgs/msg, from both generators.
inc="$work/install/hexapod_msgs/include/hexapod_msgs/hexapod_msgs/msg"
types=0
for idl in "$repo"/idl/hexapod_msgs/msg/*.idl; do
  stem="$(basename "$idl" .idl | sed -E 's/([a-z0-9])([A-Z])/\1_\2/g' | tr '[:upper:]' '[:lower:]')"
  for h in "$stem.h" "$stem.hpp"; do
    [ -f "$inc/$h" ] || fail "generated header $inc/$h missing (is $(basename "$idl") in ros2/hexapod_msgs/CMakeLists.txt?)"
  done
  types=$((types + 1))
done
say "C and C++ headers of $types types installed in $inc"

# The downstream program, through the workspace's setup script (library path of the C libraries).
set +u
# shellcheck disable=SC1091
. "$work/install/setup.bash"
set -u
out="$("$work/install/hexapod_msgs_check/lib/hexapod_msgs_check/print_msgs")" || fail "print_msgs exited non-zero"
echo "$out"
"$py" "$repo/tests/ros2/check_ws.py" msgs <<<"$out" || fail "print_msgs output"
"$py" "$repo/tests/ros2/check_ws.py" viz "$work/install/hexapod_viz/share/hexapod_viz" || fail "hexapod_viz"
say "all checks passed"
