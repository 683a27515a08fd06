#!/bin/bash
# A 30 s walk of the simulated robot up 26 deg, with hexapod_state_publisher's TF and markers,
# recorded with hexapod_record, checked by the MCAP project's reader, replayed into hexapod_monitor.
set -e
cd "$(dirname "$0")/.."
export ROS_DOMAIN_ID=223
B=build/src/apps
P="--profile hexapod_participant_loopback_many --log-level warn"  # = hexapod_participant_loopback
$B/hexapod_gateway --backend sim --slope-deg 26 $P --duration 45 > /tmp/r30.gw.log 2>&1 &
$B/hexapod_control --controller fuzzy $P --duration 45 > /tmp/r30.ctl.log 2>&1 &
$B/hexapod_state_publisher $P --duration 45 > /tmp/r30.sp.log 2>&1 &
$B/hexapod_record $P --out /tmp/walk30.mcap --summary /tmp/walk30.json --duration 38 2> /tmp/r30.rec.log &
rec=$!
sleep 2
$B/hexapod_cmd stand --controller fuzzy $P --timeout 20
sleep 3
$B/hexapod_cmd walk --controller fuzzy --for 30 --background $P --timeout 20
wait $rec
cat /tmp/r30.rec.log
ls -la /tmp/walk30.mcap
wait
node tests/mcap/js/check_recording.mjs "$PWD/build/tests/record/js" /tmp/walk30.mcap /tmp/walk30.json
$B/hexapod_monitor --json --refresh 1 $P --duration 48 > /tmp/r30.mon.jsonl 2>/tmp/r30.mon.err &
mon=$!
sleep 0.5
/usr/bin/time -f "replay wall %e s" $B/hexapod_replay /tmp/walk30.mcap $P 2>&1 | tail -12
wait $mon
tail -1 /tmp/r30.mon.jsonl
