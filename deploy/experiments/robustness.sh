#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# How the experiments' signatures fare when the scenario's own choices move (issue 14, Sec. 3):
# for every scenario, a sweep over seeds (deploy/experiment.sh ID --seeds N) at its defaults and
# with one choice moved at a time:
#   eps_c and the motor noise halved and doubled (every scenario);
#   the sphere controlled at 100 Hz, the authors' rate (control interval 1, twice the frames);
#   the sphere's shell damping halved and doubled, and the basin's curvature halved and doubled
#   (constants of ours that the paper does not give);
#   the snake with two axes per joint (20 motors), with 7, 15 and 21 segments (20 joints), and
#   its servos' torque halved and doubled.
# Writes out/experiments/robustness/ID/VARIANT/seeds.json and out/experiments/robustness.md;
# --update-readme also the README's block between <!-- robustness:begin --> and
# <!-- robustness:end -->. About half an hour for 5 seeds on 2 cores.
#
#   deploy/experiments/robustness.sh [--seeds N] [--seed-base S] [--only ID] [--update-readme]
#                                    [--no-build]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
python=${HK_PYTHON:-python3}
seeds=5
seed_base=1
only=""
readme=""
build=1
whole() { [[ "$2" =~ ^[0-9]{1,9}$ ]] || { echo "robustness.sh: $1 needs a whole number" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) whole --seeds "${2:-}"; seeds=$2; shift 2 ;;
    --seed-base) whole --seed-base "${2:-}"; seed_base=$2; shift 2 ;;
    --only) [[ "${2:-}" =~ ^[A-Za-z0-9_-]{1,31}$ ]] || { echo "robustness.sh: --only needs a scenario ID" >&2; exit 2; }
            only=$2; shift 2 ;;
    --update-readme) readme=$root/README.md; shift ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '3,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "robustness.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
# [TABLE] KEY of a scenario file, or DEFAULT.
value() {
  "$python" -c 'import sys, tomllib
print(tomllib.load(open(sys.argv[1], "rb")).get(sys.argv[2], {}).get(sys.argv[3], sys.argv[4]))' "$@"
}
times() { "$python" -c 'import sys; print("%g" % (float(sys.argv[1]) * float(sys.argv[2])))' "$1" "$2"; }

bash "$root/deploy/experiment.sh" --list > /dev/null   # the scenarios parse
source "$root/deploy/lib.sh"
[ "$build" = 0 ] || hk_build hk-experiment hk-signatures
out=$root/out/experiments/robustness
mkdir -p "$out"
status=0
order=0
variant() {  # ID NAME DESCRIPTION ARGS...: one sweep
  local sid=$1 name=$2 description=$3
  shift 3
  order=$((order + 1))
  local dir=$out/$sid/$name
  echo "robustness: $sid $name ($description)"
  bash "$root/deploy/experiment.sh" "$sid" --seeds "$seeds" --seed-base "$seed_base" --no-build \
    --out "$dir" "$@" > "$out/$sid-$name.log" 2>&1 || true
  [ -f "$dir/seeds.json" ] || { echo "robustness: $sid $name left no seeds.json ($out/$sid-$name.log)" >&2; status=1; return; }
  "$python" -c 'import json, sys
json.dump({"order": int(sys.argv[2]), "variant": sys.argv[3], "description": sys.argv[4],
           "args": sys.argv[5:]}, open(sys.argv[1], "w"))' "$dir/variant.json" "$order" "$name" \
    "$description" "$@"
}
for f in "$root"/deploy/scenarios/*.toml; do
  id=$(basename "$f" .toml)
  [ -z "$only" ] || [ "$only" = "$id" ] || continue
  hk_fresh_out "$out/$id" || exit 2
  eps_c=$(value "$f" controller eps-c 0.1)
  frames=$(value "$f" experiment frames 0)
  # From the file: checked before any arithmetic sees it (bash evaluates a variable's text there).
  whole "$id: [experiment] frames" "$frames"
  robot=$(value "$f" plant robot sphere)
  env=$(value "$f" plant env flat)
  variant "$id" default "the scenario as it is"
  variant "$id" eps-c-half "eps_c $(times "$eps_c" 0.5)" --set "eps-c=$(times "$eps_c" 0.5)"
  variant "$id" eps-c-double "eps_c $(times "$eps_c" 2)" --set "eps-c=$(times "$eps_c" 2)"
  noise=$(value "$f" controller noise 0)
  variant "$id" noise-half "motor noise $(times "$noise" 0.5)" --set "noise=$(times "$noise" 0.5)"
  variant "$id" noise-double "motor noise $(times "$noise" 2)" --set "noise=$(times "$noise" 2)"
  segments=$(value "$f" plant segments 11)
  if [ "$robot" = snake ] && [ "$segments" = 11 ]; then
    variant "$id" two-axes "two axes per joint (20 motors)" --set plant.snake-axes=2
    variant "$id" segments-7 "7 segments (6 joints)" --set plant.segments=7
    variant "$id" segments-15 "15 segments (14 joints)" --set plant.segments=15
    variant "$id" segments-21 "21 segments (20 joints, 20 motors)" --set plant.segments=21
  fi
  if [ "$robot" = snake ]; then
    torque=$(value "$f" plant snake-torque 2.5)
    variant "$id" torque-half "servo torque $(times "$torque" 0.5) N m" \
      --set "plant.snake-torque=$(times "$torque" 0.5)"
    variant "$id" torque-double "servo torque $(times "$torque" 2) N m" \
      --set "plant.snake-torque=$(times "$torque" 2)"
  fi
  [ "$robot" = sphere ] || continue
  variant "$id" 100-hz "controlled at 100 Hz for the same time" \
    --set plant.control-interval=1 --frames "$((10#$frames * 2))"
  damping=$(value "$f" plant shell-damping 0.3)
  variant "$id" damping-half "shell damping $(times "$damping" 0.5) N m s" \
    --set "plant.shell-damping=$(times "$damping" 0.5)"
  variant "$id" damping-double "shell damping $(times "$damping" 2) N m s" \
    --set "plant.shell-damping=$(times "$damping" 2)"
  [ "$env" = basin ] || continue
  curvature=$(value "$f" plant basin-curvature 0.05)
  variant "$id" curvature-half "basin z = $(times "$curvature" 0.5) r^2" \
    --set "plant.basin-curvature=$(times "$curvature" 0.5)"
  variant "$id" curvature-double "basin z = $(times "$curvature" 2) r^2" \
    --set "plant.basin-curvature=$(times "$curvature" 2)"
done
"$python" "$root/deploy/experiments/seed_report.py" robustness "$out" "$root/out/experiments/robustness.md" $readme || status=1
exit $status
