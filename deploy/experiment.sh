#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One of the paper's experiments, end to end: hk-plant, hk-controller and hk-monitor as separate
# processes over DDS on loopback, in lockstep (deterministic for the scenario's seed). Writes the
# monitor's records and figures and summary.json (the measured signatures against their
# thresholds) into out/experiments/ID/, prints them, and exits 0 when every signature holds, 1 when
# one does not, 2 on a usage error.
#
#   deploy/experiment.sh ID [--set NAME=VALUE ...] [--frames N] [--out DIR] [--no-build]
#
# ID is a file deploy/scenarios/ID.sh (see --list). --set overrides a controller parameter for the
# whole run (after the scenario's own flags; a schedule entry that sets the same name still
# applies at its step unless --set drops it: a --set name is removed from the schedule).
# --frames shortens or lengthens the run (the short versions in ctest).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
usage() { sed -n '3,15p' "$0" | sed 's/^# \{0,1\}//'; }

id=""
sets=()
frames_override=""
out=""
build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --set) [[ "${2:-}" == *=* ]] || { echo "experiment.sh: --set needs NAME=VALUE" >&2; exit 2; }
           sets+=("$2"); shift 2 ;;
    --frames) frames_override=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --list) for f in "$root"/deploy/scenarios/*.sh; do
              ( source "$f"; printf '%-20s %s\n' "$(basename "$f" .sh)" "$description" ); done
            exit 0 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "experiment.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$id" ] || { echo "experiment.sh: one ID only" >&2; exit 2; }; id=$1; shift ;;
  esac
done
[ -n "$id" ] || { usage >&2; exit 2; }
scenario="$root/deploy/scenarios/$id.sh"
[ -f "$scenario" ] || { echo "experiment.sh: no scenario '$id' (deploy/scenarios/; --list)" >&2; exit 2; }
schedule=""
signature_args=()
monitor_args=()
source "$scenario"
[ -n "$frames_override" ] && frames=$frames_override
out=${out:-$root/out/experiments/$id}
bin=${HK_BIN:-$root/build}

if [ "$build" = 1 ]; then
  "$root/deploy/install-deps.sh"
  cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
  cmake --build "$root/build" -j "$(nproc)" \
    --target hk-plant hk-controller hk-monitor hk-param hk-signatures > /dev/null
fi

# --set NAME=VALUE: replaces the scenario's flag of that name (or adds it) for the whole run, and
# the schedule loses that name.
for s in "${sets[@]}"; do
  name=${s%%=*}
  value=${s#*=}
  flag="--${name//_/-}"
  kept=()
  for ((i = 0; i < ${#controller_args[@]}; i++)); do
    if [ "${controller_args[$i]}" = "$flag" ]; then i=$((i + 1)); else kept+=("${controller_args[$i]}"); fi
  done
  controller_args=("${kept[@]}" "$flag" "$value")
  schedule=$(printf '%s\n' "$schedule" | awk -v n="$name" '$1 != n && $2 != n')
done

rm -rf "$out"
mkdir -p "$out"
domain=$(( 100 + ($$ + RANDOM) % 100 ))
robot=$id
echo "experiment $id: $description; $frames frames in lockstep, domain $domain; records in $out"
[ ${#sets[@]} -eq 0 ] || echo "experiment $id: overrides ${sets[*]}"

pids=()
stop_all() { for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done; wait 2> /dev/null || true; }
trap stop_all EXIT

"$bin/monitor/hk-monitor" --robot "$robot" --domain $domain --out "$out" --view lines \
  --view-every 2 --idle-exit 3 --figures-every 0 "${monitor_args[@]}" \
  > "$out/monitor_view.log" 2> "$out/monitor.log" &
monitor_pid=$!
pids+=($monitor_pid)
"$bin/controller/hk-controller" --name "$robot" --mode lockstep --domain $domain --fresh \
  --steps "$frames" --wait-readers 2 --state-every 5 --checkpoint "$out/controller_checkpoint.json" \
  --checkpoint-every 0 --stats-json "$out/controller_stats.json" \
  "${controller_args[@]}" 2> "$out/controller.log" &
controller_pid=$!
pids+=($controller_pid)
param_pid=""
if [ -n "$(printf '%s' "$schedule" | tr -d '[:space:]')" ]; then
  printf '%s\n' "$schedule" > "$out/schedule.txt"
  "$bin/controller/hk-param" "$robot" apply "$out/schedule.txt" --domain $domain --timeout 60 \
    > "$out/schedule.log" 2>&1 &
  param_pid=$!
  sleep 1   # the schedule reaches the controller (transient-local) before the first frame
fi
# The plant starts once the controller and the monitor read its frames, and the controller answers
# once the plant and the monitor read its answers: the monitor sees every frame from 0 on.
"$bin/plant/hk-plant" --name "$robot" --mode lockstep --domain $domain --frames "$frames" \
  --wait-readers 2 \
  --stats-json "$out/plant_stats.json" "${plant_args[@]}" 2> "$out/plant.log" &
plant_pid=$!
pids+=($plant_pid)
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
pids=()
tail -n 1 "$out/plant.log"
tail -n 1 "$out/monitor.log"

status=0
"$bin/monitor/hk-signatures" --id "$id" --records "$out/$robot" --summary "$out/summary.json" \
  "${signature_args[@]}" || status=$?
echo "experiment $id: figures in $out/$robot/, summary $out/summary.json"
exit $status
