#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The paper's experiments through deploy/experiment.sh with the real daemons: Exp. I in full
# (8000 lockstep steps) must show its signatures, and must not with controller learning off
# (--set eps_c=0); the other four in short versions must produce their records, figures and a
# well-formed summary.json.
# Usage: experiments_test.sh SOURCE_DIR BUILD_DIR PYTHON3
set -u
src=$1
export HK_BIN=$2
python=$3
tmp=$(mktemp -d)
passed=0
failed=0
cleanup() { [ -n "${HK_KEEP_TMP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"; }
trap cleanup EXIT
pass() { passed=$((passed + 1)); echo "ok   $1"; }
fail() { failed=$((failed + 1)); echo "FAIL $1"; tail -n 12 "$tmp/$2.log" | sed 's/^/     /'; }

# summary.json: {"id", "holds", "signatures": [{"name", "value", "threshold", "holds"}]}, holds
# the conjunction; prints "holds" or "fails" and the failing names.
check_summary() {
  "$python" - "$1" "$2" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
assert s["id"] == sys.argv[2], s["id"]
assert isinstance(s["holds"], bool)
assert len(s["signatures"]) >= 2
for g in s["signatures"]:
    assert isinstance(g["name"], str) and isinstance(g["holds"], bool)
    assert math.isfinite(g["value"]) and math.isfinite(g["threshold"])
assert s["holds"] == all(g["holds"] for g in s["signatures"])
print("holds" if s["holds"] else "fails", *[g["name"] for g in s["signatures"] if not g["holds"]])
PY
}

run() {  # tag id args...
  local tag=$1 id=$2
  shift 2
  timeout 300 bash "$src/deploy/experiment.sh" "$id" --no-build --out "$tmp/$tag" "$@" > "$tmp/$tag.log" 2>&1
  echo $?
}

status=$(run deprivation wheeled-deprivation)
verdict=$(check_summary "$tmp/deprivation/summary.json" wheeled-deprivation 2> "$tmp/check.log")
[ "$status" = 0 ] && [ "$verdict" = holds ] &&
  pass "wheeled-deprivation (8000 steps): every signature holds" || fail "wheeled-deprivation: $status $verdict" deprivation
grep -q "steering_variance_gain" "$tmp/deprivation.log" && pass "the signatures are printed" ||
  fail "printed signatures" deprivation

status=$(run deprivation-off wheeled-deprivation --set eps_c=0)
verdict=$(check_summary "$tmp/deprivation-off/summary.json" wheeled-deprivation 2> "$tmp/check.log")
[ "$status" = 1 ] && [[ "$verdict" == fails*steering_variance_gain*sv_ratio_at_end* ]] &&
  pass "with --set eps_c=0 the bootstrapping signatures fail ($verdict)" ||
  fail "eps_c=0: $status $verdict" deprivation-off
grep -q "overrides eps_c=0" "$tmp/deprivation-off.log" && pass "--set is reported" ||
  fail "--set report" deprivation-off

for id in wheeled-wandering sphere-axis-flat sphere-ir-flat sphere-axis-basin; do
  status=$(run "$id" "$id" --frames 3000)
  verdict=$(check_summary "$tmp/$id/summary.json" "$id" 2> "$tmp/check.log")
  pngs=$(ls "$tmp/$id/$id"/*.png 2> /dev/null | wc -l)
  if { [ "$status" = 0 ] || [ "$status" = 1 ]; } && [ -n "$verdict" ] && [ "$pngs" -ge 4 ]; then
    pass "$id (3000 steps): records, $pngs figures and a valid summary ($verdict)"
  else
    fail "$id: status $status, verdict '$verdict', $pngs figures" "$id"
  fi
done

bash "$src/deploy/experiment.sh" no-such-experiment --no-build > /dev/null 2>&1
[ $? = 2 ] && pass "an unknown experiment is a usage error (exit 2)" || fail "unknown id" deprivation
bash "$src/deploy/experiment.sh" --list | grep -q "^sphere-ir-flat" && pass "--list names the scenarios" ||
  fail "--list" deprivation

echo "experiments: $passed passed, $failed failed"
[ $failed -eq 0 ]
