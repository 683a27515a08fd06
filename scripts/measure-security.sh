#!/bin/sh
# measure-security.sh BUILD_DIR [RUNS] [SECONDS]: the cost of DDS-Security on the control loop.
# Runs gateway (loopback backend) and control walking for SECONDS (default 15), RUNS times (default
# 3) unsecured and secured in turn, on the loopback participant profile and a domain of its own.
# Prints, per run: time from start to the first accepted STAND (discovery + handshake), the
# gateway's state -> command round trip (p50, p99, max) and lost commands (sent, never received), from --summary.
#
# measure-security.sh --forgery BUILD_DIR [RUNS] [SECONDS]: the attack of CVE-2023-24010.
# A --secure gateway (loopback backend) runs SECONDS (default 6) with a hexapod_control that holds
# the monitor identity and permissions it signed itself granting the control's topics
# (tests/dds/forge-permissions.sh). Prints, per run and PKI, the joint commands the gateway
# executed and the joint states the forged control received:
#   one-ca    make-certs.sh's directories, but governance and permissions signed by the identity
#             CA, which is also the permissions CA: the one-CA PKI make-certs.sh used to make
#   two-ca    make-certs.sh as it is: a permissions CA that signed no identity
#   control   two-ca with the real control identity instead of the forger, for comparison
set -eu
FORGERY=0
[ "${1:-}" = --forgery ] && { FORGERY=1; shift; }
BUILD="${1:?usage: measure-security.sh [--forgery] BUILD_DIR [RUNS] [SECONDS]}"
RUNS="${2:-3}"
SECONDS_RUN="${3:-15}"
[ "$FORGERY" = 1 ] && SECONDS_RUN="${3:-6}"
BIN="$BUILD/src/apps"
HERE="$(cd "$(dirname "$0")" && pwd)"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
"$HERE/make-certs.sh" "$TMP/certs" >/dev/null
P="--profile hexapod_participant_loopback --log-level error"
. "$HERE/lease-domain.sh" && lease_domain

now() { date +%s%N; }
field() { sed -E "s/.*\"$1\":([0-9.]+).*/\1/" "$2"; }

if [ "$FORGERY" = 1 ]; then
  # The one-CA PKI: the same directories, the identity CA as the permissions CA.
  cp -r "$TMP/certs" "$TMP/one-ca"
  for d in "$TMP"/one-ca/gateway "$TMP"/one-ca/control "$TMP"/one-ca/monitor "$TMP"/one-ca/operator; do
    id="$(basename "$d")"
    cp "$TMP/one-ca/ca/identity_ca.pem" "$d/permissions_ca.pem"
    for doc in "governance:governance" "permissions:permissions_$id"; do
      openssl smime -sign -text -in "$TMP/one-ca/public/${doc#*:}.xml" -out "$d/${doc%%:*}.p7s" \
        -signer "$TMP/one-ca/ca/identity_ca.pem" -inkey "$TMP/one-ca/ca/identity_ca.key"
    done
  done
  "$HERE/../tests/dds/forge-permissions.sh" "$TMP/one-ca" "$TMP/forged-one-ca"
  "$HERE/../tests/dds/forge-permissions.sh" "$TMP/certs" "$TMP/forged-two-ca"
  field0() { v="$(sed -nE "s/.*\"$1\":([0-9]+).*/\1/p" "$2" 2>/dev/null)"; echo "${v:-0}"; }
  printf '%-8s %3s %24s %22s\n' pki run gateway_commands_executed control_states_received
  i=1
  while [ "$i" -le "$RUNS" ]; do
    for pki in one-ca two-ca control; do
      case "$pki" in
        one-ca) ROBOT="$TMP/one-ca"; CTRL="--secure $TMP/forged-one-ca --identity monitor" ;;
        two-ca) ROBOT="$TMP/certs"; CTRL="--secure $TMP/forged-two-ca --identity monitor" ;;
        control) ROBOT="$TMP/certs"; CTRL="--secure $TMP/certs" ;;
      esac
      rm -f "$TMP/g.json" "$TMP/c.json"
      "$BIN/hexapod_gateway" --backend loopback $P --secure "$ROBOT" --duration "$SECONDS_RUN" --summary "$TMP/g.json" &
      g=$!
      "$BIN/hexapod_control" $P $CTRL --controller linear-small --duration "$SECONDS_RUN" --summary "$TMP/c.json" &
      c=$!
      wait "$g" "$c" || true
      printf '%-8s %3d %24s %22s\n' "$pki" "$i" "$(field0 commands "$TMP/g.json")" "$(field0 ticks "$TMP/c.json")"
    done
    i=$((i + 1))
  done
  exit 0
fi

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
    "$BIN/hexapod_cmd" walk $P $SEC --gait-period 0.8 --for "$SECONDS_RUN" --background --timeout 10 >/dev/null 2>&1 || echo "walk not accepted ($mode run $i)" >&2
    wait "$g" "$c" || true
    printf '%-9s %3d %12d %10.0f %10.0f %10.0f %8d\n' "$mode" "$i" $(( (t1 - t0) / 1000000 )) \
      "$(field latency_p50_us "$TMP/g.json")" "$(field latency_p99_us "$TMP/g.json")" \
      "$(field latency_max_us "$TMP/g.json")" "$(field commands_lost "$TMP/g.json")"
  done
  i=$((i + 1))
done
