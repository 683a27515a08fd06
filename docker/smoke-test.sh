#!/usr/bin/env bash
# Builds the image from the unmodified docker/Dockerfile without a Docker engine (buildah, chroot
# isolation, a debootstrap'ed bookworm as debian:bookworm-slim), starts the gateway (sim) and
# control inside it, and checks from the host that hexapod_monitor receives the robot's topics and
# that hexapod_cmd stand and walk are accepted. scripts/test.sh runs it after ctest.
#   docker/smoke-test.sh [BUILD_DIR]      BUILD_DIR: the host build with hexapod_monitor/_cmd
# Environment: HEXAPOD_CACHE_DIR (base rootfs cache, default ~/.cache/hexapod-dds),
# HEXAPOD_IMAGE (default localhost/hexapod-dds:smoke), DEBIAN_MIRROR.
# Exit: 0 passed, 1 a check failed, 2 the base or the image could not be built, 64 bad usage.
set -euo pipefail
# debootstrap and buildah's chroot isolation need root (as scripts/setup.sh, through sudo).
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo > /dev/null || { echo "smoke: FAILED: needs root or sudo" >&2; exit 64; }
  exec sudo "$0" "$@"
fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$(cd "${1:-$root/build}" && pwd)" || exit 64
rm -rf "$build_dir/docker-smoke" && mkdir -p "$build_dir/docker-smoke"
apps="$build_dir/src/apps"
cache="${HEXAPOD_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/hexapod-dds}"
image="${HEXAPOD_IMAGE:-localhost/hexapod-dds:smoke}"
mirror="${DEBIAN_MIRROR:-http://deb.debian.org/debian}"
base_ref=docker.io/library/debian:bookworm-slim
# Bump when the recipe of make_base changes: a cached rootfs of another recipe is rebuilt.
recipe="v2 minbase bookworm, slim dpkg and apt settings, bookworm + updates + security sources"
work="$build_dir/docker-smoke"  # logs of the last run, kept for a failed CI run
say() { printf 'smoke: %s\n' "$*"; }
fail() { say "FAILED: $*"; exit "${2:-1}"; }
for tool in buildah debootstrap flock python3; do
  command -v "$tool" > /dev/null || fail "$tool is missing (scripts/setup.sh installs it)" 2
done
for exe in hexapod_monitor hexapod_cmd; do [ -x "$apps/$exe" ] || fail "no $apps/$exe (build first)" 64; done

# --- phase timing ---------------------------------------------------------------------------------
phases=()
phase_start=$SECONDS
phase() {  # phase NAME: ends the running phase, starts NAME
  [ -n "${phase_name:-}" ] && phases+=("$(printf '%-34s %4d s' "$phase_name" $((SECONDS - phase_start)))")
  phase_name="$1"; phase_start=$SECONDS
  [ -n "$1" ] && say "== $1"
  return 0
}

# --- clean-up, also on failure ----------------------------------------------------------------------
ctr=""
pids=()
# Every process started in the container carries this variable: buildah run does not pass signals
# on, and chroot isolation shares the host's PID namespace, so they are found through /proc.
run_mark="HEXAPOD_SMOKE_RUN=$$-$RANDOM"
marked() {
  local e p
  for e in /proc/[0-9]*/environ; do
    p="${e#/proc/}"; p="${p%/environ}"
    [ "$p" != $$ ] && { tr '\0' '\n' < "$e"; } 2> /dev/null | grep -qxF "$run_mark" && echo "$p"
  done
  return 0
}
stop_services() {
  local left t
  left="$(marked)"
  [ -n "$left" ] && { kill -TERM $left 2> /dev/null || true; }
  for t in 1 2 3 4 5 6 7 8 9 10; do  # the gateway's safe pose takes at most 1 s
    left="$(marked)"; [ -z "$left" ] && break; sleep 0.5
  done
  [ -n "$left" ] && { say "killing services that ignored SIGTERM: $left"; kill -KILL $left 2> /dev/null || true; }
  return 0
}
cleanup() {
  local rc=$? failed_in="${phase_name:-}"
  phase ""
  stop_services
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; wait "$p" 2> /dev/null || true; done
  [ -n "$ctr" ] && { buildah rm "$ctr" > /dev/null 2>&1 || say "could not remove container $ctr"; }
  [ -n "$(marked)" ] && { say "FAILED: processes of the container survived: $(marked)"; rc=1; }
  if [ $rc -ne 0 ]; then
    local logs=("$work"/gateway.log "$work"/control.log "$work"/monitor.log)
    case "$failed_in" in base*) logs=("$work"/debootstrap.log) ;; image\ build*) logs=("$work"/bud.log) ;; esac
    for log in "${logs[@]}"; do [ -f "$log" ] && { say "--- last lines of $log"; tail -n 40 "$log"; }; done
  fi
  say "phase times:"
  for line in "${phases[@]}"; do say "  $line"; done
  [ $rc -eq 0 ] && say "PASSED" || say "exit $rc"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- 1. the base rootfs (cached) ------------------------------------------------------------------
# debootstrap minbase, made like Debian's bookworm-slim: no docs, man pages or locales, no apt
# lists or caches.
make_base() {
  local dir="$work/rootfs"
  debootstrap --variant=minbase bookworm "$dir" "$mirror" > "$work/debootstrap.log" 2>&1 \
    || fail "debootstrap failed (see above)" 2
  cat > "$dir/etc/dpkg/dpkg.cfg.d/docker-slim" << 'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
EOF
  # As Debian's images: downloaded packages are deleted after each install, no translations.
  cat > "$dir/etc/apt/apt.conf.d/docker-clean" << 'EOF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
EOF
  echo 'Acquire::Languages "none";' > "$dir/etc/apt/apt.conf.d/docker-no-languages"
  find "$dir/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
  rm -rf "$dir"/usr/share/man/* "$dir"/usr/share/info/* "$dir"/var/cache/apt/archives/*.deb \
    "$dir"/var/cache/apt/*.bin "$dir"/var/lib/apt/lists/*
  find "$dir/usr/share/locale" -mindepth 1 -maxdepth 1 -not -name locale.alias -exec rm -rf {} +
  cat > "$dir/etc/apt/sources.list" << EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
EOF
  mkdir -p "$cache"
  tar -C "$dir" -cf "$cache/bookworm-base.tar.tmp" .
  rm -rf "$dir"
  mv "$cache/bookworm-base.tar.tmp" "$cache/bookworm-base.tar"
  printf '%s\n' "$recipe" > "$cache/bookworm-base.recipe"
}
phase "base rootfs"
base_tar="$cache/bookworm-base.tar"
if [ -f "$base_tar" ] && [ "$(cat "$cache/bookworm-base.recipe" 2> /dev/null)" = "$recipe" ] \
    && tar -tf "$base_tar" ./etc/debian_version > /dev/null 2>&1; then
  say "reusing $base_tar"
else
  say "debootstrap --variant=minbase bookworm (cache: $cache)"
  make_base
fi

phase "base image"
base_sum="$(sha256sum "$base_tar" | cut -c1-16)"
if [ "$(buildah inspect --type image --format '{{index .OCIv1.Config.Labels "org.hexapod.base"}}' "$base_ref" 2> /dev/null)" = "$base_sum" ]; then
  say "reusing $base_ref (base $base_sum)"
else
  bctr="$(buildah from scratch)"
  tar -C "$(buildah mount "$bctr")" -xf "$base_tar"
  buildah umount "$bctr" > /dev/null
  buildah config --label org.hexapod.base="$base_sum" --cmd /bin/bash "$bctr"
  buildah commit --quiet --rm "$bctr" "$base_ref" > /dev/null
  say "imported $base_tar as $base_ref (base $base_sum)"
fi

# --- 2. the image, from the unmodified Dockerfile -------------------------------------------------
phase "image build (buildah bud)"
# docker format: the OCI image config has no HEALTHCHECK. --layers: unchanged steps are reused.
buildah bud --pull=never --isolation chroot --format docker --layers --force-rm -f "$root/docker/Dockerfile" \
  -t "$image" "$root" > "$work/bud.log" 2>&1 || fail "buildah bud failed" 2
grep -E 'tests passed|tests failed' "$work/bud.log" | sed 's/^/  in-image ctest: /' || true

phase "image checks"
size="$(buildah images --format '{{.Size}}' "$image" | head -n 1)"
user="$(buildah inspect --type image --format '{{.Docker.Config.User}}' "$image")"
health="$(buildah inspect --type image --format '{{.Docker.Config.Healthcheck.Test}}' "$image")"
say "image $image: $size, user $user, healthcheck $health"
[ "$user" = hexapod ] || fail "the image runs as '$user', not hexapod"
[[ "$health" == *hexapod-healthcheck* ]] || fail "the image has no healthcheck"
ctr="$(buildah from --pull-never "$image")"
brun() { buildah run --isolation chroot "${run_env[@]}" "$ctr" -- "$@"; }
run_env=(--env "$run_mark")
dev_pkgs="$(brun sh -c "dpkg-query -W -f='\${Package}\n' | grep -e '-dev\$' || true")"
[ -z "$dev_pkgs" ] || fail "-dev packages in the runtime image: $dev_pkgs"
brun id | grep -q 'groups=.*(dialout)' || fail "the image's user is not in dialout"
missing="$(brun sh -c 'ldd /usr/local/bin/hexapod_* | grep "not found" || true')"
[ -z "$missing" ] || fail "libraries missing in the image: $missing"
brun hexapod_gateway --help > /dev/null || fail "hexapod_gateway does not start in the image"
brun hexapod-entrypoint state_publisher --help > /dev/null || fail "hexapod_state_publisher does not start in the image"

# --- 3. the services in the container, the tools on the host --------------------------------------
phase "services up, topics seen"
# A domain outside the tests' 1..100 (and outside the ephemeral port range), leased with their lock files (include/hexapod/proc/domain_lease.hpp).
domain=""
for id in 230 231 232; do
  exec {lock_fd}> "/tmp/hexapod-dds-domain-$id.lock"
  if flock -n "$lock_fd"; then domain=$id; break; fi
  exec {lock_fd}>&-
done
[ -n "$domain" ] || fail "no free DDS domain in 230..232"
# UDP on 127.0.0.1 only: chroot isolation shares the host's network but gives the container its
# own /dev/shm, so Fast DDS's shared-memory transport would not reach the host.
profile=hexapod_participant_loopback
run_env=(--env "$run_mark" --env "ROS_DOMAIN_ID=$domain" --env "HEXAPOD_PROFILE=$profile")
say "domain $domain, profile $profile"
brun hexapod-entrypoint gateway --backend sim --duration 120 > "$work/gateway.log" 2>&1 &
pids+=($!)
brun hexapod-entrypoint control --controller fuzzy --duration 120 > "$work/control.log" 2>&1 &
pids+=($!)
host_tool() { ROS_DOMAIN_ID=$domain "$apps/$1" --profile "$profile" --qos "$root/qos/hexapod_qos.xml" "${@:2}"; }
# Monitor until every topic has arrived (at most 30 s), then check its last view.
check_view() {  # check_view JSON WANT_PHASES: the robot's topics arrived; gait phase in WANT_PHASES
  python3 - "$1" "$2" << 'EOF'
import json, sys
view = json.loads(sys.argv[1])
missing = [t for t in ("joint_states", "imu", "stability", "gait_state")
           if view.get("topics", {}).get(t, {}).get("count", 0) == 0]
phase = view.get("gait", {}).get("phase", "none")
counts = {t: v["count"] for t, v in view.get("topics", {}).items()}
print(f"  monitor: {counts}, gait phase {phase}")
if missing: sys.exit(f"no samples on {', '.join(missing)}")
if sys.argv[2] and phase not in sys.argv[2].split(","): sys.exit(f"gait phase {phase}, wanted {sys.argv[2]}")
EOF
}
seen=""
for attempt in 1 2 3 4 5 6; do
  view="$(host_tool hexapod_monitor --json --duration 5 --refresh 5 2> "$work/monitor.log" | tail -n 1)"
  if check_view "$view" "" > "$work/check.txt" 2>&1; then seen=yes; break; fi
  for p in "${pids[@]}"; do kill -0 "$p" 2> /dev/null || { cat "$work/check.txt"; fail "a service in the container exited"; }; done
done
cat "$work/check.txt"
[ -n "$seen" ] || fail "hexapod_monitor on the host did not receive the robot's topics (6 runs of 5 s)"

phase "healthcheck in the container"
brun hexapod-healthcheck || fail "hexapod-healthcheck reports the running gateway unhealthy"

phase "stand and walk accepted"
host_tool hexapod_cmd stand --timeout 30 || fail "hexapod_cmd stand was not accepted (exit $?)"
host_tool hexapod_cmd walk --for 120 --background --timeout 30 || fail "hexapod_cmd walk was not accepted (exit $?)"
# Each hexapod_monitor run is a new participant: it finds a peer that missed its first
# announcements only at the peer's next one (every 250 ms in the profiles, 3 s before them: a 3 s
# view once saw the gateway and not the control service). Views of 5 s, until one shows the walk
# (at most 4).
walking=""
for attempt in 1 2 3 4; do
  view="$(host_tool hexapod_monitor --json --duration 5 --refresh 5 2> "$work/monitor.log" | tail -n 1)"
  if check_view "$view" step2,step3,step4 > "$work/check.txt" 2>&1; then walking=yes; break; fi
done
cat "$work/check.txt"
[ -n "$walking" ] || fail "the robot is not walking after the accepted walk (4 views of 5 s)"
phase ""
