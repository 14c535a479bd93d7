#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The discovery-server profile: plant and controller find each other only through a Fast DDS
# discovery server (`fastdds discovery`, Debian fastdds-tools) on loopback, and run a lockstep
# scenario end to end; without the server they never match.
# Usage: discovery_server_test.sh HK_PLANT HK_CONTROLLER PROFILES_DIR
set -u
plant=$1
controller=$2
profiles=$3
tmp=$(mktemp -d)
server=""
cleanup() { [ -n "$server" ] && kill "$server" 2> /dev/null; kill -9 $(jobs -p) 2> /dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
source "$(dirname "$0")/test_report.sh"
# A port of our own, so parallel runs and other users of 11811 do not meet us.
port=$(( 21000 + $$ % 4000 ))
sed "s/<port>11811</<port>$port</" "$profiles/discovery-server.xml" > "$tmp/discovery-server.xml"
grep -q "<port>$port</port>" "$tmp/discovery-server.xml" || { echo "FAIL cannot set the port"; exit 1; }

timeout 120 fastdds discovery -i 0 -l 127.0.0.1 -p $port > "$tmp/server.log" 2>&1 &
server=$!
sleep 1
timeout 60 "$controller" --name DS --mode lockstep --steps 1000 --profile "$tmp/discovery-server.xml" \
  --stats-json "$tmp/controller.json" > "$tmp/controller.log" 2>&1 &
c=$!
timeout 60 "$plant" --robot wheeled --name DS --mode lockstep --frames 1000 --wait-readers 1 \
  --profile "$tmp/discovery-server.xml" --stats-json "$tmp/plant.json" > "$tmp/plant.log" 2>&1
p_status=$?
wait $c
c_status=$?
[ $p_status -eq 0 ] && [ $c_status -eq 0 ] && [ "$(json "$tmp/plant.json" frames)" = 1000 ] &&
  [ "$(json "$tmp/plant.json" motor_frames)" = 1000 ] && [ "$(json "$tmp/controller.json" answers)" = 1000 ] &&
  pass "lockstep through the discovery server: 1000 frames, 1000 answers" || fail "lockstep via the server"

kill $server
wait $server 2> /dev/null
server=""
sleep 0.5
timeout 60 "$controller" --name DS --mode lockstep --steps 10 --idle-exit 6 \
  --profile "$tmp/discovery-server.xml" > "$tmp/controller-alone.log" 2>&1 &
c=$!
timeout 60 "$plant" --robot wheeled --name DS --mode lockstep --frames 10 --wait-readers 1 \
  --wait-readers-timeout 4 --profile "$tmp/discovery-server.xml" > "$tmp/plant-alone.log" 2>&1
p_status=$?
wait $c
[ $p_status -eq 1 ] && grep -q "0 of 1 hk/sensors readers matched" "$tmp/plant-alone.log" &&
  pass "without the server the daemons never match" || fail "no server: plant exit $p_status"

finish "discovery server"
