#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 16: a fleet over real DDS (loopback only): one hk-plant --robots and one hk-controller
# --robots serving many robots, and what one robot's faults, peers and parameters do to the
# others: nothing. Every process is bounded by its own --frames / --steps and by `timeout`.
#   1. fleet plant (fleet-0..2) and a single plant (fleet-3) against one fleet controller: every
#      robot is answered, each by its own learning state, with one participant per daemon
#   2. fleet-3's plant is stalled (SIGSTOP) and then killed: its learning freezes, the others keep
#      their rate and never freeze
#   3. bad frames for fleet-1 are rejected for fleet-1 alone
#   4. a parameter set for fleet-2 applies to fleet-2 alone
#   5. one checkpoint per robot, and the next start resumes each robot from its own; an
#      unreadable one stops the start, naming its robot
#   6. lockstep: a fleet runs the same twice, and each robot computes what it computes alone; a
#      robot whose controller is missing leaves the run after --answer-timeout, the others go on
# Usage: fleet_test.sh BUILD_DIR
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -u
build=$1
source "$(dirname "$0")/binaries.sh"
tmp=$(mktemp -d)
domain=$(hk_pick_domain 100 199)
cleanup() { kill -CONT $(jobs -p) 2> /dev/null; kill $(jobs -p) 2> /dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
source "$(dirname "$0")/test_report.sh"
robot_json() {  # FILE ROBOT KEY: a robot's figure from a fleet's per_robot list
  python3 -c 'import json, sys
for r in json.load(open(sys.argv[1])).get("per_robot", []):
    if r["name"] == sys.argv[2]:
        v = r.get(sys.argv[3], "")
        print(str(v).lower() if isinstance(v, bool) else v)' "$1" "$2" "$3" 2> /dev/null
}

# The fleet plant runs 45 s at 50 Hz; fleet-3's plant is stalled at 10 s for 5 s, and killed at
# about 30 s. Deadlines of 0.5 s on both sides (not five periods): a machine that stalls every
# daemon for 100 ms (this VM does, now and then) is not a fault of one robot.
timeout 90 "$controller" --robots fleet:4 --domain $domain --rate 50 --idle-exit 5 --fresh \
  --sensor-deadline 0.5 \
  --checkpoint-dir "$tmp/checkpoints" --checkpoint-every 500 \
  --stats-json "$tmp/controller.json" > "$tmp/controller.log" 2>&1 &
controller_pid=$!
mkdir -p "$tmp/checkpoints"
timeout 90 "$plant" --robot sphere --robots fleet-0,fleet-1,fleet-2 --domain $domain \
  --motor-deadline 0.5 --frames 2250 --stats-json "$tmp/plant.json" > "$tmp/plant.log" 2>&1 &
plant_pid=$!
# Not under `timeout`: the signals must reach the plant itself (--frames ends it).
"$plant" --robot sphere --name fleet-3 --domain $domain --motor-deadline 0.5 --frames 2250 \
  > "$tmp/plant3.log" 2>&1 &
plant3_pid=$!
sleep 10
kill -STOP $plant3_pid
sleep 5
kill -CONT $plant3_pid
sleep 3
"$injector" --name fleet-1 --sensors 3 --motors 3 --watch 2 --domain $domain \
  > "$tmp/injector.log" 2>&1
injector_code=$?
"$param" fleet-2 set eps_c 0.05 --domain $domain > "$tmp/set.log" 2>&1
set_code=$?
"$param" fleet-2 get eps_c --domain $domain > "$tmp/get2.log" 2>&1
"$param" fleet-1 get eps_c --domain $domain > "$tmp/get1.log" 2>&1
sleep 4
kill -9 $plant3_pid
wait $plant_pid
plant_code=$?
wait $controller_pid
controller_code=$?

# 1. The plant's and the controller's loops both run at 50 Hz. The controller moves its ticks
# half a period after the first frames it gets, here those of one of the two plants; the other
# plant's robots keep the phase they started with, where a frame landing just after a tick is
# taken a period late and the one before it lost: 80 to 100 % of their frames (81 to 99.6 %
# measured before the controller followed any phase).
steps_ok=1
for r in fleet-0 fleet-1 fleet-2; do
  s=$(robot_json "$tmp/controller.json" $r steps)
  [ -n "$s" ] && [ "$s" -ge 1500 ] || steps_ok=0
done
if [ $controller_code -eq 0 ] && [ $plant_code -eq 0 ] && [ $steps_ok -eq 1 ] &&
   [ "$(json "$tmp/plant.json" robots)" = 3 ] && [ "$(json "$tmp/controller.json" robots)" = 4 ] &&
   [ "$(json "$tmp/controller.json" failed_writes)" = 0 ] &&
   [ "$(json "$tmp/plant.json" failed_writes)" = 0 ]; then
  pass "one fleet controller answers a fleet plant's three robots and a single plant's robot"
else
  fail "fleet run (controller exit $controller_code, plant exit $plant_code, steps of 0-2 at least 1500 of 2250: $steps_ok)"
fi
# 2.
# The others freeze once, at the end, when the fleet plant stops before the controller; they
# never resume (never froze before), and the fleet plant never missed their motor frames.
frozen_others=0
for r in fleet-0 fleet-1 fleet-2; do
  f=$(robot_json "$tmp/controller.json" $r deadline_misses)
  g=$(robot_json "$tmp/controller.json" $r learning_resumes)
  [ "$f" = 1 ] && [ "$g" = 0 ] || frozen_others=$((frozen_others + 1))
  m=$(robot_json "$tmp/plant.json" $r deadline_misses)
  [ "$m" = 0 ] || frozen_others=$((frozen_others + 1))
  echo "  $r: controller misses $f, resumes $g; plant misses $m"
done
misses3=$(robot_json "$tmp/controller.json" fleet-3 deadline_misses)
resumes3=$(robot_json "$tmp/controller.json" fleet-3 learning_resumes)
if [ $frozen_others -eq 0 ] && [ -n "$misses3" ] && [ "$misses3" -ge 2 ] && [ "$resumes3" -ge 1 ]; then
  pass "fleet-3's plant stalled and killed: its learning froze ($misses3 times, resumed $resumes3), the other robots never missed a deadline"
else
  fail "isolation of a stalled plant (others' misses: $frozen_others; fleet-3: $misses3 misses, $resumes3 resumes)"
fi
# 3.
bad1=$(robot_json "$tmp/controller.json" fleet-1 rejected_frames)
bad_others=0
for r in fleet-0 fleet-2 fleet-3; do
  b=$(robot_json "$tmp/controller.json" $r rejected_frames)
  [ "$b" = 0 ] || bad_others=$((bad_others + 1))
done
if [ $injector_code -eq 0 ] && [ -n "$bad1" ] && [ "$bad1" -ge 25 ] && [ $bad_others -eq 0 ]; then
  pass "bad frames for fleet-1 rejected for it alone ($bad1), its state stayed finite"
else
  fail "bad frames for one robot (injector exit $injector_code, fleet-1 rejected $bad1, others with rejections $bad_others)"
fi
# 4.
if [ $set_code -eq 0 ] && grep -q "0.05" "$tmp/get2.log" && grep -q "0.1" "$tmp/get1.log" &&
   ! grep -q "0.05" "$tmp/get1.log" &&
   [ "$(robot_json "$tmp/controller.json" fleet-2 parameter_requests)" -ge 2 ] &&
   [ "$(robot_json "$tmp/controller.json" fleet-0 parameter_requests)" = 0 ]; then
  pass "eps_c set for fleet-2 applies to fleet-2 alone ($(tr -d '\n' < "$tmp/get2.log"); fleet-1: $(tr -d '\n' < "$tmp/get1.log"))"
else
  fail "a parameter of one robot"
fi
# 5.
files=$(ls "$tmp/checkpoints" | tr '\n' ' ')
timeout 60 "$controller" --robots fleet:4 --domain $domain --rate 50 --idle-exit 3 \
  --checkpoint-dir "$tmp/checkpoints" --stats-json "$tmp/again.json" > "$tmp/again.log" 2>&1
resumed_ok=1
for r in fleet-0 fleet-1 fleet-2 fleet-3; do
  s=$(robot_json "$tmp/again.json" $r resumed_from_step)
  [ -n "$s" ] && [ "$s" -gt 0 ] || resumed_ok=0
done
step3=$(robot_json "$tmp/again.json" fleet-3 resumed_from_step)
step0=$(robot_json "$tmp/again.json" fleet-0 resumed_from_step)
if [ "$files" = "fleet-0.json fleet-1.json fleet-2.json fleet-3.json " ] && [ $resumed_ok -eq 1 ] &&
   [ "$step3" -lt "$step0" ]; then
  pass "one checkpoint per robot; each resumes from its own (fleet-0 at step $step0, fleet-3 at $step3)"
else
  fail "checkpoints per robot (files: $files; resumed: $resumed_ok, $step0, $step3)"
fi
# A checkpoint that cannot be read stops the start, naming its robot, and is left as it was.
printf '{"C": [1, 2' > "$tmp/checkpoints/fleet-2.json"
timeout 30 "$controller" --robots fleet:4 --domain $domain --idle-exit 1 \
  --checkpoint-dir "$tmp/checkpoints" > "$tmp/corrupt.log" 2>&1
corrupt_code=$?
if [ $corrupt_code -ne 0 ] && [ $corrupt_code -ne 124 ] &&
   grep -q "robot fleet-2: checkpoint '.*fleet-2.json'" "$tmp/corrupt.log" &&
   [ "$(cat "$tmp/checkpoints/fleet-2.json")" = '{"C": [1, 2' ]; then
  pass "a fleet with one unreadable checkpoint does not start (exit $corrupt_code), names fleet-2 and keeps its file"
else
  fail "an unreadable checkpoint in a fleet (exit $corrupt_code)" "$tmp/corrupt.log"
fi
# 6. Lockstep fleets: the plant steps its robots once each has its answer. Robot i's sensor
# noise comes from --seed + i; the controller's noise seed is the same for every robot.
lockstep_fleet() {  # DIR: fleet:3 with sensor noise, 300 frames, final checkpoints in DIR
  mkdir -p "$1"
  timeout 60 "$controller" --robots fleet:3 --mode lockstep --domain $domain --steps 300 --fresh \
    --checkpoint-dir "$1" > "$1/controller.log" 2>&1 &
  timeout 60 "$plant" --robot wheeled --robots fleet:3 --mode lockstep --domain $domain \
    --frames 300 --seed 7 --noise 0.02 > "$1/plant.log" 2>&1
  local code=$?
  wait
  return $code
}
lockstep_fleet "$tmp/lock-a" && lockstep_fleet "$tmp/lock-b"
fleet_codes=$?
mkdir -p "$tmp/lock-one"
timeout 60 "$controller" --name fleet-1 --mode lockstep --domain $domain --steps 300 --fresh \
  --checkpoint "$tmp/lock-one/fleet-1.json" > "$tmp/lock-one/controller.log" 2>&1 &
timeout 60 "$plant" --robot wheeled --name fleet-1 --mode lockstep --domain $domain --frames 300 \
  --seed 8 --noise 0.02 > "$tmp/lock-one/plant.log" 2>&1
one_code=$?
wait
same=1
for r in fleet-0 fleet-1 fleet-2; do
  [ -s "$tmp/lock-a/$r.json" ] && cmp -s "$tmp/lock-a/$r.json" "$tmp/lock-b/$r.json" || same=0
done
if [ $fleet_codes -eq 0 ] && [ $one_code -eq 0 ] && [ $same -eq 1 ] &&
   ! cmp -s "$tmp/lock-a/fleet-0.json" "$tmp/lock-a/fleet-1.json" &&
   cmp -s "$tmp/lock-a/fleet-1.json" "$tmp/lock-one/fleet-1.json"; then
  pass "lockstep fleet: two runs give the same learnt state per robot, the robots differ, and fleet-1 learns in the fleet exactly what it learns alone"
else
  fail "lockstep fleet determinism (exits $fleet_codes, $one_code; same $same)" "$tmp/lock-a/plant.log"
fi
timeout 60 "$controller" --robots fleet-0,fleet-1 --mode lockstep --domain $domain --steps 300 \
  --fresh > "$tmp/retire-controller.log" 2>&1 &
timeout 60 "$plant" --robot wheeled --robots fleet:3 --mode lockstep --domain $domain \
  --frames 300 --answer-timeout 2 --wait-readers 1 --stats-json "$tmp/retire.json" \
  > "$tmp/retire.log" 2>&1
retire_code=$?
wait
if [ $retire_code -eq 1 ] && [ "$(robot_json "$tmp/retire.json" fleet-2 retired)" = true ] &&
   [ "$(robot_json "$tmp/retire.json" fleet-0 motor_frames)" = 300 ] &&
   [ "$(robot_json "$tmp/retire.json" fleet-1 motor_frames)" = 300 ] &&
   [ "$(robot_json "$tmp/retire.json" fleet-2 motor_frames)" = 0 ] &&
   grep -q "robot fleet-2 .*giving up (--answer-timeout); the other robots go on" "$tmp/retire.log"; then
  pass "lockstep fleet without fleet-2's controller: fleet-2 leaves the run after 2 s, fleet-0 and fleet-1 get all 300 answers, exit 1"
else
  fail "a lockstep robot without its controller (exit $retire_code)" "$tmp/retire.log"
fi
finish "fleet"
