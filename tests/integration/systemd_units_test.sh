#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The systemd template units (deploy/systemd/): systemd-analyze verify accepts them (with the
# binaries' paths pointed at this build), and the three ExecStart command lines, expanded as systemd
# would (%i, $STATE_DIRECTORY, the example environment files plus lockstep flags), run a short
# scenario together: the controller's checkpoint lands in the state directory.
# Usage: systemd_units_test.sh UNITS_DIR BUILD_DIR
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -u
units=$(cd "$1" && pwd)
build=$(cd "$2" && pwd)
tmp=$(mktemp -d)
cleanup() { kill -9 $(jobs -p) 2> /dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
source "$(dirname "$0")/test_report.sh"
declare -A binary=([plant]=$build/plant/hk-plant [controller]=$build/controller/hk-controller
                   [monitor]=$build/monitor/hk-monitor)

for daemon in plant controller monitor; do
  sed -e "s|/usr/local/bin/hk-$daemon|${binary[$daemon]}|" \
      -e "s|/usr/local/share/homeokinesis-dds/shm-clean.sh|$units/../shm-clean.sh|" \
      "$units/hk-$daemon@.service" > "$tmp/hk-$daemon@.service"
  cp "$tmp/hk-$daemon@.service" "$tmp/hk-$daemon@unit-test.service"
  if systemd-analyze verify "$tmp/hk-$daemon@unit-test.service" > "$tmp/verify-$daemon.log" 2>&1; then
    pass "systemd-analyze verify hk-$daemon@.service"
  else
    fail "verify hk-$daemon@.service"
  fi
done

# ExecStart as systemd expands it: %i, ${STATE_DIRECTORY}, $VAR split on whitespace.
command_line() {  # daemon extra-args
  local daemon=$1 extra=$2 line var value
  line=$(sed -n 's/^ExecStart=//p' "$tmp/hk-$daemon@.service")
  var="HK_${daemon^^}_ARGS"
  value=$(sed -n "s/^$var=//p" "$units/example.$daemon.env")
  line=${line//%i/unit-test}
  line=${line//'${STATE_DIRECTORY}'/$tmp/state}
  line=${line//"\$$var"/$value $extra}
  echo "$line"
}
mkdir -p "$tmp/state"
domain=$(hk_pick_domain 20 99)
export HK_PROFILES_DIR=$units/../profiles
timeout 60 $(command_line monitor "--domain $domain --idle-exit 2 --view-every 1") > "$tmp/monitor.log" 2>&1 &
m=$!
timeout 60 $(command_line controller "--domain $domain --mode lockstep --steps 300") > "$tmp/controller.log" 2>&1 &
c=$!
timeout 60 $(command_line plant "--domain $domain --mode lockstep --frames 300 --wait-readers 2 --stats-json $tmp/plant.json") \
  > "$tmp/plant.log" 2>&1
p_status=$?
wait $c
c_status=$?
wait $m
m_status=$?
[ $p_status = 0 ] && [ $c_status = 0 ] && [ $m_status = 0 ] && [ "$(json "$tmp/plant.json" motor_frames)" = 300 ] &&
  pass "the units' command lines run a scenario together" ||
  fail "command lines: plant $p_status controller $c_status monitor $m_status"
[ -s "$tmp/state/checkpoint.json" ] && [ -s "$tmp/state/monitor/unit-test/state.csv" ] &&
  pass "checkpoint and monitor records in the state directory" || fail "state directory"

finish "systemd units"
