#!/bin/sh
# measure-security.sh BUILD_DIR [RUNS] [SECONDS]: the cost of DDS-Security on the control loop.
# Runs gateway (loopback backend) and control walking for SECONDS (default 15), RUNS times (default
# 3) unsecured and secured in turn, on the loopback participant profile and a domain of its own.
# Prints, per run: time from start to the first accepted STAND (discovery + handshake), the
# gateway's state -> command round trip (p50, p99, max) and lost commands (sent, never received), from --summary.
set -eu
BUILD="${1:?usage: measure-security.sh BUILD_DIR [RUNS] [SECONDS]}"
RUNS="${2:-3}"
SECONDS_RUN="${3:-15}"
BIN="$BUILD/src/apps"
HERE="$(cd "$(dirname "$0")" && pwd)"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
"$HERE/make-certs.sh" "$TMP/certs" >/dev/null
P="--profile hexapod_participant_loopback --log-level error"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$((200 + $$ % 30))}"

now() { date +%s%N; }
field() { sed -E "s/.*\"$1\":([0-9.]+).*/\1/" "$2"; }

printf '%-9s %3s %12s %10s %10s %10s %8s\n' mode run first_cmd_ms p50_us p99_us max_us lost
i=1
while [ "$i" -le "$RUNS" ]; do
  for mode in plain secure; do
    SEC=""
    [ "$mode" = secure ] && SEC="--secure $TMP/certs"
    t0=$(now)
    "$BIN/hexapod_gateway" --backend loopback $P $SEC --duration "$SECONDS_RUN" --summary "$TMP/g.json" &
    g=$!
    "$BIN/hexapod_control" $P $SEC --controller linear-small --duration "$SECONDS_RUN" --summary "$TMP/c.json" &
    c=$!
    # A STAND can be refused while the first sensor samples arrive: retry, as an operator would.
    tries=0
    until "$BIN/hexapod_cmd" stand $P $SEC --timeout 10 >/dev/null 2>&1; do
      tries=$((tries + 1))
      [ "$tries" -lt 5 ] || break
      sleep 0.2
    done
    t1=$(now)
    "$BIN/hexapod_cmd" walk $P $SEC --gait-period 0.8 --timeout 10 >/dev/null 2>&1 || echo "walk not accepted ($mode run $i)" >&2
    wait "$g" "$c" || true
    printf '%-9s %3d %12d %10.0f %10.0f %10.0f %8d\n' "$mode" "$i" $(( (t1 - t0) / 1000000 )) \
      "$(field latency_p50_us "$TMP/g.json")" "$(field latency_p99_us "$TMP/g.json")" \
      "$(field latency_max_us "$TMP/g.json")" "$(field commands_lost "$TMP/g.json")"
  done
  i=$((i + 1))
done
