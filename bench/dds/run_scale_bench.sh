#!/usr/bin/env bash
# Scale on one domain (issue 17, item 3): N robots, each hexapod_gateway --backend loopback plus
# hexapod_control in its own namespace (r1..rN), and M monitors on one domain; N = 1, 2, 4, 8, 16
# and on until the machine saturates. Every N twice, interleaved: simple discovery (profile
# hexapod_participant_loopback: SPDP multicast on lo) and a Fast DDS discovery server on 127.0.0.1
# (fast-discovery-server, what `fastdds discovery` runs), every participant its client through
# ROS_DISCOVERY_SERVER. Per round (t0: the launch of its first process):
#   match_time_s       the slowest process's time from its own launch until its endpoints matched:
#                      a gateway gets joint commands (its control matched it both ways), a monitor
#                      has matched its robot's five writers and the /diagnostics writers of all N
#                      gateways (monitor m watches robot (m-1)*N/M+1)
#   loop_p50/p99_us    each gateway's state -> command round trip over its whole run (start-up
#                      included); the worst robot's
#   cpu/rss per robot  gateway + control, mean over robots: CPU from /proc between t0+10 s and the
#                      end, in % of one core; RSS at the end
#   discovery_packets  UDP datagrams to the domain's metatraffic ports (SPDP, SEDP, WLP: the even
#                      ports of 7400+250*domain..+249) and to the server's port in [t0, t0+10 s)
#                      (tcpdump on lo); bytes, the kinds (SPDP, SEDP, WLP) and the steady rate
#                      after those 10 s in scale_detail.csv
# A mode stops growing N after a saturated round: a robot's loop p50 beyond 4x the lone robot's,
# the bench's processes using >= 90 % of all cores, an endpoint that never matched, or robots that
# took more than 15 s to start. docs/scale.md has the method, the results and the model.
# Usage: bench/dds/run_scale_bench.sh [BUILD_DIR]   (default build)
# Environment: ROBOTS (default "1 2 4 8 16 24 32 48"), MONITORS (2), PERIOD_MS (20), SECS (20: each
#   round's run), DISCOVERY ("simple server"), BUDGET_S (400: no N above 16 starts after this much wall time).
# Writes scale.csv, scale_detail.csv and the raw files into the directory it prints last.
# Exit: 0 done, 1 a round's results could not be read, 2 a tool or the build missing.
set -euo pipefail
if [ "${1:-}" = -h ] || [ "${1:-}" = --help ]; then sed -n '2,/^set -euo/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0; fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
robots_list="${ROBOTS:-1 2 4 8 16 24 32 48}"
monitors="${MONITORS:-2}"
period="${PERIOD_MS:-20}"
secs="${SECS:-20}"
modes="${DISCOVERY:-simple server}"
budget="${BUDGET_S:-400}"
launch_cap=15  # s from a round's first launch to its last robot's
apps="$build/src/apps"
helper="$root/bench/dds/scale_bench.py"
for tool in tcpdump fast-discovery-server stdbuf; do
  command -v "$tool" > /dev/null || { echo "run_scale_bench: $tool missing (scripts/setup.sh installs it)" >&2; exit 2; }
done
[ -x "$apps/hexapod_gateway" ] || { echo "run_scale_bench: no $apps/hexapod_gateway (build first: scripts/build.sh)" >&2; exit 2; }
out="$(mktemp -d /tmp/hexapod_scale_bench.XXXXXX)"
. "$root/scripts/lease-domain.sh" && lease_domain
unset ROS_DISCOVERY_SERVER ROS_SUPER_CLIENT
base=$((7400 + 250 * ROS_DOMAIN_ID))
server_port=$((21000 + RANDOM % 2000))
profile=(--profile hexapod_participant_loopback --period-ms "$period")
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
trap 'exit 130' INT TERM  # the EXIT trap also on a signal

now() { date +%s.%N; }
# In the background and waited for, so that a signal ends the script at once.
sleep_until() { local d; d=$(awk -v t="$1" -v n="$(now)" 'BEGIN { d = t - n; print (d > 0 ? d : 0) }'); sleep "$d" & wait $!; }
# PID T TICKS RSS_KB of each live process, and the host's /proc/stat cpu line.
sample() {
  local file=$1 p f rss t
  t=$(now)
  : > "$file"
  for p in "${pids[@]}"; do
    [ -r "/proc/$p/stat" ] || continue
    read -r -a f < "/proc/$p/stat" || continue
    rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$p/status" 2>/dev/null || echo 0)
    echo "$p $t $((f[13] + f[14])) ${rss:-0}" >> "$file"
  done
}

# round MODE N: one round into $out/MODE-nN; returns the helper's verdict (3: saturated).
round() {
  local mode=$1 n=$2 dir="$out/$1-n$2" i m ns tcpd t0 server=""
  mkdir -p "$dir"
  pids=()
  if [ "$mode" = server ]; then
    fast-discovery-server -i 0 -l 127.0.0.1 -p "$server_port" > "$dir/server.log" 2>&1 &
    server=$!
    pids+=("$server")
    export ROS_DISCOVERY_SERVER="127.0.0.1:$server_port"
    for _ in $(seq 1 50); do grep -q "Server is running" "$dir/server.log" && break; sleep 0.1; done
  else
    unset ROS_DISCOVERY_SERVER
  fi
  # Metatraffic only: the even ports of the domain's range (user traffic uses the odd ones).
  tcpdump -i lo -n -U -s 128 -w "$dir/disc.pcap" \
    "udp and (dst port $server_port or (dst portrange $base-$((base + 249)) and (udp[2:2] & 1) = 0))" 2> "$dir/tcpdump.err" &
  tcpd=$!
  pids+=("$tcpd")
  for _ in $(seq 1 50); do grep -q "listening on" "$dir/tcpdump.err" && break; sleep 0.1; done
  t0=$(now)
  echo "t0 $t0" > "$dir/launch.txt"
  [ -n "$server" ] && echo "server $server" >> "$dir/launch.txt"
  for i in $(seq 1 "$n"); do
    local tl; tl=$(now)
    # A saturated host (the services run SCHED_FIFO, this script does not) can take minutes to start
    # them all: beyond the cap the round goes on with the robots started so far.
    if awk -v t="$t0" -v n="$tl" -v c="$launch_cap" 'BEGIN { exit !(n > t + c) }'; then
      echo "launch_cut $((i - 1)) $launch_cap" >> "$dir/launch.txt"; break
    fi
    "$apps/hexapod_control" "${profile[@]}" --namespace "r$i" --log-level warn --duration $((secs + 2)) \
      --summary "$dir/ctl-$i.json" 2> "$dir/ctl-$i.log" &
    local ctl=$!
    "$apps/hexapod_gateway" "${profile[@]}" --namespace "r$i" --backend loopback --log-level info --duration "$secs" \
      --summary "$dir/gw-$i.json" 2> "$dir/gw-$i.log" &
    pids+=("$ctl" "$!")
    echo "robot $i $! $ctl $tl" >> "$dir/launch.txt"
  done
  for m in $(seq 1 "$monitors"); do
    ns="r$(( (m - 1) * n / monitors + 1 ))"
    # Line-buffered, each line stamped with the wall time on arrival.
    stdbuf -oL "$apps/hexapod_monitor" "${profile[@]}" --namespace "$ns" --log-level warn --json --refresh 0.1 \
      --duration $((secs + 1)) 2> "$dir/mon-$m.err" > >(/usr/bin/python3 -u "$helper" stamp > "$dir/mon-$m.jsonl") &
    pids+=("$!")
    echo "monitor $m $ns $! $(now)" >> "$dir/launch.txt"
  done
  sleep_until "$(awk -v t="$t0" 'BEGIN { printf "%.3f\n", t + 10 }')"
  sample "$dir/cpu1.txt"; head -1 /proc/stat > "$dir/stat1.txt"
  sleep_until "$(awk -v t="$t0" -v s="$secs" 'BEGIN { printf "%.3f\n", t + s - 1 }')"
  sample "$dir/cpu2.txt"; head -1 /proc/stat > "$dir/stat2.txt"; cut -d' ' -f1 /proc/loadavg > "$dir/loadavg.txt"
  kill -INT "$tcpd"; wait "$tcpd" 2>/dev/null || true
  # Everyone ends by --duration; a straggler 15 s later is killed.
  local deadline; deadline=$(awk -v t="$t0" -v s="$secs" 'BEGIN { printf "%.3f\n", t + s + 15 }')
  for p in "${pids[@]}"; do
    [ "$p" = "$server" ] && continue
    while kill -0 "$p" 2>/dev/null; do
      if awk -v d="$deadline" -v n="$(now)" 'BEGIN { exit !(n > d) }'; then kill "$p" 2>/dev/null || true; fi
      sleep 0.2
    done
  done
  if [ -n "$server" ]; then kill -INT "$server" 2>/dev/null || true; fi
  wait 2>/dev/null || true
  pids=()
  sleep 0.3  # the stampers' last lines
  local rc=0
  /usr/bin/python3 "$helper" round "$dir" "$mode" "$n" "$monitors" "$period" || rc=$?
  [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || exit 1
  return "$rc"
}

echo "== scale bench: domain $ROS_DOMAIN_ID, robots ${robots_list}, $monitors monitors, loop ${period} ms, ${secs} s per round"
echo "   discovery: ${modes}; $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
start=$(date +%s)
declare -A saturated=()
for n in $robots_list; do
  for mode in $modes; do
    [ -n "${saturated[$mode]:-}" ] && continue
    if [ $(( $(date +%s) - start )) -gt "$budget" ] && [ "$n" -gt 16 ]; then
      echo "   $mode N=$n skipped: time budget of ${budget} s spent"; saturated[$mode]=budget; continue
    fi
    echo "== $mode discovery, $n robots"
    rc=0; round "$mode" "$n" || rc=$?
    [ "$rc" -eq 3 ] && saturated[$mode]=yes
  done
done
echo "== results (loop ${period} ms; load after: $(cut -d' ' -f1-3 /proc/loadavg); $(( $(date +%s) - start )) s)"
/usr/bin/python3 "$helper" table "$out"
echo "raw results in $out"
