#!/usr/bin/env bash
# Installs the Debian packages listed in scripts/debian-packages.txt (build and tests) and
# scripts/debian-container-tools.txt (the image smoke test) that are missing.
# Idempotent: with everything installed it only checks and returns.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mapfile -t wanted < <(cat "$here/debian-packages.txt" "$here/debian-container-tools.txt" | grep -v -e '^#' -e '^[[:space:]]*$')
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "setup: installing ${#missing[@]} Debian packages (a few minutes on a fresh machine): ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
echo "setup: apt-get update"
"${sudo_cmd[@]}" apt-get update -qq
echo "setup: apt-get install"
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: packages installed"
