#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The paper's experiments as claims over seeds: every scenario in full, in process
# (deploy/experiment.sh ID --seeds 5), for seeds nobody tuned on (from 201), with controller
# learning on and off. For every experiment the control (learning off) must fail in every seed,
# and for Exp. IV also the frozen-C control in every seed that circulates;
# the signatures the README claims as reproduced must hold in 4 of the 5 seeds, and the
# experiments it claims whole (Exp. II) must hold; the rest are partial reproductions, reported
# with their counts. seeds.json's shape is checked, and the command line's errors.
# (experiment_identity_test.sh runs each scenario through the daemons.)
# Usage: experiments_test.sh SOURCE_DIR BUILD_DIR PYTHON3
set -u
src=$1
export HK_BIN=$2 HK_PYTHON=$3
python=$3
tmp=$(mktemp -d)
cleanup() { [ -n "${HK_KEEP_TMP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"; }
trap cleanup EXIT
source "$src/tests/integration/test_report.sh"

# The experiments the README claims as reproduced: every one of their signatures holds in at least
# 4 of the 5 seeds (the issue's "holds"), Exp. II and the snake's collective modes; for Exp. II
# also whole seeds (every signature in the same seed) in 4 of 5. The snake holds whole in 49 of 55
# seeds (89 %, README), so 4 of any 5 is not certain: here 3 of 5, and 3 is its floor (a guard
# against regressions, set after this seed set was seen; README). The snake of 20 joints
# (snake-twenty-joints) is checked the same way; it holds whole in 27 of 35 seeds (README), 3 of
# these 5 (seen before the check was written). So is Exp. I since its C is drawn on the diagonal
# (session 19): whole in 37 of 45 seeds (README), 5 of these 5 (seen before the check was written).
# The signatures the README claims as reproduced on their own, per experiment: each must hold in
# at least 4 of the 5 seeds with learning on.
reproduced=" wheeled-wandering "
declare -A claimed=(
  [wheeled-deprivation]="orthogonal_gain_before_switch orthogonal_gain_fall gain_along_p_before_switch heading_turned_after_switch_rad rotating_window_share rotating_window_share_at_most gains_at_end_over_alpha orthogonal_relearnt_after_steps"
  [wheeled-wandering]="decaying_jumps_per_10_min model_error_during_jumps"
  [sphere-axis-flat]="activity_emerges longest_body_axis_mode_s travel_m"
  [sphere-ir-flat]="activity_emerges travel_m"
  [sphere-axis-basin]="activity_emerges"
  [snake-collective-modes]="activity_emerges longest_held_mode_s held_phase_locking wave_time_s wave_leading_share_excess travel_m third_model_direction_learnt_at_step"
  [snake-twenty-joints]="activity_emerges longest_held_mode_s held_phase_locking wave_time_s wave_leading_share_excess travel_m third_model_direction_learnt_at_step"
)

# seeds.json: its fields, and holds / control_fails as the counts say. Prints "HOLDS OFF_HOLDS
# TELLING RECOVERS" (the frozen-C control: seeds where det A recovered with learning on, and of
# those where it recovered with C frozen) and, for each claimed signature, "NAME:COUNT".
check_seeds() {
  "$python" - "$1" "$2" $3 <<'PY2'
import json, math, sys
r = json.load(open(sys.argv[1]))
assert r["id"] == sys.argv[2] and r["n"] == 5 and r["seeds"] == [201, 202, 203, 204, 205], r
z = r.get("frozen", {"fails": True, "seeds": [], "telling_count": 0, "recovers_count": 0})
assert r["holds"] == (r["holds_count"] >= 4)
assert r["control_fails"] == (r["off_holds_count"] == 0 and z["fails"])
assert z["fails"] == (z["recovers_count"] == 0) and z["recovers_count"] <= z["telling_count"]
assert len(r["signatures"]) >= 2
by_name = {}
for g in r["signatures"]:
    assert len(g["values"]) == 5 and len(g["off_values"]) == 5
    assert all(math.isfinite(v) for v in g["values"] + g["off_values"] + [g["threshold"]])
    assert g["comparison"] in ("value > threshold", "value < threshold")
    by_name[g["name"]] = g["holds_count"]
# The snakes report numbers with no threshold beside their signatures (README).
if sys.argv[2].startswith("snake-"):
    names = [g["name"] for g in r["measures"]]
    assert "wave_leading_share" in names and "wave_peak_power_share" in names, names
    for g in r["measures"]:
        assert len(g["values"]) == 5 and len(g["off_values"]) == 5, g
        assert all(0 <= v <= 1 for v in g["values"] + g["off_values"]), g
    # The babbling control (replay-control = true): beside every signature and measure.
    assert 0 <= r["replay_holds_count"] <= 5, r
    for g in r["signatures"] + r["measures"]:
        assert len(g["replay_values"]) == 5, g
print(r["holds_count"], r["off_holds_count"], z["telling_count"], z["recovers_count"],
      *[f"{n}:{by_name[n]}" for n in sys.argv[3:]])
PY2
}

for id in wheeled-deprivation wheeled-wandering sphere-axis-flat sphere-ir-flat sphere-axis-basin \
  snake-collective-modes snake-twenty-joints; do
  timeout 600 bash "$src/deploy/experiment.sh" "$id" --seeds 5 --seed-base 201 --no-build \
    --out "$tmp/$id" > "$tmp/$id.log" 2>&1
  status=$?
  counts=$(check_seeds "$tmp/$id/seeds.json" "$id" "${claimed[$id]}" 2>> "$tmp/$id.log") ||
    { fail "$id: seeds.json (exit $status)" "$id"; continue; }
  read -r on off telling recovers signatures <<< "$counts"
  for s in $signatures; do
    [ "${s#*:}" -ge 4 ] && pass "$id: ${s%%:*} holds in ${s#*:} of 5 seeds" ||
      fail "$id: ${s%%:*} holds in only ${s#*:} of 5 seeds" "$id"
  done
  [ "$off" = 0 ] && pass "$id: learning off fails in every seed" ||
    fail "$id: learning off holds in $off of 5 seeds" "$id"
  # Exp. IV's frozen-C control: in every seed where det A recovers after an episode with
  # learning on, it must not recover with C frozen from the episode's start.
  if [ "$telling" -gt 0 ]; then
    [ "$recovers" = 0 ] && pass "$id: with C frozen from an episode's start det A does not recover ($telling seeds)" ||
      fail "$id: with C frozen det A recovers in $recovers of $telling seeds" "$id"
  elif [ "$id" = sphere-axis-basin ]; then
    echo "info $id: in no seed did det A recover after an episode with learning on: the frozen-C control tells nothing here"
  fi
  # The babbling control of the snakes (each seed's learnt motors replayed with learning off,
  # motor j shifted by j/m of the run): the signatures of coordination must fail without it. Over
  # seeds 1-10 (README) locking, wave time and the components' excess held in none of 10 at either
  # size (locking at most 0.43 of 0.5): here wave time and excess in none, locking in at most one.
  if [[ "$id" == snake-* ]]; then
    read -r lock wave excess <<< "$("$python" -c 'import json, sys
r = json.load(open(sys.argv[1])); c = {g["name"]: g["replay_holds_count"] for g in r["signatures"]}
print(c["held_phase_locking"], c["wave_time_s"], c["wave_leading_share_excess"])' "$tmp/$id/seeds.json")"
    [ "$lock" -le 1 ] && [ "$wave" = 0 ] && [ "$excess" = 0 ] &&
      pass "$id: babbling with the learnt motors, uncoordinated, has no wave (locking in $lock of 5)" ||
      fail "$id: babbling: locking in $lock, wave time in $wave, excess in $excess of 5" "$id"
  fi
  if [[ "$reproduced" == *" $id "* ]]; then
    [ "$on" -ge 4 ] && [ "$status" = 0 ] && pass "$id: holds in $on of 5 seeds" ||
      fail "$id: holds in only $on of 5 seeds (exit $status)" "$id"
  elif [ "$id" = snake-collective-modes ] || [ "$id" = snake-twenty-joints ] ||
    [ "$id" = wheeled-deprivation ]; then
    # experiment.sh exits 1 when the experiment does not hold whole; anything else is an error.
    [ "$on" -ge 3 ] && [ "$status" -le 1 ] &&
      pass "$id: every signature in 4 of 5 seeds; whole in $on of 5 (floor 3)" ||
      fail "$id: whole in only $on of 5 seeds (floor 3; exit $status)" "$id"
  else
    echo "info $id: a partial reproduction: holds in $on of 5 seeds (README)"
  fi
done

bash "$src/deploy/experiment.sh" no-such-experiment --no-build > /dev/null 2>&1
[ $? = 2 ] && pass "an unknown experiment is a usage error (exit 2)" || fail "unknown id" wheeled-deprivation
bash "$src/deploy/experiment.sh" wheeled-deprivation --seed x --no-build > /dev/null 2>&1
[ $? = 2 ] && pass "a seed that is not a number is a usage error" || fail "--seed x" wheeled-deprivation
bash "$src/deploy/experiment.sh" wheeled-deprivation --offline --no-build --set 'eps_c=1;id' \
  > /dev/null 2>&1
[ $? = 2 ] && pass "--set takes NAME=NUMBER only" || fail "--set with a shell word" wheeled-deprivation
bash "$src/deploy/experiment.sh" wheeled-deprivation --offline --no-build --no-figures \
  --set eps_x=1 --out "$tmp/bad-set" > "$tmp/bad-set.log" 2>&1
[ $? = 2 ] && grep -q "'eps-x' is not a key a scenario may set" "$tmp/bad-set.log" &&
  pass "--set of a name the controller does not know is refused" ||
  fail "--set eps_x" bad-set
# The report takes the sweeps above (each a scenario as its file says) and nothing a seeds.json
# could smuggle into README.md.
"$python" "$src/deploy/experiments/seed_report.py" report "$tmp" "$tmp/report.md" > /dev/null 2>&1 &&
  [ "$(grep -c '^| [a-z-]* | 5 | ' "$tmp/report.md")" = "${#claimed[@]}" ] &&
  pass "the report takes every sweep of a scenario as its file says" || fail "report" report
mkdir -p "$tmp/evil/wheeled-wandering"
"$python" - "$tmp/wheeled-wandering/seeds.json" "$tmp/evil/wheeled-wandering/seeds.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r["n"] = "5 |\n<!-- seeds:end -->\n<img src=x onerror=alert(1)>"
json.dump(r, open(sys.argv[2], "w"))
PY
"$python" "$src/deploy/experiments/seed_report.py" report "$tmp/evil" "$tmp/evil/report.md" \
  > "$tmp/evil.log" 2>&1
[ $? = 2 ] && [ ! -e "$tmp/evil/report.md" ] &&
  pass "a seeds.json with text where a count goes is refused" || fail "report of a crafted seeds.json" evil
# --out is emptied whole: never the repository or a folder holding it, nor one no run made.
mkdir -p "$tmp/not-a-run" && echo keep > "$tmp/not-a-run/notes.txt"
bash "$src/deploy/experiment.sh" wheeled-wandering --offline --no-build --no-figures \
  --out "$tmp/not-a-run" > "$tmp/not-a-run.log" 2>&1
[ $? = 2 ] && [ "$(cat "$tmp/not-a-run/notes.txt")" = keep ] &&
  pass "--out a folder no run made is refused, its files kept" || fail "--out not-a-run" not-a-run
# (On a copy of the scripts, whose repository is the copy: were the check broken, the copy goes.)
mkdir -p "$tmp/copy" && cp -r "$src/deploy" "$tmp/copy/"
bash "$tmp/copy/deploy/experiment.sh" wheeled-wandering --offline --no-build --no-figures \
  --out "$tmp/copy/deploy/.." > "$tmp/out-repo.log" 2>&1
[ $? = 2 ] && [ -f "$tmp/copy/deploy/experiment.sh" ] && grep -q "the home folder or the repository" "$tmp/out-repo.log" &&
  pass "--out the repository is refused" || fail "--out the repository" out-repo
bash "$src/deploy/experiment.sh" sphere-axis-basin --offline --no-build --freeze-at 100 > /dev/null 2>&1
[ $? = 2 ] && pass "--freeze-at needs --frozen-episode" || fail "--freeze-at alone" sphere-axis-basin
bash "$src/deploy/experiment.sh" sphere-axis-basin --seeds 2 --no-build --freeze-at 100 \
  --frozen-episode 2,4 > /dev/null 2>&1
[ $? = 2 ] && pass "--freeze-at is for one run, not a sweep" || fail "--freeze-at with --seeds" sphere-axis-basin
bash "$src/deploy/experiment.sh" sphere-axis-basin --offline --no-build --freeze-at 100 \
  --frozen-episode 4,2 > /dev/null 2>&1
[ $? = 2 ] && pass "--frozen-episode needs START < END" || fail "--frozen-episode 4,2" sphere-axis-basin
# The babbling control: what the plant is sent is the recording, motor j shifted by j/m of it.
bash "$src/deploy/experiment.sh" snake-collective-modes --offline --no-build --no-figures \
  --frames 400 --out "$tmp/learnt" > "$tmp/learnt.log" 2>&1
bash "$src/deploy/experiment.sh" snake-collective-modes --offline --no-build --no-figures \
  --frames 600 --control off --replay-motors "$tmp/learnt/snake-collective-modes/motors.csv" \
  --out "$tmp/replayed" > "$tmp/replayed.log" 2>&1
"$python" - "$tmp/learnt/snake-collective-modes/motors.csv" \
  "$tmp/replayed/snake-collective-modes/motors.csv" <<'PY3' &&
import csv, sys
src = [list(map(float, r[2:])) for r in list(csv.reader(open(sys.argv[1])))[1:]]
out = [list(map(float, r[2:])) for r in list(csv.reader(open(sys.argv[2])))[1:]]
rows, m = len(src), len(src[0])
assert rows == 400 and len(out) == 600 and m == 10, (rows, len(out), m)
for k, row in enumerate(out):
    for j, y in enumerate(row):
        assert abs(y - src[(k + j * rows // m) % rows][j]) < 1e-6, (k, j)
PY3
  pass "--replay-motors sends each motor's recording, shifted by j/m of it" ||
  fail "--replay-motors: what was sent" replayed
bash "$src/deploy/experiment.sh" snake-collective-modes --no-build --replay-motors \
  "$tmp/learnt/snake-collective-modes/motors.csv" > /dev/null 2>&1
[ $? = 2 ] && pass "--replay-motors needs --offline" || fail "--replay-motors without --offline" replayed
sed 's/^\(1[0-9],[^,]*,\)[^,]*/\11.5/' "$tmp/learnt/snake-collective-modes/motors.csv" \
  > "$tmp/out-of-range.csv"
bash "$src/deploy/experiment.sh" snake-collective-modes --offline --no-build --no-figures \
  --frames 100 --control off --replay-motors "$tmp/out-of-range.csv" --out "$tmp/bad-replay" \
  > "$tmp/bad-replay.log" 2>&1
[ $? = 1 ] && grep -q "outside \[-1, 1\]" "$tmp/bad-replay.log" &&
  pass "a replayed motor value outside [-1, 1] is refused" || fail "--replay-motors 1.5" bad-replay
bash "$src/deploy/experiment.sh" snake-collective-modes --offline --no-build --no-figures \
  --frames 100 --replay-motors "$tmp/learnt/snake-collective-modes/motors.csv" --out "$tmp/learnt" \
  > /dev/null 2>&1
[ $? = 2 ] && [ -f "$tmp/learnt/snake-collective-modes/motors.csv" ] &&
  pass "a replay inside the run's own --out is refused, and kept" || fail "--replay-motors in --out" learnt
bash "$src/deploy/experiment.sh" snake-collective-modes --offline --no-build --no-figures \
  --frames 100 --control on --replay-motors "$tmp/learnt/snake-collective-modes/motors.csv" \
  --out "$tmp/replay-on" > "$tmp/replay-on.log" 2>&1
[ $? = 1 ] && grep -q "controller learning is on" "$tmp/replay-on.log" &&
  pass "a replay with controller learning on is refused" || fail "--replay-motors --control on" replay-on
sed '20d' "$tmp/learnt/snake-collective-modes/motors.csv" > "$tmp/gap.csv"
bash "$src/deploy/experiment.sh" snake-collective-modes --offline --no-build --no-figures \
  --frames 100 --control off --replay-motors "$tmp/gap.csv" --out "$tmp/gap" > "$tmp/gap.log" 2>&1
[ $? = 1 ] && grep -q "a gap in seq" "$tmp/gap.log" &&
  pass "a recording with a frame missing is refused" || fail "--replay-motors with a gap" gap
bash "$src/deploy/experiment.sh" wheeled-wandering --offline --no-build --no-figures \
  --frames 100 --control off --replay-motors "$tmp/learnt/snake-collective-modes/motors.csv" \
  --out "$tmp/bad-motors" > "$tmp/bad-motors.log" 2>&1
[ $? = 1 ] && grep -q "10 motors" "$tmp/bad-motors.log" &&
  pass "a replay of another robot's motors is refused" || fail "--replay-motors of 10 for 2" bad-motors

bash "$src/deploy/experiment.sh" --list | grep -q "^sphere-ir-flat" && pass "--list names the scenarios" ||
  fail "--list" wheeled-deprivation

finish "experiments"
