#!/usr/bin/env bash
# The test command: installs what is missing, builds, runs every test through ctest, then builds
# the container image and runs the services in it (docker/smoke-test.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/build.sh"
# Stale shared-memory segments of killed Fast DDS processes would only waste memory.
command -v fastdds > /dev/null && fastdds shm clean > /dev/null 2>&1 || true
ctest --test-dir "$root/build" --output-on-failure -j2 --timeout 600 "$@"
# Not a ctest test: a cold run (debootstrap, apt in the image) takes minutes, over ctest's timeout.
"$root/docker/smoke-test.sh" "$root/build"
