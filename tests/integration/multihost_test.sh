#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Across hosts: the plant, the controller and the monitor each on a host of their own (a network
# namespace with one veth into a switch namespace holding a bridge), talking UDP only. For each
# discovery set-up (multicast with the `lan` profile, then a Fast DDS discovery server on a fourth
# host) it runs a lockstep scenario end to end, then a realtime run in which the plant's link is cut
# at the switch for CUT seconds: the plant must go to the safe state and the controller must freeze
# learning (and the monitor, on its own host, must see the freeze in the controller's health); when
# the link is back both must resume. The detection and recovery times are printed and written to
# OUT/multihost.json. Needs root (ip netns); exits 77 (skipped) without it.
# Usage: multihost_test.sh HK_PLANT HK_CONTROLLER HK_MONITOR PROFILES_DIR OUT_DIR
set -u
plant=$1
controller=$2
monitor=$3
profiles=$4
out=$5
cut_s=5
frames=1000
tag=$$
switch=hksw$tag
hosts=(plant controller monitor server)
declare -A address=([plant]=10.231.0.1 [controller]=10.231.0.2 [monitor]=10.231.0.3 [server]=10.231.0.4)
tmp=$(mktemp -d)
json_rows=()

cleanup() {
  for h in "${hosts[@]}" sw; do
    local ns=hk$h$tag
    [ "$h" = sw ] && ns=$switch
    for pid in $(ip netns pids "$ns" 2> /dev/null); do kill -9 "$pid" 2> /dev/null; done
    ip netns del "$ns" 2> /dev/null
  done
  [ -n "${HK_KEEP_TMP:-}" ] && echo "logs kept in $tmp" || rm -rf "$tmp"
}
trap cleanup EXIT
source "$(dirname "$0")/test_report.sh"
# Every log line gets the wall time it was read at, so the times of the daemons' reports can be
# compared with the times of the link changes.
stamp() { while IFS= read -r line; do printf '%s %s\n' "$EPOCHREALTIME" "$line"; done; }
on() { local h=$1; shift; ip netns exec "hk$h$tag" "$@"; }
# FILE PATTERN AFTER: the time of the first line of FILE containing PATTERN stamped after AFTER.
first_time() { awk -v pat="$2" -v after="$3" '$1 > after && index($0, pat) { print $1; exit }' "$1" 2> /dev/null; }
# JSON KEY AFTER: the first of the event times KEY (wall-clock seconds) of a --stats-json after AFTER.
first_event() {
  python3 -c "import json,sys; t=[x for x in json.load(open(sys.argv[1]))[sys.argv[2]] if x > float(sys.argv[3])]; print(f'{t[0]:.6f}' if t else '')" \
    "$1" "$2" "$3" 2> /dev/null
}
# PATTERN: SIGTERM to the processes whose command line holds PATTERN; waits up to 10 s for them.
stop_matching() {
  pkill -TERM -f -- "$1" 2> /dev/null
  for _ in $(seq 100); do pgrep -f -- "$1" > /dev/null || return 0; sleep 0.1; done
}
wait_for() {  # FILE PATTERN AFTER SECONDS: wait until first_time finds the line
  local deadline=$((SECONDS + $4))
  while [ $SECONDS -lt $deadline ]; do
    [ -n "$(first_time "$1" "$2" "$3")" ] && return 0
    sleep 0.1
  done
  return 1
}

if [ "$(id -u)" -ne 0 ] || ! ip netns add "$switch" 2> /dev/null; then
  echo "SKIP: needs root and ip netns to make the hosts"
  exit 77
fi
# A machine that lets us make namespaces but not bridges or veth pairs cannot host the test either.
setup() {
  ip -n "$switch" link add br0 type bridge &&
    ip -n "$switch" link set br0 up || return 1
  for h in "${hosts[@]}"; do
    ip netns add "hk$h$tag" &&
      ip link add eth0 netns "hk$h$tag" type veth peer name "p$h" netns "$switch" &&
      ip -n "$switch" link set "p$h" master br0 &&
      ip -n "$switch" link set "p$h" up &&
      ip -n "hk$h$tag" addr add "${address[$h]}/24" dev eth0 &&
      ip -n "hk$h$tag" link set eth0 up &&
      ip -n "hk$h$tag" link set lo up &&
      ip -n "hk$h$tag" route add 224.0.0.0/4 dev eth0 || return 1
  done
}
if ! setup 2> "$tmp/setup.log"; then
  echo "SKIP: cannot make the hosts (bridge and veth pairs in network namespaces): $(head -c 200 "$tmp/setup.log")"
  exit 77
fi
echo "hosts: plant ${address[plant]}, controller ${address[controller]}, monitor ${address[monitor]}," \
  "discovery server ${address[server]} (namespaces hk*$tag, switch $switch)"

# The discovery-server profile as shipped, with the server's address on the fourth host and no
# loopback whitelist (the participants use their host's veth).
ds_port=11811
sed -e "s#<address>127.0.0.1</address><port>11811</port>#<address>${address[server]}</address><port>$ds_port</port>#" \
  -e '/<interfaceWhiteList>/,/<\/interfaceWhiteList>/d' "$profiles/discovery-server.xml" > "$tmp/discovery-server.xml"
if ! grep -q "${address[server]}" "$tmp/discovery-server.xml" || grep -q interfaceWhiteList "$tmp/discovery-server.xml"; then
  echo "FAIL cannot make the discovery-server profile for the hosts"
  exit 1
fi

run_setup() {  # LABEL PROFILE
  local label=$1 profile=$2 robot=NET$1 rec="$out/$1"
  rm -rf "$rec"
  mkdir -p "$rec"

  # 1. Lockstep end to end: every frame answered across the hosts, and the monitor records them all.
  on controller timeout 90 "$controller" --name "$robot" --mode lockstep --steps $frames --profile "$profile" \
    --stats-json "$tmp/$label-lockstep-controller.json" > >(stamp > "$tmp/$label-lockstep-controller.log") 2>&1 &
  local c=$!
  on monitor timeout 90 "$monitor" --robot "$robot" --out "$rec/lockstep" --view none --no-figures --idle-exit 4 \
    --profile "$profile" > >(stamp > "$tmp/$label-lockstep-monitor.log") 2>&1 &
  local m=$!
  on plant timeout 90 "$plant" --robot wheeled --name "$robot" --mode lockstep --frames $frames --wait-readers 2 \
    --profile "$profile" --stats-json "$tmp/$label-lockstep-plant.json" \
    > >(stamp > "$tmp/$label-lockstep-plant.log") 2>&1
  local p_status=$?
  wait $c
  local c_status=$?
  wait $m
  sleep 0.2
  local sensor_rows motor_rows
  sensor_rows=$(($(wc -l < "$rec/lockstep/$robot/sensors.csv" 2> /dev/null || echo 1) - 1))
  motor_rows=$(($(wc -l < "$rec/lockstep/$robot/motors.csv" 2> /dev/null || echo 1) - 1))
  if [ $p_status -eq 0 ] && [ $c_status -eq 0 ] &&
    [ "$(json "$tmp/$label-lockstep-plant.json" frames)" = $frames ] &&
    [ "$(json "$tmp/$label-lockstep-plant.json" motor_frames)" = $frames ] &&
    [ "$(json "$tmp/$label-lockstep-controller.json" answers)" = $frames ] &&
    [ "$sensor_rows" -eq $frames ] && [ "$motor_rows" -eq $frames ]; then
    pass "$label: lockstep across three hosts: $frames frames answered, the monitor recorded $sensor_rows sensor and $motor_rows motor frames"
  else
    fail "$label: lockstep across hosts (plant $p_status, controller $c_status, monitor rows $sensor_rows/$motor_rows)"
  fi

  # 2. Realtime at 50 Hz with the plant's link cut at the switch for cut_s seconds.
  local pl="$tmp/$label-realtime-plant.log" cl="$tmp/$label-realtime-controller.log"
  local pj="$tmp/$label-realtime-plant.json" cj="$tmp/$label-realtime-controller.json"
  on controller timeout 90 "$controller" --name "$robot" --mode realtime --rate 50 --profile "$profile" \
    --stats-json "$cj" > >(stamp > "$cl") 2>&1 &
  c=$!
  on monitor timeout 90 "$monitor" --robot "$robot" --out "$rec/realtime" --view none --no-figures --idle-exit 20 \
    --profile "$profile" > >(stamp > "$tmp/$label-realtime-monitor.log") 2>&1 &
  m=$!
  on plant timeout 90 "$plant" --robot wheeled --name "$robot" --mode realtime --wait-readers 2 \
    --profile "$profile" --stats-json "$pj" > >(stamp > "$pl") 2>&1 &
  local p=$!
  # The logs pace the run (start, recovery); what is asserted comes from the daemons' stats.
  local ok=1
  wait_for "$cl" "started: n = 2" 0 30 || ok=0
  sleep 3
  local t_cut t_up
  t_cut=$EPOCHREALTIME
  ip -n "$switch" link set pplant down
  sleep $cut_s
  t_up=$EPOCHREALTIME
  ip -n "$switch" link set pplant up
  wait_for "$pl" "motor frames are back" "$t_up" 30
  wait_for "$cl" "sensor frames are back" "$t_up" 30
  sleep 3
  # By name: with the output through a process substitution, $! is not the daemon's pid.
  stop_matching "--name $robot --mode realtime"
  sleep 1
  stop_matching "--robot $robot --out $rec/realtime"
  wait $p $c $m
  local t_safe t_frozen t_back_plant t_back_controller
  t_safe=$(first_event "$pj" safe_state_wall_s "$t_cut")
  t_frozen=$(first_event "$cj" frozen_wall_s "$t_cut")
  t_back_plant=$(first_event "$pj" resumed_wall_s "$t_up")
  t_back_controller=$(first_event "$cj" resumed_wall_s "$t_up")
  # The controller's health samples, as the monitor on the third host recorded them: frozen during
  # the cut (column 11), learning again after it.
  local health="$rec/realtime/$robot/health.csv" frozen_seen resumed_seen
  frozen_seen=$(awk -F, 'NR > 1 && $2 == 1 && $11 == 1 { n++ } END { print n + 0 }' "$health" 2> /dev/null)
  resumed_seen=$(awk -F, 'NR > 1 && $2 == 1 { if ($11 == 1) f = 1; else if (f) n++ } END { print n + 0 }' "$health" 2> /dev/null)
  local times
  times=$(awk -v cut="$t_cut" -v up="$t_up" -v s="${t_safe:-0}" -v f="${t_frozen:-0}" \
    -v bp="${t_back_plant:-0}" -v bc="${t_back_controller:-0}" 'BEGIN {
      printf "%.3f %.3f %.3f %.3f", s - cut, f - cut, bp - up, bc - up }')
  local plant_detect controller_detect plant_recover controller_recover
  read -r plant_detect controller_detect plant_recover controller_recover <<< "$times"
  # Each report must come after its cause: detection during the cut, recovery after the link is back.
  if [ $ok -eq 1 ] && [ -n "$t_safe" ] && [ -n "$t_frozen" ] && [ -n "$t_back_plant" ] && [ -n "$t_back_controller" ] &&
    awk -v a="$plant_detect" -v b="$controller_detect" -v c="$plant_recover" -v d="$controller_recover" -v cut=$cut_s \
      'BEGIN { exit !(a > 0 && a < cut && b > 0 && b < cut && c > 0 && d > 0) }'; then
    pass "$label: link cut for $cut_s s: plant safe after $plant_detect s, controller frozen after $controller_detect s; link back: plant resumed after $plant_recover s, controller after $controller_recover s"
  else
    fail "$label: link cut (safe '$t_safe', frozen '$t_frozen', back '$t_back_plant'/'$t_back_controller', cut $t_cut, up $t_up)"
  fi
  if [ "$frozen_seen" -gt 0 ] && [ "$resumed_seen" -gt 0 ]; then
    pass "$label: the monitor on its own host saw the controller freeze ($frozen_seen health samples) and learn again ($resumed_seen)"
  else
    fail "$label: monitor's view of the controller's health (frozen $frozen_seen, resumed $resumed_seen)"
  fi
  json_rows+=("{\"discovery\": \"$label\", \"cut_s\": $cut_s, \"plant_safe_after_s\": $plant_detect, \"controller_frozen_after_s\": $controller_detect, \"plant_resumed_after_s\": $plant_recover, \"controller_resumed_after_s\": $controller_recover}")
}

mkdir -p "$out"
run_setup multicast "$profiles/lan.xml"

on server timeout 200 fastdds discovery -i 0 -l "${address[server]}" -p $ds_port > "$tmp/server.log" 2>&1 &
sleep 1
run_setup discovery-server "$tmp/discovery-server.xml"

{
  echo "["
  for i in "${!json_rows[@]}"; do
    sep=","
    [ "$i" -eq $((${#json_rows[@]} - 1)) ] && sep=""
    echo "  ${json_rows[$i]}$sep"
  done
  echo "]"
} > "$out/multihost.json"
echo "times: $out/multihost.json"
finish "multihost"
