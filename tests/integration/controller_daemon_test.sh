#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# hk-controller with hk-plant as real processes over real DDS (loopback only). Every process is
# bounded (--steps / --frames / --idle-exit and timeout).
# Usage: controller_daemon_test.sh HK_PLANT HK_CONTROLLER HK_REPLAY HK_PARAM FRAME_INJECTOR
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -u
plant=$1
controller=$2
replay=$3
param=$4
injector=$5
tmp=$(mktemp -d)
domain=$(hk_pick_domain 20 99)
cleanup() { kill -9 $(jobs -p) 2> /dev/null; [ -n "${HK_KEEP_TMP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"; }
trap cleanup EXIT
source "$(dirname "$0")/test_report.sh"
params=(--c-init 0.1 --a-init 0.1 --init-random 0.02 --noise 0.02 --reg 0.001 --clip-c 0.01 --clip-a 0.1 --seed 5)

# 1. Lockstep, 2000 steps: every sensor seq gets exactly one answer; the run is deterministic; and
#    the daemon computes exactly hk-replay's reference step.
lockstep_run() {  # $1: run tag
  timeout 120 "$controller" --name L --mode lockstep --steps 2000 --domain $domain "${params[@]}" \
    --record-sensors "$tmp/sensors-$1.csv" --record-motors "$tmp/motors-$1.csv" \
    --stats-json "$tmp/c-$1.json" > "$tmp/c-$1.log" 2>&1 &
  local c=$!
  timeout 120 "$plant" --robot sphere --name L --mode lockstep --frames 2000 --noise 0.01 --seed 3 \
    --domain $domain --stats-json "$tmp/p-$1.json" > "$tmp/p-$1.log" 2>&1
  wait $c
}
lockstep_run a
lockstep_run b
if [ "$(json "$tmp/c-a.json" steps)" = 2000 ] && [ "$(json "$tmp/c-a.json" answers)" = 2000 ] &&
   [ "$(json "$tmp/p-a.json" frames)" = 2000 ] && [ "$(json "$tmp/p-a.json" motor_frames)" = 2000 ] &&
   [ "$(json "$tmp/p-a.json" rejected)" = 0 ] &&
   [ "$(wc -l < "$tmp/motors-a.csv")" -eq 2001 ]; then
  pass "lockstep: 2000 frames, each answered exactly once"
else
  fail "lockstep 2000 steps"
fi
if cmp -s "$tmp/motors-a.csv" "$tmp/motors-b.csv" && cmp -s "$tmp/sensors-a.csv" "$tmp/sensors-b.csv"; then
  pass "lockstep: two runs with the same seeds give identical sensor and motor sequences"
else
  fail "lockstep determinism"
fi
# The daemon's motor noise comes from the same seeded generator as hk-replay's.
"$replay" --motors 3 "${params[@]}" < "$tmp/sensors-a.csv" > "$tmp/replayed.csv" 2> "$tmp/replay.log"
if cmp -s "$tmp/replayed.csv" "$tmp/motors-a.csv"; then
  pass "the daemon's motors are bit-identical to hk-replay on the recorded sensors"
else
  fail "daemon vs hk-replay"
fi
rm -f "$tmp"/*.log

# 2. Two robots side by side in one domain: no crosstalk; clean exits leave no /dev/shm files.
shm_before=$(ls /dev/shm 2> /dev/null | sort)
for r in one two; do
  timeout 120 "$controller" --name $r --mode lockstep --steps 500 --domain $domain \
    --stats-json "$tmp/c-$r.json" > "$tmp/c-$r.log" 2>&1 &
  timeout 120 "$plant" --robot wheeled --name $r --mode lockstep --frames 500 --domain $domain \
    --stats-json "$tmp/p-$r.json" > "$tmp/p-$r.log" 2>&1 &
done
wait
clean=1
for r in one two; do
  for key in steps answers; do [ "$(json "$tmp/c-$r.json" $key)" = 500 ] || clean=0; done
  for key in rejected_frames foreign_frames; do [ "$(json "$tmp/c-$r.json" $key)" = 0 ] || clean=0; done
  # A repeat is the controller answering its own plant's resent frame (a frame unanswered for
  # --resend, as when the first frame goes out while discovery is still matching): never more
  # repeats than that plant resent.
  [ "$(json "$tmp/c-$r.json" repeats)" -le "$(json "$tmp/p-$r.json" resends)" ] || clean=0
  for key in frames motor_frames; do [ "$(json "$tmp/p-$r.json" $key)" = 500 ] || clean=0; done
  [ "$(json "$tmp/p-$r.json" rejected)" = 0 ] || clean=0
done
if [ $clean -eq 1 ]; then
  pass "two plant/controller pairs in one domain, no crosstalk"
else
  fail "two robots"
fi
new_shm=$(comm -13 <(echo "$shm_before") <(ls /dev/shm 2> /dev/null | sort) | grep -c . || true)
if [ "$new_shm" -eq 0 ]; then
  pass "four daemons exited cleanly and left no /dev/shm files"
else
  fail "$new_shm /dev/shm files left after clean exits"
fi
rm -f "$tmp"/*.log

# 3. kill -9 the plant: learning freezes; a new plant: learning resumes.
timeout 60 "$controller" --name K --mode realtime --rate 50 --domain $domain --idle-exit 20 \
  --stats-json "$tmp/k.json" > "$tmp/c.log" 2>&1 &
cpid=$!
"$plant" --name K --mode realtime --domain $domain --frames 3000 > "$tmp/p1.log" 2>&1 &
ppid=$!
sleep 2
kill -9 $ppid
sleep 1.5
# 5 s: the new plant must be discovered and followed first (under a loaded CI machine, 2 s
# were once not enough).
"$plant" --name K --mode realtime --domain $domain --frames 250 > "$tmp/p2.log" 2>&1
sleep 0.3
kill -TERM $cpid
wait $cpid
kcode=$?
froze=$(json "$tmp/k.json" deadline_misses)
back=$(( $(json "$tmp/k.json" learning_resumes) + $(json "$tmp/k.json" plant_restarts) ))
if [ $kcode -eq 0 ] && [ "${froze:-0}" -ge 1 ] && [ "$back" -ge 1 ]; then
  pass "kill -9 plant: learning freezes, resumes with a new plant"
else
  fail "kill -9 plant"
fi
rm -f "$tmp"/*.log

# 4. kill -9 the controller: the plant goes safe; a restarted controller resumes from its
#    checkpoint (same C) and the plant leaves the safe state.
"$plant" --name R --mode realtime --domain $domain --frames 1000 --stats-json "$tmp/p.json" \
  > "$tmp/p.log" 2>&1 &
ppid=$!
"$controller" --name R --mode realtime --rate 50 --domain $domain --checkpoint "$tmp/ck.json" \
  --checkpoint-every 25 > "$tmp/c1.log" 2>&1 &
cpid=$!
sleep 3
kill -9 $cpid
wait $cpid 2> /dev/null
sleep 0.5
cp "$tmp/ck.json" "$tmp/ck-before.json"
# What a kill -9 in the middle of a checkpoint write leaves (the killed controller's temporary).
echo '{"C": [' > "$tmp/ck.json.tmp.$cpid"
timeout 30 "$controller" --name R --mode realtime --rate 50 --domain $domain --checkpoint "$tmp/ck.json" \
  --steps 50 --learn-controller 0 --learn-model 0 --idle-exit 10 --state-every 0 \
  --stats-json "$tmp/c2.json" > "$tmp/c2.log" 2>&1
# The restarted controller runs 50 steps with learning off, so the C and A it saves at exit must
# be those of the checkpoint it resumed from.
same_c=$(/usr/bin/python3 -c "import json,sys; a=json.load(open('$tmp/ck-before.json')); b=json.load(open('$tmp/ck.json')); print(int(a['C']==b['C'] and a['A']==b['A'] and b['step']==a['step']+50))")
kill -TERM $ppid
wait $ppid
# After the kill the plant goes safe, and the restarted controller brings it back (a resume counts
# only a return from the safe state after a controller had answered).
if [ "$(json "$tmp/p.json" deadline_misses)" -ge 1 ] && [ "$(json "$tmp/p.json" safe_state_resumes)" -ge 1 ] &&
   [ "$(json "$tmp/c2.json" resumed_from_step)" -ge 25 ] && [ "$same_c" = "1" ] &&
   [ ! -e "$tmp/ck.json.tmp.$cpid" ] && [ "$(json "$tmp/c2.json" orphaned_temporaries_removed)" = 1 ]; then
  pass "kill -9 controller: plant safe, restart removes the dead writer's temporary and resumes from the checkpoint (same C), plant resumes"
else
  echo "same_c=$same_c"
  fail "kill -9 controller"
fi
rm -f "$tmp"/*.log

# 5. Bad sensor frames and bad parameter requests: rejected, counted, never in the state.
timeout 60 "$controller" --name B --mode realtime --rate 50 --domain $domain --state-every 5 \
  --idle-exit 5 --stats-json "$tmp/b.json" > "$tmp/c.log" 2>&1 &
cpid=$!
timeout 60 "$plant" --name B --mode realtime --domain $domain --frames 400 > "$tmp/p.log" 2>&1 &
sleep 1
timeout 30 "$injector" --name B --sensors 3 --motors 3 --watch 2 --domain $domain > "$tmp/i.log" 2>&1
inj=$?
"$param" B set eps_c nan --domain $domain > "$tmp/r1.log" 2>&1; r1=$?
"$param" B set eps_c 100 --domain $domain > "$tmp/r2.log" 2>&1; r2=$?
"$param" B set no_such 1 --domain $domain > "$tmp/r3.log" 2>&1; r3=$?
"$param" B set h 0.1 --domain $domain > "$tmp/r4.log" 2>&1; r4=$?
"$param" B set eps-c 0.05 --domain $domain > "$tmp/r5.log" 2>&1; r5=$?
wait
if [ $inj -eq 0 ] && grep -q "non-finite 0" "$tmp/i.log" &&
   [ "$(json "$tmp/b.json" rejected_other_wire_version)" -ge 1 ] &&
   [ $r1 -eq 1 ] && grep -q "not a number" "$tmp/r1.log" &&
   [ $r2 -eq 1 ] && grep -q "out of range" "$tmp/r2.log" &&
   [ $r3 -eq 1 ] && grep -q "unknown name" "$tmp/r3.log" &&
   [ $r4 -eq 1 ] && grep -q "wrong shape" "$tmp/r4.log" &&
   [ $r5 -eq 0 ] && grep -q "applied" "$tmp/r5.log" &&
   [ "$(json "$tmp/b.json" rejected_frames)" -gt "$(json "$tmp/b.json" rejected_other_wire_version)" ]; then
  pass "bad frames (another wire version among them) and bad requests rejected with the right status; state stays finite; eps-c as eps_c"
else
  fail "bad frames and requests (injector $inj, param $r1 $r2 $r3 $r4 $r5)"
fi

# 6. Issue 12: a final checkpoint that cannot be written is an error (exit 1), not exit 0; and a
#    --config file with what crashed CLI11's reader is refused with the line.
timeout 60 "$controller" --name K --mode lockstep --steps 50 --domain $domain \
  --checkpoint "$tmp/no-such-dir/ck.json" --checkpoint-every 0 --stats-json "$tmp/k-stats.json" \
  > "$tmp/k.log" 2>&1 &
k=$!
timeout 60 "$plant" --robot sphere --name K --mode lockstep --frames 50 --domain $domain \
  > /dev/null 2>&1
wait $k
kc=$?
printf 'eps-c = 0.05\nrate =[ 0\n' > "$tmp/bad.toml"
"$controller" --config "$tmp/bad.toml" > "$tmp/cfg.log" 2>&1
cc=$?
if [ $kc -eq 1 ] && [ "$(json "$tmp/k-stats.json" final_checkpoint)" = failed ] &&
   [ $cc -eq 2 ] && grep -q "bad.toml line 2" "$tmp/cfg.log"; then
  pass "a failed final checkpoint exits 1; a hostile --config file is refused with its line"
else
  fail "final checkpoint exit $kc, bad config exit $cc"
fi

# 7. Two plants and two controllers for one robot: each daemon reports the second one of the other
#    role from its matched writers (in its stats; in its log, rate-limited), and each still
#    follows one.
for k in 1 2; do
  timeout 30 "$controller" --name DUP --mode realtime --rate 50 --domain $domain --idle-exit 2 \
    --state-every 0 --stats-json "$tmp/dup-c$k.json" > "$tmp/dup-c$k.log" 2>&1 &
  timeout 30 "$plant" --name DUP --mode realtime --domain $domain --frames 200 \
    --stats-json "$tmp/dup-p$k.json" > "$tmp/dup-p$k.log" 2>&1 &
done
wait
reported=0
for k in 1 2; do
  [ "$(json "$tmp/dup-c$k.json" other_plants)" = 1 ] &&
    [ "$(json "$tmp/dup-p$k.json" other_controllers)" = 1 ] &&
    reported=$((reported + 1))
done
if [ $reported -eq 2 ]; then
  pass "two plants and two controllers of one robot: each daemon reports the second of the other role"
else
  fail "duplicate plants and controllers not reported"
fi
rm -f "$tmp"/dup-*.log

# 8. A controller without its plant says so every 10 s instead of staying silent.
timeout 30 "$controller" --name WAIT --mode realtime --domain $domain --idle-exit 11 \
  --stats-json "$tmp/wait.json" > "$tmp/wait.log" 2>&1
if [ "$(json "$tmp/wait.json" waiting_reports)" -ge 1 ] &&
   grep -q "still waiting for the plant of robot WAIT on domain $domain" "$tmp/wait.log"; then
  pass "a controller without its plant says every 10 s that it is still waiting"
else
  fail "no 'still waiting' line"
fi

finish "controller daemon"
