#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# DDS Security end to end, with the files deploy/security/make-security.sh makes and the `secure`
# profile:
#   1. the secure system (plant, controller, monitor) runs a lockstep scenario: every frame answered,
#      the monitor records them all;
#   2. in a realtime run, participants without certificates (the `udp` profile) receive nothing and
#      inject nothing; identities without the permission cannot write hk/sensors, hk/motors or
#      hk/params; the operator can set a parameter, the monitor's identity cannot;
#   3. a capture of the loopback traffic of the test's domain during the secure scenario (1.) holds no
#      plaintext sample data (a robot name or a parameter name as CDR strings), while the same
#      scenario with the `udp` profile does (the check can fail).
# Usage: security_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$1
source=$2
source "$(dirname "$0")/binaries.sh"
# A domain of its own: its ports (7400 + 250 * domain + 0..249) are what the capture filters on,
# so other tests on the loopback interface do not end up in it.
domain=230
ports="portrange $((7400 + 250 * domain))-$((7400 + 250 * domain + 249))"
robot=SECRETROBOT
frames=1000
tmp=$(mktemp -d)
export HK_PROFILES_DIR=$source/deploy/profiles HK_SECURITY_DIR=$tmp/security
capture=""
cleanup() {
  [ -n "$capture" ] && kill "$capture" 2> /dev/null
  kill -9 $(jobs -p) 2> /dev/null
  [ -n "${HK_KEEP_TMP:-}" ] && echo "logs kept in $tmp" || rm -rf "$tmp"
}
trap cleanup EXIT
source "$(dirname "$0")/test_report.sh"
start_capture() {  # FILE
  timeout 120 tcpdump -i lo -U -n -s 0 -w "$1" udp $ports > "$tmp/tcpdump.log" 2>&1 &
  capture=$!
  for _ in $(seq 50); do grep -q "listening on" "$tmp/tcpdump.log" && return 0; sleep 0.1; done
  return 1
}
stop_capture() { kill -INT "$capture" 2> /dev/null; wait "$capture" 2> /dev/null; capture=""; }
lockstep_scenario() {  # PROFILE LABEL: controller, monitor and plant; sets rows
  local profile=$1 label=$2
  timeout 60 "$controller" --name $robot --mode lockstep --steps $frames --wait-readers 2 --domain $domain \
    --profile "$profile" --stats-json "$tmp/$label-controller.json" > "$tmp/$label-controller.log" 2>&1 &
  local c=$!
  timeout 60 "$monitor" --robot $robot --domain $domain --out "$tmp/$label-monitor" --view none --no-figures \
    --idle-exit 3 --profile "$profile" > "$tmp/$label-monitor.log" 2>&1 &
  local m=$!
  # hk-param as the operator: the request and its answer cross the wire (the capture looks for them).
  timeout 30 "$param" $robot set eps_c 0.05 --domain $domain --profile "$profile" > "$tmp/$label-param.log" 2>&1
  param_status=$?
  timeout 60 "$plant" --robot wheeled --name $robot --mode lockstep --frames $frames --wait-readers 2 \
    --domain $domain --profile "$profile" --stats-json "$tmp/$label-plant.json" > "$tmp/$label-plant.log" 2>&1
  plant_status=$?
  wait $c
  controller_status=$?
  wait $m
  rows=$(($(wc -l < "$tmp/$label-monitor/$robot/sensors.csv" 2> /dev/null || echo 1) - 1))
}
# Counts of plaintext in a capture: the robot name and the parameter name as CDR strings (length,
# characters, NUL), as every sample of our topics carries them.
plaintext() {
  /usr/bin/python3 - "$1" $robot << 'EOF'
import struct, sys
data = open(sys.argv[1], "rb").read()
def cdr(text):
    raw = text.encode() + b"\0"
    return struct.pack("<I", len(raw)) + raw
print(data.count(cdr(sys.argv[2])), data.count(cdr("eps_c")), len(data))
EOF
}

# The monitor's readers are best-effort: every frame reaches it only when the profile's 4 MiB socket
# buffers are granted (net.core.rmem_max; Debian's default is 208 KiB, where a loaded run loses some).
rmem_max=$(cat /proc/sys/net/core/rmem_max 2> /dev/null || echo 0)
monitor_rows_needed=$frames
if [ "$rmem_max" -lt 4194304 ]; then
  monitor_rows_needed=$((frames * 95 / 100))
  echo "note: net.core.rmem_max is $rmem_max (< 4 MiB): the monitor must record 95 % of the frames, not all"
fi

# 0. The files.
if bash "$source/deploy/security/make-security.sh" --out "$tmp/security" > "$tmp/make.log" 2>&1 &&
  for id in plant controller monitor operator; do
    openssl verify -CAfile "$tmp/security/ca.pem" "$tmp/security/$id/cert.pem" > /dev/null || exit 1
  done &&
  openssl smime -verify -in "$tmp/security/permissions.p7s" -CAfile "$tmp/security/ca.pem" -out /dev/null 2> /dev/null &&
  ! bash "$source/deploy/security/make-security.sh" --out "$tmp/security" > /dev/null 2>&1; then
  pass "make-security.sh: CA, four identities, signed governance and permissions (and no overwrite without --force)"
else
  fail "make-security.sh"
  exit 1
fi

# 1. The secure system runs a lockstep scenario (and the operator sets a parameter), captured.
start_capture "$tmp/secure.pcap" || { echo "FAIL tcpdump does not start"; cat "$tmp/tcpdump.log"; exit 1; }
lockstep_scenario secure secure
if [ $plant_status -eq 0 ] && [ $controller_status -eq 0 ] && [ $param_status -eq 0 ] &&
  [ "$(json "$tmp/secure-plant.json" frames)" = $frames ] &&
  [ "$(json "$tmp/secure-plant.json" motor_frames)" = $frames ] &&
  [ "$(json "$tmp/secure-controller.json" answers)" = $frames ] && [ "$rows" -ge $monitor_rows_needed ]; then
  pass "secure lockstep scenario: $frames frames answered, the monitor recorded $rows, the operator's request answered"
else
  fail "secure lockstep scenario (plant $plant_status, controller $controller_status, param $param_status, rows $rows)"
fi
stop_capture

# 2. Realtime, with intruders.
timeout 60 "$controller" --name $robot --mode realtime --domain $domain --profile secure \
  --stats-json "$tmp/rt-controller.json" > "$tmp/rt-controller.log" 2>&1 &
c=$!
timeout 60 "$monitor" --robot $robot --domain $domain --out "$tmp/rt-monitor" --view none --no-figures \
  --idle-exit 20 --profile secure > "$tmp/rt-monitor.log" 2>&1 &
m=$!
timeout 60 "$plant" --robot wheeled --name $robot --mode realtime --wait-readers 2 --domain $domain \
  --profile secure > "$tmp/rt-plant.log" 2>&1 &
p=$!
for _ in $(seq 200); do grep -q "started: n = 2" "$tmp/rt-controller.log" && break; sleep 0.1; done
# Without certificates: a tap of the report and health, a reader of hk/sensors that would answer on
# hk/motors, and a writer of bad hk/sensors frames (the controller would count them as rejected).
HK_IDENTITY= "$tap" --watch 4 --domain $domain --profile udp > "$tmp/intruder-tap.log" 2>&1 &
t1=$!
mkdir -p "$tmp/empty"
HK_IDENTITY=operator "$tap" --watch 4 --domain $domain --profile secure > "$tmp/operator-tap.log" 2>&1 &
t2=$!
"$responder" --name $robot --timeout 4 --domain $domain --profile udp > "$tmp/intruder-responder.log" 2>&1
wait $t1
tap_status=$?
wait $t2
# After the responder: it would answer the injector's frames, which are as unprotected as it is.
"$injector" --name $robot --sensors 2 --motors 2 --watch 3 --domain $domain --profile udp \
  > "$tmp/intruder-injector.log" 2>&1
if [ $tap_status -eq 0 ] && ! grep -q "^reports $robot" "$tmp/intruder-tap.log" && ! grep -q "^health $robot" "$tmp/intruder-tap.log" &&
  grep -q "^answered 0 " "$tmp/intruder-responder.log" && grep -q "state samples 0," "$tmp/intruder-injector.log" &&
  grep -q "^reports $robot [1-9]" "$tmp/operator-tap.log" && grep -q "^health $robot [1-9]" "$tmp/operator-tap.log"; then
  pass "without certificates: no report, health, sensor or state sample received, no motor frame sent (the operator's tap got $(awk '/^reports/ { print $3 }' "$tmp/operator-tap.log") reports)"
else
  fail "participants without certificates"
fi
# Valid identities without the permission: the monitor writing hk/sensors, the plant writing hk/motors.
HK_IDENTITY=monitor "$injector" --name $robot --sensors 2 --motors 2 --watch 1 --domain $domain --profile secure \
  > "$tmp/monitor-injector.log" 2>&1
s1=$?
HK_IDENTITY=plant "$responder" --name $robot --timeout 1 --domain $domain --profile secure \
  > "$tmp/plant-responder.log" 2>&1
s2=$?
[ $s1 -ne 0 ] && [ $s2 -ne 0 ] && grep -q "not found in allow rule" "$tmp/monitor-injector.log" &&
  pass "the monitor's identity cannot write hk/sensors, the plant's cannot write hk/motors" ||
  fail "writers without permission (exits $s1 $s2)"
# The secure profile without the files: a clear refusal, naming the missing file.
HK_SECURITY_DIR=$tmp/empty "$param" $robot get eps_c --domain $domain --profile secure > "$tmp/no-files.log" 2>&1
s3=$?
[ $s3 -eq 1 ] && grep -q "no file $tmp/empty/ca.pem" "$tmp/no-files.log" &&
  pass "the secure profile without certificates: refused with \"$(head -c 90 "$tmp/no-files.log")...\"" ||
  fail "secure profile without files (exit $s3)"
# Parameters: only the operator.
"$param" $robot set eps_c 0.07 --domain $domain --profile secure > "$tmp/operator-set.log" 2>&1
r1=$?
HK_IDENTITY=monitor "$param" $robot set eps_c 0.3 --domain $domain --profile secure > "$tmp/monitor-set.log" 2>&1
r2=$?
"$param" $robot set eps_c 0.4 --timeout 3 --domain $domain --profile udp > "$tmp/intruder-set.log" 2>&1
r3=$?
"$param" $robot get eps_c --domain $domain --profile secure > "$tmp/operator-get.log" 2>&1
r4=$?
if [ $r1 -eq 0 ] && grep -q "applied" "$tmp/operator-set.log" && [ $r2 -ne 0 ] && [ $r3 -eq 3 ] && [ $r4 -eq 0 ] &&
  grep -Eq "^eps_c +0.07 " "$tmp/operator-get.log"; then
  pass "hk/params: the operator set eps_c = 0.07; the monitor's identity could not write, a participant without certificates got no answer; eps_c is still 0.07"
else
  fail "parameters (operator $r1, monitor $r2, intruder $r3, get $r4: $(cat "$tmp/operator-get.log"))"
fi
kill -TERM $p $c 2> /dev/null
wait $p $c
kill -TERM $m 2> /dev/null
wait $m
[ "$(json "$tmp/rt-controller.json" rejected_frames)" = 0 ] &&
  pass "the controller saw no injected frame (0 rejected)" || fail "injected frames reached the controller"

# 3. Plaintext: none in the secure capture; the same scenario on `udp` shows what the check finds.
read -r secure_names secure_params secure_bytes <<< "$(plaintext "$tmp/secure.pcap")"
start_capture "$tmp/plain.pcap" || { echo "FAIL tcpdump does not start"; exit 1; }
lockstep_scenario udp plain
stop_capture
read -r plain_names plain_params plain_bytes <<< "$(plaintext "$tmp/plain.pcap")"
if [ "$secure_bytes" -gt 100000 ] && [ "$secure_names" -eq 0 ] && [ "$secure_params" -eq 0 ] &&
  [ "$plain_names" -gt $frames ] && [ "$plain_params" -gt 0 ]; then
  pass "capture: $secure_bytes bytes of the secure run hold no robot or parameter name in plaintext; the udp run's $plain_bytes bytes hold the robot name $plain_names times and eps_c $plain_params times"
else
  fail "plaintext in the capture (secure: $secure_names names, $secure_params params in $secure_bytes bytes; udp: $plain_names, $plain_params)"
fi

finish "security"
