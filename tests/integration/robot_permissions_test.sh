#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Per-robot authorisation with DDS Security: each robot's samples live in the partition named for
# it, and make-security.sh --robots a,b grants each robot's plant and controller that partition
# only. Robot b runs (plant-b and controller-b, picked by the daemons from their robot's name) with
# a monitor of every robot; then the identities of robot a, which are legitimate on the domain,
# try to speak for b:
#   1. plant-a cannot create a writer in b's partition (refused: the peer exits 2);
#   2. plant-a's frames keyed b, in its own partition, never reach b's controller (no rejected
#      frame, no foreign writer) and the monitor drops every one (counted: outside_partition);
#   3. controller-a cannot write motor commands in b's partition, and its commands keyed b in its
#      own partition never reach b's plant (it follows one writer, rejects nothing);
#   4. a controller started for b with controller-a's identity cannot read b's sensors (exits 1);
#   5. controller-a's state writer, matched in a's partition and moved to b's with set_qos (Fast DDS
#      does not check a local QoS change; the monitor keeps the match), is not taken for b's;
#   6. the operator limited to robot a (--operator-robots a) cannot set a parameter of b; b's
#      controller receives no request;
#   7. a fleet's identities (make-security.sh --fleet lab=fleet:3) run one plant and one controller
#      daemon for fleet-0..2, and cannot start a daemon for fleet:4; plant-a cannot start fleet:3.
# Usage: robot_permissions_test.sh BUILD_DIR SOURCE_DIR
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -u
build=$1
source=$2
source "$(dirname "$0")/binaries.sh"
domain=$(hk_pick_domain 140 179)
tmp=$(mktemp -d)
export HK_PROFILES_DIR=$source/deploy/profiles HK_SECURITY_DIR=$tmp/security
unset HK_IDENTITY
cleanup() {
  kill -9 $(jobs -p) 2> /dev/null
  [ -n "${HK_KEEP_TMP:-}" ] && echo "logs kept in $tmp" || rm -rf "$tmp"
}
trap cleanup EXIT
source "$(dirname "$0")/test_report.sh"

if bash "$source/deploy/security/make-security.sh" --out "$tmp/security" --robots a,b \
  --fleet lab=fleet:3 --operator-robots a > "$tmp/make.log" 2>&1 &&
  [ -f "$tmp/security/plant-b/cert.pem" ] && [ -f "$tmp/security/controller-a/cert.pem" ] &&
  [ -f "$tmp/security/plant.lab/cert.pem" ] && [ -f "$tmp/security/controller.lab/cert.pem" ] &&
  [ ! -e "$tmp/security/plant" ] && [ ! -e "$tmp/security/controller" ]; then
  pass "make-security.sh --robots a,b --fleet lab=fleet:3: plant-a, controller-a, plant-b, controller-b, plant.lab, controller.lab (no identity of every robot)"
else
  fail "make-security.sh --robots" "$tmp/make.log"
  exit 1
fi

# Robot b in realtime for 36 s (50 Hz), watched by a monitor of every robot; its controller runs
# until it is stopped, after the plant.
secure=(--profile secure --domain $domain)
timeout 60 "$monitor" --all "${secure[@]}" --out "$tmp/monitor" --view none --no-figures \
  --duration 40 > "$tmp/monitor.log" 2>&1 &
m=$!
timeout 60 "$controller" --name b --mode realtime --fresh \
  --checkpoint "$tmp/b.json" --stats-json "$tmp/controller-stats.json" "${secure[@]}" \
  > "$tmp/controller.log" 2>&1 &
c=$!
timeout 60 "$plant" --robot sphere --name b --mode realtime --frames 1800 "${secure[@]}" \
  --stats-json "$tmp/plant-stats.json" > "$tmp/plant.log" 2>&1 &
p=$!
sleep 5

HK_IDENTITY=plant-a timeout 30 "$adversary" --attack spoof-own --victim b --partition b --measure 0 \
  --seconds 2 --rate 200 "${secure[@]}" > "$tmp/a1.json" 2> "$tmp/a1.log"
a1=$?
[ $a1 -eq 2 ] && grep -q "partition 'b' (refused by the permissions of security identity 'plant-a'" "$tmp/a1.log" &&
  pass "plant-a cannot create a sensor writer in robot b's partition" ||
  fail "plant-a wrote in b's partition (exit $a1)" "$tmp/a1.log"

HK_IDENTITY=plant-a timeout 30 "$adversary" --attack spoof-own --victim b --partition a --measure 0 \
  --seconds 4 --rate 200 "${secure[@]}" > "$tmp/a2.json" 2> "$tmp/a2.log"
sent2=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["sent"])' "$tmp/a2.json" 2> /dev/null || echo 0)

HK_IDENTITY=controller-a timeout 30 "$adversary" --attack drive --victim b --partition b --measure 0 \
  --seconds 2 --rate 200 "${secure[@]}" > "$tmp/a3.json" 2> "$tmp/a3.log"
a3=$?
[ $a3 -eq 2 ] && grep -q "hk/motors in partition 'b' (refused by the permissions of security identity 'controller-a'" "$tmp/a3.log" &&
  pass "controller-a cannot create a motor writer in robot b's partition" ||
  fail "controller-a wrote motors in b's partition (exit $a3)" "$tmp/a3.log"

HK_IDENTITY=controller-a timeout 30 "$adversary" --attack drive --victim b --partition a --measure 0 \
  --seconds 4 --rate 200 "${secure[@]}" > "$tmp/a4.json" 2> "$tmp/a4.log"
sent4=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["sent"])' "$tmp/a4.json" 2> /dev/null || echo 0)

# controller-a's state writer, matched in partition a, moved to b's partition (set_qos): the
# monitor must not take its states keyed b for b's.
HK_IDENTITY=controller-a timeout 30 "$adversary" --attack move-partition --victim b --partition a \
  --measure 0 --seconds 3 "${secure[@]}" > "$tmp/a5.json" 2> "$tmp/a5.log"
sent5=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["sent"])' "$tmp/a5.json" 2> /dev/null || echo 0)

HK_IDENTITY=controller-a timeout 30 "$controller" --name b --mode realtime --steps 50 --fresh \
  --checkpoint "$tmp/stolen.json" "${secure[@]}" > "$tmp/stolen.log" 2>&1
stolen=$?
[ $stolen -ne 0 ] && grep -q "refused by the permissions of security identity 'controller-a'" "$tmp/stolen.log" &&
  pass "a controller for robot b with controller-a's identity cannot start (exit $stolen)" ||
  fail "a controller for b ran with controller-a's identity (exit $stolen)" "$tmp/stolen.log"

timeout 30 "$param" b set eps_c 0.5 "${secure[@]}" --timeout 3 > "$tmp/param-b.log" 2>&1
param_b=$?
[ $param_b -ne 0 ] && grep -q "partition 'b' (refused by the permissions of security identity 'operator'" "$tmp/param-b.log" &&
  pass "the operator limited to robot a cannot set a parameter of robot b (exit $param_b)" ||
  fail "the operator set a parameter of b (exit $param_b)" "$tmp/param-b.log"

wait $p
p_status=$?
sleep 0.5
kill -TERM $c
wait $c
c_status=$?
wait $m
cs="$tmp/controller-stats.json"
steps=$(json "$cs" steps)

[ $p_status -eq 0 ] && [ $c_status -eq 0 ] && [ "${steps:-0}" -ge 1500 ] &&
  [ "$(json "$cs" answers)" = "$steps" ] && [ "$(json "$cs" repeats)" = 0 ] &&
  [ "$(json "$cs" rejected_frames)" = 0 ] && [ "$(json "$cs" foreign_frames)" = 0 ] &&
  [ "$(json "$cs" parameter_requests)" = 0 ] &&
  pass "robot b's controller: $steps steps, each answered, none rejected: no frame of plant-a reached it ($sent2 sent), no parameter request" ||
  fail "robot b's controller (plant $p_status, controller $c_status)" "$tmp/controller.log"

[ "$sent4" -gt 0 ] && [ "$(json "$tmp/plant-stats.json" frames)" = 1800 ] &&
  [ "$(json "$tmp/plant-stats.json" rejected)" = 0 ] &&
  [ "$(json "$tmp/plant-stats.json" deadline_misses)" = 0 ] &&
  [ "$(json "$tmp/plant-stats.json" foreign_frames)" = 0 ] &&
  pass "robot b's plant: none of controller-a's $sent4 commands reached it, no safe state" ||
  fail "robot b's plant (controller-a sent $sent4)" "$tmp/plant.log"

outside=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["outside_partition"])' "$tmp/monitor/monitor.json" 2> /dev/null || echo 0)
robots=$(ls "$tmp/monitor" 2> /dev/null | grep -v '\.json$' | tr '\n' ' ')
# Most of them, not all: the frames and commands are best-effort, and under a loaded ctest some
# never reach the monitor (session 18: 2048 of 2179 counted under deploy/test.sh, 2150 of 2150
# alone). A monitor that admitted them would count none.
[ "$sent2" -gt 0 ] && [ "$sent5" -gt 0 ] && [ "$outside" -ge $(((sent2 + sent4 + sent5) * 9 / 10)) ] && [ "$robots" = "b " ] &&
  pass "the monitor of every robot dropped plant-a's $sent2 frames keyed b, controller-a's $sent4 commands and the $sent5 states of its writer moved to b's partition ($outside outside their partition); it recorded robot b only" ||
  fail "the monitor: $outside samples outside their partition of $sent2 + $sent4 + $sent5 sent; robots recorded: $robots" "$tmp/monitor.log"

# 7. A fleet's own identities (--fleet lab=fleet:3 grants fleet-0, fleet-1 and fleet-2): one
# plant daemon and one controller daemon run the three robots; the same identity cannot start a
# daemon for a robot outside its grant, nor can a robot's identity start its fleet.
HK_IDENTITY=plant.lab timeout 30 "$plant" --robot wheeled --robots fleet:4 "${secure[@]}" \
  --frames 50 > "$tmp/fleet-wide.log" 2>&1
wide=$?
HK_IDENTITY=plant-a timeout 30 "$plant" --robot wheeled --robots fleet:3 "${secure[@]}" \
  --frames 50 > "$tmp/fleet-stolen.log" 2>&1
stolen_fleet=$?
[ $wide -ne 0 ] && [ $wide -ne 124 ] && grep -q "fleet-3 partition not found in rule" "$tmp/fleet-wide.log" &&
  [ $stolen_fleet -ne 0 ] && [ $stolen_fleet -ne 124 ] &&
  grep -q "fleet-0 partition not found in rule" "$tmp/fleet-stolen.log" &&
  pass "plant.lab cannot start a plant of fleet:4 (exit $wide), nor plant-a one of fleet:3 (exit $stolen_fleet)" ||
  fail "a fleet plant beyond its grant (exits $wide, $stolen_fleet)" "$tmp/fleet-wide.log"
HK_IDENTITY=controller.lab timeout 60 "$controller" --robots fleet:3 --mode realtime --fresh \
  --idle-exit 10 "${secure[@]}" --stats-json "$tmp/fleet-controller.json" \
  > "$tmp/fleet-controller.log" 2>&1 &
fc=$!
HK_IDENTITY=plant.lab timeout 60 "$plant" --robot wheeled --robots fleet:3 --mode realtime \
  --frames 750 --wait-readers 1 "${secure[@]}" --stats-json "$tmp/fleet-plant.json" > "$tmp/fleet-plant.log" 2>&1
fp=$?
wait $fc
fc=$?
answered=$(python3 -c 'import json, sys
c = json.load(open(sys.argv[1]))
print(" ".join(str(r["answers"]) for r in c["per_robot"]))' "$tmp/fleet-controller.json" 2> /dev/null)
ok=1
[ $fp -eq 0 ] && [ $fc -eq 0 ] && [ "$(echo $answered | wc -w)" = 3 ] || ok=0
for a in $answered; do [ "$a" -ge 500 ] || ok=0; done
grep -q "DDS Security identity 'controller.lab'" "$tmp/fleet-controller.log" || ok=0
# Its fleet plant's sensor writer was charged once matched (writer_partitions.hpp), nothing refused.
matched=$(json "$tmp/fleet-controller.json" writers_matched_most)
[ "${matched:-0}" -ge 1 ] && [ "$(json "$tmp/fleet-controller.json" refused_writers)" = 0 ] || ok=0
[ $ok = 1 ] &&
  pass "a fleet plant (plant.lab) and a fleet controller (controller.lab) of fleet:3: answers $answered of 750 frames each; writers matched $matched, none refused" ||
  fail "the fleet with its identities (plant $fp, controller $fc, answers '$answered', writers matched '$matched', refused '$(json "$tmp/fleet-controller.json" refused_writers)')" "$tmp/fleet-controller.log"

finish "robot permissions"
