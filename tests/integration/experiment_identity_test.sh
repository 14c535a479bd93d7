#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The in-process runner (hk-experiment, deploy/experiment.sh --offline) writes the records of the
# distributed run: for every scenario, a shortened run through the daemons (hk-plant,
# hk-controller, hk-monitor, hk-param over DDS in lockstep) and the same run in process, with a
# seed that is not the file's, must give byte-identical CSV records (health.csv aside: it holds
# wall-clock figures of the daemons) and the same summary.json. One case also runs the control
# (--control off) both ways.
# Usage: experiment_identity_test.sh SOURCE_DIR BUILD_DIR PYTHON3
set -u
src=$1
export HK_BIN=$2 HK_PYTHON=$3
python=$3
tmp=$(mktemp -d)
cleanup() { [ -n "${HK_KEEP_TMP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"; }
trap cleanup EXIT
source "$src/tests/integration/test_report.sh"

compare() {  # tag id: every CSV of the distributed run equals the in-process one
  local tag=$1 id=$2 differ=() files=0 f
  for f in "$tmp/$tag-distributed/$id"/*.csv; do
    [ "$(basename "$f")" = health.csv ] && continue
    files=$((files + 1))
    cmp -s "$f" "$tmp/$tag-offline/$id/$(basename "$f")" || differ+=("$(basename "$f")")
  done
  "$python" - "$tmp/$tag-distributed/summary.json" "$tmp/$tag-offline/summary.json" <<'PY' || differ+=(summary.json)
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert (a.pop("runner"), b.pop("runner")) == ("distributed", "in-process")
assert a == b, (a, b)
PY
  if [ "$files" -ge 8 ] && [ ${#differ[@]} -eq 0 ]; then
    pass "$tag: $files CSV records and summary.json identical in process and through the daemons"
  else
    fail "$tag: $files records; differ: ${differ[*]:-none}" "$tag-distributed"
  fi
}

case_run() {  # tag id args...
  local tag=$1 id=$2
  shift 2
  timeout 300 bash "$src/deploy/experiment.sh" "$id" --no-build --no-figures \
    --out "$tmp/$tag-distributed" "$@" > "$tmp/$tag-distributed.log" 2>&1
  timeout 120 bash "$src/deploy/experiment.sh" "$id" --offline --no-build --no-figures \
    --out "$tmp/$tag-offline" "$@" > "$tmp/$tag-offline.log" 2>&1
  compare "$tag" "$id"
}

case_run wheeled-deprivation wheeled-deprivation --seed 41 --frames 6000
case_run wheeled-deprivation-off wheeled-deprivation --seed 41 --frames 6000 --control off
case_run wheeled-wandering wheeled-wandering --seed 42 --frames 7000  # its signatures need 2 minutes
for id in sphere-axis-flat sphere-ir-flat sphere-axis-basin snake-collective-modes \
  snake-twenty-joints; do
  case_run "$id" "$id" --seed 42 --frames 3000
done

grep -q '^seed = ' "$tmp/wheeled-deprivation-offline/scenario.toml" &&
  ! cmp -s <(grep -A4 'name = "C"' "$tmp/wheeled-deprivation-offline/scenario.toml") \
    <(grep -A4 'name = "C"' "$src/deploy/scenarios/wheeled-deprivation.toml") &&
  pass "--seed draws Exp. I's C anew (random-c) and sets the plant's and controller's seeds" ||
  fail "--seed: C and seeds" wheeled-deprivation-offline
# Exp. I's C as the authors drew it: 0.6 everywhere and a small positive random diagonal, so
# that C's part along q = (1, -1) / sqrt 2 starts at or above zero (README, Exp. I).
"$python" - "$tmp/wheeled-deprivation-offline/scenario.toml" <<'PY' &&
import sys, tomllib
doc = tomllib.load(open(sys.argv[1], "rb"))
c = next(e["value"] for e in doc["schedule"] if e["name"] == "C" and e.get("step", 0) == 0)
assert len(c) == 4 and c[1] == 0.6 and c[2] == 0.6, c
assert all(0.6 <= v <= 0.61 for v in (c[0], c[3])) and (c[0], c[3]) != (0.6, 0.6), c
PY
  pass "--seed draws Exp. I's C on its diagonal only (random-c-entries = \"diagonal\")" ||
  fail "--seed: C's diagonal draw" wheeled-deprivation-offline
sed 's/^random-c-entries = .*/random-c-entries = "rows"/' \
  "$src/deploy/scenarios/wheeled-deprivation.toml" > "$tmp/bad-entries.toml"
"$python" "$src/deploy/experiments/resolve_scenario.py" "$tmp/bad-entries.toml" \
  "$tmp/bad-entries.out" --seed 1 > /dev/null 2>&1
[ $? = 1 ] && [ ! -e "$tmp/bad-entries.out" ] &&
  pass "an unknown random-c-entries is refused" || fail "random-c-entries = rows" bad-entries
# A scenario file is input like any other: only the keys that shape the experiment, never a
# daemon's path, profile or endpoint, and no key that writes another line into the resolved file.
base=$src/deploy/scenarios/wheeled-wandering.toml
hostile() {  # NAME WHAT: $tmp/NAME.toml must be refused, and nothing resolved
  "$python" "$src/deploy/experiments/resolve_scenario.py" "$tmp/$1.toml" "$tmp/$1.out" \
    "${@:3}" > "$tmp/$1.log" 2>&1
  [ $? = 1 ] && [ ! -e "$tmp/$1.out" ] && pass "a scenario with $2 is refused" || fail "$2" "$1"
}
{ cat "$base"; printf '\n'; } > "$tmp/clean.toml"
sed 's/^\[controller\]$/[controller]\nrecord-motors = "README.md"/' "$base" > "$tmp/record-path.toml"
hostile record-path "a daemon's file path ([controller] record-motors)"
sed 's/^\[monitor\]$/[monitor]\nprofile = "lan"/' "$base" > "$tmp/profile.toml"
hostile profile "a DDS profile ([monitor] profile)"
sed 's/^\[controller\]$/[controller]\n"eps-c = 0.1\\nrecord-motors = \\"x\\"\\n#" = 1/' "$base" \
  > "$tmp/key-lines.toml"
hostile key-lines "a key that writes more lines"
sed 's/^signatures = .*/signatures = ["--figures"]/' "$base" > "$tmp/signature-flag.toml"
hostile signature-flag "an hk-signatures flag it may not pass"
{ cat "$base"; printf '\n[security]\nidentity = "x"\n'; } > "$tmp/other-table.toml"
hostile other-table "a table of no scenario"
sed 's/^description = .*/description = "\xf0\x9f\x98\x80"/' "$base" > "$tmp/emoji.toml"
hostile emoji "a description the resolved file could not carry"
hostile clean "--set of a daemon's file (plant.stats-json)" --set plant.stats-json=5
timeout 60 bash "$src/deploy/experiment.sh" wheeled-wandering --offline --no-build --no-figures \
  --seed 43 --frames 7000 --out "$tmp/other-seed" > "$tmp/other-seed.log" 2>&1
! cmp -s "$tmp/other-seed/wheeled-wandering/sensors.csv" \
  "$tmp/wheeled-wandering-offline/wheeled-wandering/sensors.csv" &&
  ! cmp -s "$tmp/other-seed/wheeled-wandering/motors.csv" \
  "$tmp/wheeled-wandering-offline/wheeled-wandering/motors.csv" &&
  pass "another --seed gives another run (sensor and motor records differ)" ||
  fail "--seed 43 vs 42" other-seed

finish "experiment identity"
