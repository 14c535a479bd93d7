# SPDX-License-Identifier: Apache-2.0
# The tally of an integration test script, sourced by it once `tmp` (its scratch folder) is set:
#   pass TEXT      a check held
#   fail TEXT      a check failed; the last lines of every $tmp/*.log follow, to say why
#   finish LABEL   prints "LABEL: N passed, M failed"; its status is 0 only when none failed
#   json FILE KEY  a value of a daemon's --stats-json file ("" when missing): tests assert on
#                  these figures, not on the wording of log lines
passed=0
failed=0
pass() { passed=$((passed + 1)); echo "ok   $1"; }
fail() {
  failed=$((failed + 1))
  echo "FAIL $1"
  local log
  for log in "$tmp"/*.log; do
    [ -e "$log" ] || continue
    echo "  -- $log"
    tail -n 8 "$log" | sed 's/^/     /'
  done
}
finish() {
  echo "$1: $passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
json() {
  python3 -c 'import json, sys
v = json.load(open(sys.argv[1])).get(sys.argv[2], "")
print(str(v).lower() if isinstance(v, bool) else v)' "$1" "$2" 2> /dev/null
}
