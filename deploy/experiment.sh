#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The paper's experiments. One run: the scenario made concrete (deploy/experiments/
# resolve_scenario.py: seeds, control, overrides), then hk-plant, hk-controller and hk-monitor as
# separate processes over DDS on loopback in lockstep, or with --offline hk-experiment (the same
# libraries in one process, no DDS: the same records, hundreds of times faster); then
# hk-signatures. Writes the resolved scenario.toml, the records, figures and summary.json (the
# measured signatures against their thresholds) into out/experiments/ID/.
#
#   deploy/experiment.sh ID [--seed S] [--control on|off] [--set NAME=VALUE ...] [--frames N]
#                           [--offline] [--out DIR] [--no-figures] [--no-build]
#                           [--freeze-at STEP --frozen-episode START,END] [--replay-motors CSV]
#   deploy/experiment.sh ID --seeds N [--seed-base S] [--frames N] [--out DIR] [--no-build]
#   deploy/experiment.sh --all [--seeds N] [--seed-base S] [--update-readme] [--no-build]
#   deploy/experiment.sh --list
#
# ID is a file deploy/scenarios/ID.toml. --seed sets every seed of the run from one number;
# --control off runs it with controller learning off from the start (the negative control);
# --set overrides a controller parameter for the whole run (its schedule entries are dropped;
# plant.NAME=VALUE and monitor.NAME=VALUE set a key of those tables); --freeze-at switches
# controller learning off at STEP and --frozen-episode hands the signatures that episode's times
# (s): the frozen-C control of Exp. IV, which a sweep runs by itself for a scenario whose
# [experiment] has frozen-control = true, in each seed whose learning-on run circulates;
# --frames shortens or lengthens it. --replay-motors (with --offline) sends the plant an earlier
# run's motors.csv instead of the controller's motors, motor j shifted by j/m of the recording,
# and the model learns from them: the babbling control of the snakes, which a sweep runs by itself
# (learning off, from each seed's learning-on run) for a scenario whose [experiment] has
# replay-control = true. --seeds N runs seeds S .. S+N-1 (--seed-base, default 1),
# each with learning on and off, in process on both cores, and writes seeds.json (see
# deploy/experiments/seed_report.py); --all does so for every scenario and writes
# out/experiments/report.md (--update-readme: and the README's table). Exit 0 when every
# signature holds (a sweep: in at least 80 % of the seeds, and the control fails in every seed),
# 1 when not, 2 on a usage error.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
usage() { sed -n '3,33p' "$0" | sed 's/^# \{0,1\}//'; }
source "$root/deploy/lib.sh"
here=$root/deploy/experiments
python=${HK_PYTHON:-python3}
# [experiment]'s KEY of a scenario file (Python's tomllib: a TOML reader of the standard library).
scenario_value() {
  "$python" -c 'import sys, tomllib
v = tomllib.load(open(sys.argv[1], "rb")).get("experiment", {}).get(sys.argv[2], "")
print(" ".join(map(str, v)) if isinstance(v, list) else v)' "$1" "$2"
}
whole() { [[ "$2" =~ ^[0-9]{1,9}$ ]] || { echo "experiment.sh: $1 needs a whole number" >&2; exit 2; }; }

id=""
resolve_args=()
set_args=()   # --set, also handed to every run of a sweep
frames_override=""
frozen_episode=""
replay=""
out=""
build=1
offline=0
figures=1
seeds=""
seed_base=1
all=0
readme=0
while [ $# -gt 0 ]; do
  case "$1" in
    --set) [[ "${2:-}" =~ ^((plant|controller|monitor)\.)?[a-z][a-z_-]{0,30}=[-+.0-9eE]{1,40}$ ]] ||
             { echo "experiment.sh: --set needs [TABLE.]NAME=NUMBER (a controller parameter; plant. or monitor. for those tables)" >&2; exit 2; }
           resolve_args+=(--set "$2"); set_args+=(--set "$2"); shift 2 ;;
    --seed) whole --seed "${2:-}"; resolve_args+=(--seed "$2"); shift 2 ;;
    --freeze-at) whole --freeze-at "${2:-}"; resolve_args+=(--freeze-at "$2"); shift 2 ;;
    --frozen-episode) [[ "${2:-}" =~ ^[0-9]{1,7}(\.[0-9]{1,6})?,[0-9]{1,7}(\.[0-9]{1,6})?$ ]] ||
                        { echo "experiment.sh: --frozen-episode needs START,END in seconds" >&2; exit 2; }
                      frozen_episode=$2; shift 2 ;;
    --control) [[ "${2:-}" =~ ^(on|off)$ ]] || { echo "experiment.sh: --control on or off" >&2; exit 2; }
               resolve_args+=(--control "$2"); shift 2 ;;
    --seeds) whole --seeds "${2:-}"; seeds=$2; shift 2 ;;
    --seed-base) whole --seed-base "${2:-}"; seed_base=$2; shift 2 ;;
    --frames) whole --frames "${2:-}"; frames_override=$2; shift 2 ;;
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --offline) offline=1; shift ;;
    --replay-motors) replay=${2:?--replay-motors needs a motors.csv}; shift 2 ;;
    --no-figures) figures=0; shift ;;
    --no-build) build=0; shift ;;
    --all) all=1; shift ;;
    --update-readme) readme=1; shift ;;
    --list) for f in "$root"/deploy/scenarios/*.toml; do
              printf '%-20s %s\n' "$(basename "$f" .toml)" "$(scenario_value "$f" description)"; done
            exit 0 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "experiment.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$id" ] || { echo "experiment.sh: one ID only" >&2; exit 2; }; id=$1; shift ;;
  esac
done
if [ -n "$frozen_episode" ] || [[ " ${resolve_args[*]} " == *" --freeze-at "* ]]; then
  [ -n "$frozen_episode" ] && [[ " ${resolve_args[*]} " == *" --freeze-at "* ]] && [ -z "$seeds" ] && [ "$all" = 0 ] ||
    { echo "experiment.sh: --freeze-at and --frozen-episode go together, for one run (not --seeds or --all)" >&2; exit 2; }
  "$python" -c 'import sys; a, b = map(float, sys.argv[1].split(",")); sys.exit(0 if a < b else 1)' "$frozen_episode" ||
    { echo "experiment.sh: --frozen-episode START,END needs START < END" >&2; exit 2; }
fi
[ -z "$replay" ] || { [ "$offline" = 1 ] && [ -z "$seeds" ] && [ "$all" = 0 ] && [ -f "$replay" ]; } ||
  { echo "experiment.sh: --replay-motors needs --offline, one run and an existing file" >&2; exit 2; }
[ -z "$replay" ] || replay=$(realpath -- "$replay")
bin=${HK_BIN:-$root/build}
binaries=(hk-experiment hk-signatures)
[ "$offline" = 1 ] || [ -n "$seeds" ] || [ "$all" = 1 ] || binaries+=(hk-plant hk-controller hk-monitor hk-param)
[ "$build" = 0 ] || hk_build "${binaries[@]}"

# --- a sweep over seeds (in process), or every scenario's ---
sweep() {  # ID OUT: seeds seed_base .. with learning on and off; writes OUT/seeds.json
  local sid=$1 sout=$2 s control
  hk_fresh_out "$sout" || return 2
  mkdir -p "$sout/seeds"
  echo "experiment $sid: $seeds seeds from $seed_base, learning on and off, in process"
  for ((s = seed_base; s < seed_base + seeds; s++)); do
    for control in on off; do
      bash "$0" "$sid" --offline --no-build --no-figures --seed "$s" --control "$control" "${set_args[@]}" \
        ${frames_override:+--frames "$frames_override"} --out "$sout/seeds/$s-$control" \
        > "$sout/seeds/$s-$control.log" 2>&1 &
      while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n || true; done
    done
  done
  wait || true
  if [ "$(scenario_value "$root/deploy/scenarios/$sid.toml" frozen-control)" = True ]; then
    frozen_runs "$sid" "$sout" || return 2
  fi
  if [ "$(scenario_value "$root/deploy/scenarios/$sid.toml" replay-control)" = True ]; then
    replay_runs "$sid" "$sout" || return 2
  fi
  "$python" "$here/seed_report.py" seeds "$sid" "$sout/seeds" "$sout/seeds.json"
}
# The frozen-C control: for each seed whose learning-on run circulates, the same run with
# controller learning switched off at the start of its first episode that ends 30 s before the
# run does (seed_report.py frozen-plan writes "SEED STEP START,END RECOVERY" per such seed into
# frozen-plan.txt, which seed_report.py seeds reads back).
frozen_runs() {  # ID OUT
  local sid=$1 sout=$2 s step span recovery
  "$python" "$here/seed_report.py" frozen-plan "$sout/seeds" > "$sout/seeds/frozen-plan.txt" ||
    { echo "experiment.sh: $sid: no frozen-C plan" >&2; return 2; }
  while read -r s step span recovery; do
    bash "$0" "$sid" --offline --no-build --no-figures --seed "$s" --freeze-at "$step" \
      --frozen-episode "$span" "${set_args[@]}" ${frames_override:+--frames "$frames_override"} \
      --out "$sout/seeds/$s-frozen" < /dev/null > "$sout/seeds/$s-frozen.log" 2>&1 &
    while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n || true; done
  done < "$sout/seeds/frozen-plan.txt"
  wait || true
}
# The babbling control: each seed's learning-on motors sent again with learning off, each motor
# shifted by j/m of the run (the same amplitude and spectrum per motor, no coordination).
replay_runs() {  # ID OUT
  local sid=$1 sout=$2 s
  for ((s = seed_base; s < seed_base + seeds; s++)); do
    [ -f "$sout/seeds/$s-on/$sid/motors.csv" ] ||
      { echo "experiment.sh: $sid: seed $s has no learning-on motors to replay" >&2; return 2; }
    bash "$0" "$sid" --offline --no-build --no-figures --seed "$s" --control off "${set_args[@]}" \
      ${frames_override:+--frames "$frames_override"} --replay-motors "$sout/seeds/$s-on/$sid/motors.csv" \
      --out "$sout/seeds/$s-replay" < /dev/null > "$sout/seeds/$s-replay.log" 2>&1 &
    while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n || true; done
  done
  wait || true
  for ((s = seed_base; s < seed_base + seeds; s++)); do
    [ -f "$sout/seeds/$s-replay/summary.json" ] ||
      { echo "experiment.sh: $sid: the babbling run of seed $s failed (see $sout/seeds/$s-replay.log)" >&2; return 2; }
  done
}
if [ "$all" = 1 ]; then
  [ -z "$id" ] || { echo "experiment.sh: --all takes no ID" >&2; exit 2; }
  seeds=${seeds:-5}
  status=0
  for f in "$root"/deploy/scenarios/*.toml; do
    sweep "$(basename "$f" .toml)" "$root/out/experiments/$(basename "$f" .toml)" || status=1
  done
  "$python" "$here/seed_report.py" report "$root/out/experiments" "$root/out/experiments/report.md" \
    $([ "$readme" = 1 ] && echo "$root/README.md")
  exit $status
fi

[ -n "$id" ] || { usage >&2; exit 2; }
[[ "$id" =~ ^[A-Za-z0-9_-]{1,31}$ ]] || { echo "experiment.sh: '$id' is not a scenario ID" >&2; exit 2; }
scenario="$root/deploy/scenarios/$id.toml"
[ -f "$scenario" ] || { echo "experiment.sh: no scenario '$id' (deploy/scenarios/; --list)" >&2; exit 2; }
out=${out:-$root/out/experiments/$id}
if [ -n "$seeds" ]; then
  sweep "$id" "$out"
  exit $?
fi

# --- one run ---
# The run's folder is emptied first: a replay must not be read from it.
if [ -n "$replay" ] && [[ "$replay/" == "$(realpath -m -- "$out")/"* ]]; then
  echo "experiment.sh: --replay-motors $replay is inside --out $out, which the run empties" >&2
  exit 2
fi
hk_fresh_out "$out" || exit 2
resolved=$out/scenario.toml
schedule_entries=$("$python" "$here/resolve_scenario.py" "$scenario" "$resolved" "${resolve_args[@]}") || exit 2
description=$(scenario_value "$resolved" description)
frames=$(scenario_value "$resolved" frames)
read -r -a signature_args <<< "$(scenario_value "$resolved" signatures)"
# A snake's signatures pair each joint axis with the same axis of the next joint.
axes=$("$python" -c 'import sys, tomllib
p = tomllib.load(open(sys.argv[1], "rb")).get("plant", {})
print(p.get("snake-axes", 1) if p.get("robot") == "snake" else "")' "$resolved")
[ -z "$axes" ] || signature_args+=(--joint-axes "$axes")
[ -n "$frames_override" ] && frames=$frames_override
robot=$id
[ ${#resolve_args[@]} -eq 0 ] || echo "experiment $id: ${resolve_args[*]}"

if [ "$offline" = 1 ]; then
  echo "experiment $id: $description; $frames frames in lockstep, in process; records in $out"
  "$bin/experiment/hk-experiment" --scenario "$resolved" --robot "$robot" --out "$out" \
    --frames "$frames" --stats-json "$out/experiment_stats.json" \
    ${replay:+"--replay-motors=$replay"} \
    $([ "$figures" = 1 ] || echo --no-figures) > "$out/experiment.log" 2>&1 ||
    { echo "experiment $id: hk-experiment failed:" >&2; cat "$out/experiment.log" >&2; exit 1; }
  cat "$out/experiment.log"
else
  domain=$(hk_pick_domain 100 199)
  echo "experiment $id: $description; $frames frames in lockstep, domain $domain; records in $out"
  hk_start "$out/monitor.log" "$out/monitor_view.log" "$bin/monitor/hk-monitor" --config "$resolved" \
    --robot "$robot" --domain $domain --out "$out" --view lines --view-every 2 --idle-exit 3 \
    --figures-every 0 $([ "$figures" = 1 ] || echo --no-figures)
  monitor_pid=$HK_STARTED
  hk_start "$out/controller.log" /dev/null "$bin/controller/hk-controller" --config "$resolved" \
    --name "$robot" --mode lockstep --domain $domain --fresh --steps "$frames" --wait-readers 2 \
    --checkpoint "$out/controller_checkpoint.json" --checkpoint-every 0 \
    --stats-json "$out/controller_stats.json"
  controller_pid=$HK_STARTED
  param_pid=""
  if [ "$schedule_entries" -gt 0 ]; then
    hk_start "$out/schedule.log" "$out/schedule.log" "$bin/controller/hk-param" "$robot" \
      --domain $domain --timeout 60 apply "$resolved"
    param_pid=$HK_STARTED
    sleep 1   # the schedule reaches the controller (transient-local) before the first frame
  fi
  # The plant starts once the controller and the monitor read its frames, and the controller
  # answers once the plant and the monitor read its answers: the monitor sees every frame from 0.
  hk_start "$out/plant.log" /dev/null "$bin/plant/hk-plant" --config "$resolved" --name "$robot" \
    --mode lockstep --domain $domain --frames "$frames" --wait-readers 2 \
    --stats-json "$out/plant_stats.json"
  plant_pid=$HK_STARTED
  fail() { echo "experiment $id: $1; its log:" >&2; tail -n 5 "$2" >&2; exit 1; }
  while kill -0 "$plant_pid" 2> /dev/null; do
    sleep 2
    # The controller may end first (after its last answer); only a failed exit is an error.
    if [ -n "$controller_pid" ] && ! kill -0 "$controller_pid" 2> /dev/null; then
      wait "$controller_pid" || fail "hk-controller stopped before the plant finished" "$out/controller.log"
      controller_pid=""
    fi
    [ -s "$out/monitor_view.log" ] && tail -n 1 "$out/monitor_view.log" | cut -c1-160
  done
  wait "$plant_pid"
  if [ -n "$param_pid" ]; then
    wait "$param_pid" || { echo "experiment $id: the schedule was not applied:" >&2; cat "$out/schedule.log" >&2; exit 1; }
  fi
  wait "$monitor_pid" || true
  wait
  HK_PIDS=()
  tail -n 1 "$out/plant.log"
  tail -n 1 "$out/monitor.log"
fi

status=0
"$bin/monitor/hk-signatures" --id "$id" --records "$out/$robot" --summary "$out/summary.json" \
  "${signature_args[@]}" ${frozen_episode:+--frozen-episode "$frozen_episode"} \
  $([ "$figures" = 1 ] && echo --figures) || status=$?
[ "$status" -le 1 ] || exit "$status"
"$python" "$here/seed_report.py" annotate "$out/summary.json" "$resolved" \
  "$([ "$offline" = 1 ] && echo in-process || echo distributed)" "$frames"
echo "experiment $id: records and figures in $out/$robot/, summary $out/summary.json"
exit $status
