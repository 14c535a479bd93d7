#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# hk-monitor with two plant/controller pairs as real processes over real DDS (loopback only):
# the live view, the records, the figures, and the report topic tapped by another process.
# Usage: monitor_daemon_test.sh HK_PLANT HK_CONTROLLER HK_MONITOR REPORT_TAP
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -u
plant=$1
controller=$2
monitor=$3
tap=$4
tmp=$(mktemp -d)
domain=$(hk_pick_domain 20 99)
cleanup() { kill -9 $(jobs -p) 2> /dev/null; [ -n "${HK_KEEP_TMP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"; }
trap cleanup EXIT
source "$(dirname "$0")/test_report.sh"
rows() { echo $(( $(wc -l < "$1") - 1 )); }

# Two robots: a sphere with axis sensors (3 x 3) and a wheeled robot (2 x 2), 3000 frames each.
timeout 120 "$monitor" --all --domain $domain --out "$tmp/out" --view lines --view-every 0.5 \
  --idle-exit 3 --figures-every 2 > "$tmp/view.txt" 2> "$tmp/monitor.log" &
monitor_pid=$!
timeout 60 "$tap" --domain $domain --watch 8 > "$tmp/tap.txt" 2> "$tmp/tap.log" &
tap_pid=$!
sleep 1
# Plants and controllers wait for their two readers each (peer and monitor), as the experiments do:
# without it the monitor once matched W's controller 0.3 s late and missed 844 of its answers.
for robot in S W; do
  timeout 120 "$controller" --name $robot --mode lockstep --steps 3000 --domain $domain --wait-readers 2 \
    --c-init 0.1 --a-init 0.1 --init-random 0.05 --noise 0.05 --state-every 5 > "$tmp/c-$robot.log" 2>&1 &
done
timeout 120 "$plant" --robot sphere --name S --mode lockstep --frames 3000 --domain $domain --wait-readers 2 \
  > "$tmp/p-S.log" 2>&1 &
timeout 120 "$plant" --robot wheeled --name W --mode lockstep --frames 3000 --domain $domain --wait-readers 2 \
  > "$tmp/p-W.log" 2>&1
wait $tap_pid
wait $monitor_pid
monitor_status=$?
sleep 0.5

[ $monitor_status -eq 0 ] && [ "$(json "$tmp/out/monitor.json" exit)" = idle ] &&
  pass "the monitor exits by itself after --idle-exit" || fail "monitor exit ($monitor_status)"
grep -q "^S: step [0-9]* .*det A" "$tmp/view.txt" && grep -q "^W: step" "$tmp/view.txt" &&
  pass "the live view has a block per robot" || fail "live view"

for robot in S W; do
  d="$tmp/out/$robot"
  n=$([ $robot = S ] && echo 3 || echo 2)
  ok=1
  for f in sensors motors state pose dominant_sensors dominant_motors spectrogram_x0 spectrogram_y0; do
    [ -s "$d/$f.csv" ] || { ok=0; echo "  missing $d/$f.csv"; }
  done
  [ $ok = 1 ] && [ "$(rows "$d/sensors.csv")" -ge 2900 ] && [ "$(rows "$d/motors.csv")" -ge 2900 ] &&
    [ "$(rows "$d/state.csv")" -ge 500 ] && [ "$(head -1 "$d/sensors.csv" | tr ',' '\n' | wc -l)" -eq $((n + 2)) ] &&
    pass "$robot: CSV records of every stream (sizes n = $n)" || fail "$robot: records"
  missed=$(sed -n 's/.*"missed_sensor_frames": \([0-9]*\).*/\1/p' "$d/monitor.json")
  [ -n "$missed" ] && [ "$missed" -le 30 ] && pass "$robot: at most 1% of the frames missed ($missed)" ||
    fail "$robot: missed frames '$missed'"
  ok=1
  for f in spectrogram_motors spectrogram_sensors det_A model_controller trajectory; do
    [ "$(head -c 8 "$d/$f.png" 2> /dev/null | od -An -c | tr -d ' ')" = '211PNG\r\n032\n' ] ||
      { ok=0; echo "  not a PNG: $d/$f.png"; }
  done
  [ $ok = 1 ] && pass "$robot: PNG figures rendered by gnuplot" || fail "$robot: figures"
  # The report a tapping process received carries a det A of the monitor's own record.
  line=$(grep "^reports $robot " "$tmp/tap.txt")
  count=$(echo "$line" | awk '{ print $3 }')
  det=$(echo "$line" | awk '{ print $7 }')
  channels=$(echo "$line" | awk '{ print $9 }')
  [ -n "$count" ] && [ "$count" -ge 2 ] && [ "$channels" = $((2 * n)) ] &&
    awk -F, -v d="$det" 'NR > 1 { e = $6 - d; if (e < 0) e = -e; if (e <= 1e-5 * (d < 0 ? -d : d) + 1e-12) found = 1 }
                         END { exit !found }' "$d/state.csv" &&
    pass "$robot: $count reports on hk/monitor_report tapped by another process ($channels channels)" ||
    fail "$robot: report tap '$line'"
  grep -q "^health $robot [1-9]" "$tmp/tap.txt" && pass "$robot: the monitor's health on hk/health" ||
    fail "$robot: monitor health"
done

# --robot: only that robot is recorded.
timeout 60 "$monitor" --robot W --domain $domain --out "$tmp/only" --view none --idle-exit 2 \
  --no-figures > /dev/null 2> "$tmp/monitor-only.log" &
m=$!
sleep 1
timeout 60 "$controller" --name S --mode lockstep --steps 300 --domain $domain > "$tmp/c-S2.log" 2>&1 &
timeout 60 "$controller" --name W --mode lockstep --steps 300 --domain $domain > "$tmp/c-W2.log" 2>&1 &
timeout 60 "$plant" --robot sphere --name S --mode lockstep --frames 300 --domain $domain > "$tmp/p-S2.log" 2>&1 &
timeout 60 "$plant" --robot wheeled --name W --mode lockstep --frames 300 --domain $domain > "$tmp/p-W2.log" 2>&1
wait $m
[ -d "$tmp/only/W" ] && [ ! -e "$tmp/only/S" ] && pass "--robot W records W only" || fail "--robot filter"

# Ten robots in one domain (21 participants on this host: each daemon announces itself to the
# ports of participant ids 0-63, see deploy/profiles): every pair runs, the monitor sees all ten.
# The pairs run lockstep as fast as they can, twenty busy processes on two cores, and the monitor
# reads best-effort: it gets the cores first (nice), else it loses about 20 % of the frames (each
# robot's samples now stay in its own partition, so the pairs run faster than when every
# controller also received the other nine robots' frames). Each daemon waits for its two readers
# (its peer and the monitor), so no pair runs ahead of the monitor's discovery of it.
ten_robots() {
  rm -rf "$tmp/ten" "$tmp"/c-T*.log "$tmp"/p-T*.log
  timeout 120 "$monitor" --all --domain $domain --out "$tmp/ten" --view none --idle-exit 3 \
    --no-figures > /dev/null 2> "$tmp/monitor-ten.log" &
  local m=$!
  sleep 1
  local plants=()
  for i in $(seq 1 10); do
    timeout 120 nice -n 15 "$controller" --name T$i --mode lockstep --steps 500 --domain $domain \
      --wait-readers 2 > "$tmp/c-T$i.log" 2>&1 &
    timeout 120 nice -n 15 "$plant" --robot wheeled --name T$i --mode lockstep --frames 500 --domain $domain \
      --wait-readers 2 > "$tmp/p-T$i.log" 2>&1 &
    plants+=($!)
  done
  done_plants=0
  for p in "${plants[@]}"; do wait $p && done_plants=$((done_plants + 1)); done
  wait $m
  seen=0 missing=""
  for i in $(seq 1 10); do
    local got=0
    [ -s "$tmp/ten/T$i/motors.csv" ] && got=$(rows "$tmp/ten/T$i/motors.csv")
    if [ "$got" -ge 450 ]; then seen=$((seen + 1)); else missing="$missing T$i:$got"; fi
  done
  [ $done_plants -eq 10 ] && [ $seen -eq 10 ]
}
# Fast DDS 2.9.1 (Debian, built with assertions) can abort a participant when a remote participant's
# lease check runs just as that participant is removed (PDP::check_remote_participant_liveliness;
# seen once so far, here, with 21 participants starting and leaving together). That
# one known abort gets a second run, said out loud; anything else fails at once.
known_abort='check_remote_participant_liveliness.*GUID_t::unknown() != remote_participant->m_guid'
if ! ten_robots && grep -q "$known_abort" "$tmp"/c-T*.log "$tmp"/p-T*.log "$tmp/monitor-ten.log" 2> /dev/null; then
  echo "WARN ten robots: Fast DDS aborted a daemon with its known PDP lease-check assertion; running once more"
  ten_robots
fi
[ $done_plants -eq 10 ] && [ $seen -eq 10 ] && pass "ten robots in one domain: all ran, the monitor recorded all" ||
  fail "ten robots: $done_plants plants finished, $seen recorded (motor rows of the others:$missing)"
rm -f "$tmp"/c-T*.log "$tmp"/p-T*.log

"$monitor" --help | grep -q -- "--sensor-window" && pass "--help documents the flags" || fail "--help"
"$monitor" --motor-window 1 --motor-hop 2 > /dev/null 2>&1
[ $? -eq 2 ] && pass "a hop longer than its window is refused (exit 2)" || fail "bad hop"

finish "monitor daemon"
