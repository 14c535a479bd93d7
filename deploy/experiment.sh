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
# ID is a file deploy/scenarios/ID.toml (see --list): its [plant], [controller] and [monitor]
# tables are the daemons' --config, its [[schedule]] goes to hk-param, its [experiment] table
# holds the description, the frames and hk-signatures' flags. --set overrides a controller
# parameter for the whole run (on the command line, after the file; a --set name is removed from
# the schedule). --frames shortens or lengthens the run (the short versions in ctest).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
usage() { sed -n '3,16p' "$0" | sed 's/^# \{0,1\}//'; }
source "$root/deploy/lib.sh"
# [experiment]'s KEY of a scenario file (Python's tomllib: a TOML reader of the standard library).
scenario_value() {
  python3 -c 'import sys, tomllib
v = tomllib.load(open(sys.argv[1], "rb")).get("experiment", {}).get(sys.argv[2], "")
print(" ".join(map(str, v)) if isinstance(v, list) else v)' "$1" "$2"
}

id=""
sets=()
frames_override=""
out=""
build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --set) [[ "${2:-}" =~ ^[a-z][a-z_-]{0,30}=[-+.0-9eE]{1,40}$ ]] ||
             { echo "experiment.sh: --set needs NAME=NUMBER (a controller parameter)" >&2; exit 2; }
           sets+=("$2"); shift 2 ;;
    --frames) frames_override=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --list) for f in "$root"/deploy/scenarios/*.toml; do
              printf '%-20s %s\n' "$(basename "$f" .toml)" "$(scenario_value "$f" description)"; done
            exit 0 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "experiment.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$id" ] || { echo "experiment.sh: one ID only" >&2; exit 2; }; id=$1; shift ;;
  esac
done
[ -n "$id" ] || { usage >&2; exit 2; }
[[ "$id" =~ ^[A-Za-z0-9_-]{1,31}$ ]] || { echo "experiment.sh: '$id' is not a scenario ID" >&2; exit 2; }
scenario="$root/deploy/scenarios/$id.toml"
[ -f "$scenario" ] || { echo "experiment.sh: no scenario '$id' (deploy/scenarios/; --list)" >&2; exit 2; }
description=$(scenario_value "$scenario" description)
frames=$(scenario_value "$scenario" frames)
read -r -a signature_args <<< "$(scenario_value "$scenario" signatures)"
[ -n "$frames_override" ] && frames=$frames_override
out=${out:-$root/out/experiments/$id}
bin=${HK_BIN:-$root/build}

[ "$build" = 0 ] || hk_build hk-plant hk-controller hk-monitor hk-param hk-signatures

# --set NAME=VALUE: the controller's flag on the command line (it overrides the file's), and the
# schedule loses that name. Only the controller's parameters (hk-param list's names); not its
# other flags (--config, --profile, paths).
parameters=$("$bin/controller/hk-controller" --help | sed -n 's/^  --\([a-z-]*\) [A-Z0-9|]*.*(default .*, range.*/\1/p')
controller_sets=()
for s in "${sets[@]}"; do
  name=${s%%=*}
  flag=${name//_/-}
  printf '%s\n' "$parameters" | grep -qx -- "$flag" ||
    { echo "experiment.sh: --set $name: not a controller parameter" >&2; exit 2; }
  controller_sets+=("--$flag" "${s#*=}")
done

rm -rf "$out"
mkdir -p "$out"
domain=$(hk_pick_domain 100 199)
robot=$id
echo "experiment $id: $description; $frames frames in lockstep, domain $domain; records in $out"
[ ${#sets[@]} -eq 0 ] || echo "experiment $id: overrides ${sets[*]}"

hk_start "$out/monitor.log" "$out/monitor_view.log" "$bin/monitor/hk-monitor" --config "$scenario" \
  --robot "$robot" --domain $domain --out "$out" --view lines --view-every 2 --idle-exit 3 \
  --figures-every 0
monitor_pid=$HK_STARTED
hk_start "$out/controller.log" /dev/null "$bin/controller/hk-controller" --config "$scenario" \
  --name "$robot" --mode lockstep --domain $domain --fresh --steps "$frames" --wait-readers 2 \
  --state-every 5 --checkpoint "$out/controller_checkpoint.json" --checkpoint-every 0 \
  --stats-json "$out/controller_stats.json" "${controller_sets[@]}"
controller_pid=$HK_STARTED
param_pid=""
# The schedule without the names --set overrides (Python's tomllib reads the scenario). Every
# entry is checked and written back from checked values only: a name is an identifier, a step a
# whole number, a value numbers (hk-param checks the file again).
python3 - "$scenario" "$out/schedule.toml" "${sets[@]}" <<'PY' || exit 2
import re, sys, tomllib
scenario, target, sets = sys.argv[1], sys.argv[2], sys.argv[3:]
dropped = {s.split("=", 1)[0].replace("-", "_") for s in sets}
lines = []
for e in tomllib.load(open(scenario, "rb")).get("schedule", []):
    name, step, value = e.get("name"), e.get("step", -1), e.get("value")
    values = value if isinstance(value, list) else [value]
    if (not isinstance(name, str) or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_-]{0,30}", name)
            or not isinstance(step, int) or isinstance(step, bool) or step < -1
            or not values or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in values)):
        sys.exit(f"experiment.sh: {scenario}: a [[schedule]] entry that is not step, name, value: {e!r}")
    if name.replace("-", "_") in dropped:
        continue
    text = "[" + ", ".join(repr(float(v)) for v in values) + "]" if isinstance(value, list) else repr(float(value))
    lines += ["[[schedule]]"] + ([f"step = {step}"] if step >= 0 else []) + [f'name = "{name}"', f"value = {text}", ""]
open(target, "w").write("\n".join(lines))
PY
if [ -s "$out/schedule.toml" ]; then
  hk_start "$out/schedule.log" "$out/schedule.log" "$bin/controller/hk-param" "$robot" \
    --domain $domain --timeout 60 apply "$out/schedule.toml"
  param_pid=$HK_STARTED
  sleep 1   # the schedule reaches the controller (transient-local) before the first frame
fi
# The plant starts once the controller and the monitor read its frames, and the controller answers
# once the plant and the monitor read its answers: the monitor sees every frame from 0 on.
hk_start "$out/plant.log" /dev/null "$bin/plant/hk-plant" --config "$scenario" --name "$robot" \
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

status=0
"$bin/monitor/hk-signatures" --id "$id" --records "$out/$robot" --summary "$out/summary.json" \
  "${signature_args[@]}" || status=$?
echo "experiment $id: figures in $out/$robot/, summary $out/summary.json"
exit $status
