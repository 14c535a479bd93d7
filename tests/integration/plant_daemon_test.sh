#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# hk-plant as a real process over real DDS (loopback only), against a test peer that answers its
# sensor frames. Every process is bounded by --frames / --timeout and by `timeout`.
# Usage: plant_daemon_test.sh HK_PLANT RESPONDER
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -u
plant=$1
responder=$2
tmp=$(mktemp -d)
domain=$(hk_pick_domain 100 199)  # a domain of its own, apart from other tests running at once
cleanup() { kill $(jobs -p) 2> /dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
source "$(dirname "$0")/test_report.sh"

# 1. Lockstep: every sensor frame gets exactly one answer, and the wheels follow the commands.
timeout 60 "$plant" --robot wheeled --name lock --mode lockstep --frames 300 --domain $domain \
  --stats-json "$tmp/lock.json" > "$tmp/plant.log" 2>&1 &
plant_pid=$!
timeout 60 "$responder" --name lock --value 0.5 --frames 300 --domain $domain > "$tmp/resp.log" 2>&1
resp_code=$?
wait $plant_pid
plant_code=$?
if [ $plant_code -eq 0 ] && [ $resp_code -eq 0 ] &&
   [ "$(json "$tmp/lock.json" frames)" = 300 ] &&
   grep -q "answered 300 first 0 last 299 duplicates [0-9]* gaps 0" "$tmp/resp.log" &&
   awk '/answered/ { for (i = 1; i <= NF; i++) if ($i == "x") { x0 = $(i + 1); x1 = $(i + 2) } }
        END { exit !(x0 > 0.45 && x0 < 0.55 && x1 > 0.45 && x1 < 0.55) }' "$tmp/resp.log"; then
  pass "lockstep: 300 frames, each answered, wheel sensors at the commanded 0.5"
else
  fail "lockstep (plant exit $plant_code, responder exit $resp_code)"
fi
rm -f "$tmp"/*.log

# 1b. Two robots in one domain: each plant takes only the motor frames addressed to it.
timeout 60 "$plant" --robot wheeled --name alpha --mode lockstep --frames 100 --domain $domain \
  --stats-json "$tmp/alpha.json" > "$tmp/alpha.log" 2>&1 &
alpha_pid=$!
timeout 60 "$plant" --robot wheeled --name beta --mode realtime --frames 150 --domain $domain \
  --stats-json "$tmp/beta.json" > "$tmp/beta.log" 2>&1 &
beta_pid=$!
timeout 60 "$responder" --name alpha --frames 100 --domain $domain > "$tmp/resp.log" 2>&1
wait $alpha_pid $beta_pid
if [ "$(json "$tmp/alpha.json" frames)" = 100 ] && [ "$(json "$tmp/alpha.json" motor_frames)" = 100 ] &&
   [ "$(json "$tmp/beta.json" frames)" = 150 ] && [ "$(json "$tmp/beta.json" motor_frames)" = 0 ]; then
  pass "two robots in one domain: motor frames reach only the robot they name"
else
  fail "two robots in one domain"
fi
rm -f "$tmp"/*.log

# 2. Realtime: commands stop -> safe state, logged once; commands return -> resumed.
timeout 60 "$plant" --robot wheeled --name rt --mode realtime --frames 300 --domain $domain \
  --stats-json "$tmp/rt.json" > "$tmp/plant.log" 2>&1 &
plant_pid=$!
timeout 30 "$responder" --name rt --frames 100 --domain $domain > "$tmp/resp1.log" 2>&1
sleep 1
timeout 30 "$responder" --name rt --frames 60 --domain $domain > "$tmp/resp2.log" 2>&1
wait $plant_pid
misses=$(json "$tmp/rt.json" deadline_misses)
if [ "${misses:-0}" -ge 1 ] && [ "$misses" -le 3 ] && [ "$(json "$tmp/rt.json" safe_state_resumes)" -ge 1 ]; then
  pass "realtime: safe state when commands stop, resumed when they return"
else
  fail "realtime deadline handling"
fi
rm -f "$tmp"/*.log

# 3. Bad motor frames are rejected and counted.
timeout 60 "$plant" --robot sphere --name bad --mode lockstep --frames 20 --resend 0.05 \
  --domain $domain --stats-json "$tmp/bad.json" > "$tmp/plant.log" 2>&1 &
plant_pid=$!
timeout 10 "$responder" --name bad --bad --frames 1 --timeout 5 --domain $domain > "$tmp/resp.log" 2>&1
kill -TERM $plant_pid 2> /dev/null
wait $plant_pid
if [ "$(json "$tmp/bad.json" rejected)" -ge 1 ] && [ "$(json "$tmp/bad.json" motor_frames)" = 0 ]; then
  pass "NaN motor frames rejected and counted"
else
  fail "bad motor frames"
fi
rm -f "$tmp"/*.log

# 4. SIGTERM: clean exit with the summary line, no shared-memory files of its own left behind.
shm_before=$(ls /dev/shm 2> /dev/null | sort)
"$plant" --robot sphere --sensors ir --env basin --name term --frames 1500 --domain $domain \
  --stats-json "$tmp/term.json" > "$tmp/plant.log" 2>&1 &
plant_pid=$!
sleep 2
kill -TERM $plant_pid
wait $plant_pid
code=$?
shm_after=$(ls /dev/shm 2> /dev/null | sort)
new_shm=$(comm -13 <(echo "$shm_before") <(echo "$shm_after") | grep -c . || true)
if [ $code -eq 0 ] && [ "$(json "$tmp/term.json" frames)" -ge 1 ] &&
   [ "$(json "$tmp/term.json" frames)" -lt 1500 ] && [ "$new_shm" -eq 0 ]; then
  pass "SIGTERM: exit 0, its figures written, no stale /dev/shm files"
else
  fail "SIGTERM (exit $code, $new_shm new /dev/shm files)"
fi

# 5. A realtime plant without its controller says so every 10 s instead of staying silent; its
#    poses all reach the telemetry thread's writer (none dropped).
timeout 30 "$plant" --name alone --mode realtime --frames 560 --domain $domain \
  --stats-json "$tmp/alone.json" > "$tmp/alone.log" 2>&1
if [ "$(json "$tmp/alone.json" waiting_reports)" -ge 1 ] && [ "$(json "$tmp/alone.json" poses_dropped)" = 0 ] &&
   grep -q "still waiting for the controller of robot alone on domain $domain" "$tmp/alone.log"; then
  pass "a plant without its controller says every 10 s that it is still waiting"
else
  fail "plant waiting reports ($(json "$tmp/alone.json" waiting_reports))"
fi

# 5b. A lockstep plant whose controller never answers gives up after --answer-timeout, exit 1,
#     naming the robot whose controller is missing (a benchmark never waits for ever on it).
timeout 30 "$plant" --name orphan --mode lockstep --frames 50 --answer-timeout 2 --domain $domain \
  --stats-json "$tmp/orphan.json" > "$tmp/orphan.log" 2>&1
code=$?
if [ $code = 1 ] && [ "$(json "$tmp/orphan.json" gave_up_waiting)" = true ] &&
   grep -q "no answer to frame 0 from the controller of robot orphan on domain $domain for 2 s" "$tmp/orphan.log"; then
  pass "a lockstep plant without answers gives up after --answer-timeout (exit 1), naming the robot"
else
  fail "--answer-timeout (exit $code)"
fi

# 6. Bad command lines.
if ! "$plant" --robot tank > /dev/null 2>&1 && ! "$plant" --robot wheeled --sensors ir > "$tmp/x.log" 2>&1 &&
   grep -q "wheel velocities only" "$tmp/x.log" && ! "$plant" --profile nosuch > "$tmp/y.log" 2>&1 &&
   grep -q "no file" "$tmp/y.log"; then
  pass "bad flags, combinations and profiles are refused with the reason"
else
  fail "bad command lines"
fi

finish "plant daemon"
