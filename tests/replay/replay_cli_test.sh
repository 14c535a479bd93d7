#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# hk-replay as a user runs it: the golden pair (golden/, generated once and reviewed by hand:
# step 0 is tanh(x) plus seeded noise, step 1's E was recomputed by hand from Eq. 8), and every
# bad-input case: a clear message naming the line, a non-zero exit, never a partial row.
# Usage: replay_cli_test.sh HK_REPLAY DIR_OF_THIS_SCRIPT
set -u
replay=$1
here=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0

pass() { passed=$((passed + 1)); echo "ok   $1"; }
fail() { failed=$((failed + 1)); echo "FAIL $1"; }

# Numeric comparison of two CSV files: same header and shape, values within 1e-12 relative.
same_numbers() {
  awk -F, 'NR == FNR { a[FNR] = $0; n = FNR; next }
    { if (FNR > n) exit 1; split(a[FNR], e, ",");
      if (FNR == 1) { if ($0 != a[1]) exit 1; next }
      if (NF != length(e)) exit 1;
      for (i = 1; i <= NF; i++) { d = $i - e[i]; if (d < 0) d = -d; s = e[i] < 0 ? -e[i] : e[i];
        if (d > 1e-12 * s + 1e-15) exit 1 } ; m = FNR }
    END { if (m != n) exit 1 }' "$1" "$2"
}

# 1. Golden pair.
# shellcheck disable=SC2046
if "$replay" $(cat "$here/golden/args") --state-out "$tmp/state.json" \
    < "$here/golden/sensors.csv" > "$tmp/motors.csv" 2> "$tmp/err" &&
   same_numbers "$here/golden/motors.csv" "$tmp/motors.csv"; then
  pass "golden output matches golden/motors.csv"
else
  fail "golden output differs: $(diff <(head -5 "$here/golden/motors.csv") <(head -5 "$tmp/motors.csv") | head -5) $(cat "$tmp/err")"
fi
if tr ',' '\n' < "$tmp/state.json" | grep -o '[-0-9.e]\+' > "$tmp/got" &&
   tr ',' '\n' < "$here/golden/state.json" | grep -o '[-0-9.e]\+' > "$tmp/want" &&
   paste -d, "$tmp/got" "$tmp/want" | awk -F, '{ d = $1 - $2; if (d < 0) d = -d; if (d > 1e-12) bad = 1 } END { exit bad }' &&
   grep -q '"C":\[\[' "$tmp/state.json" && grep -q '"h":\[' "$tmp/state.json"; then
  pass "--state-out writes the golden C, h, A, b"
else
  fail "--state-out differs from golden/state.json"
fi

# 2. Bad input. expect_rejected NAME EXPECTED_MESSAGE ARGS... < input
expect_rejected() {
  local name=$1 message=$2
  shift 2
  "$replay" "$@" > "$tmp/out" 2> "$tmp/err"
  local code=$?
  local width
  width=$(head -1 "$tmp/out" | awk -F, '{ print NF }')
  if [ "$code" -eq 0 ]; then
    fail "$name: exit status 0"
  elif ! grep -qF -- "$message" "$tmp/err"; then
    fail "$name: message '$(cat "$tmp/err")' lacks '$message'"
  elif [ -s "$tmp/out" ] && awk -F, -v w="$width" 'NF != w { bad = 1 } END { exit !bad }' "$tmp/out"; then
    fail "$name: a partial row was printed"
  elif [ -s "$tmp/out" ] && [ "$(tail -c 1 "$tmp/out" | od -An -c | tr -d ' ')" != '\n' ]; then
    fail "$name: output does not end with a whole line"
  else
    pass "$name (exit $code: $(head -1 "$tmp/err"))"
  fi
}

expect_rejected "ragged row" "line 3: expected 2 values" --motors 2 < <(printf '0.1,0.2\n0.3,0.4\n0.5\n0.6,0.7\n')
expect_rejected "long row" "line 2: expected 2 values" --motors 2 < <(printf '0.1,0.2\n0.3,0.4,0.9\n')
expect_rejected "text" "line 3: value 1 'hello' is not a number" --motors 2 < <(printf '# comment\n0.1,0.2\nhello,0.4\n')
expect_rejected "NaN" "line 2: value 2 'nan' is not a finite number" --motors 2 < <(printf '0.1,0.2\n0.3,nan\n')
expect_rejected "Inf" "line 1: value 2 'Inf' is not a finite number" --motors 2 < <(printf '0.1,Inf\n')
expect_rejected "overflow" "line 2: value 2 '1e400' is not a finite number" --motors 2 < <(printf '0.1,0.2\n0.3,1e400\n')
expect_rejected "empty file" "no sensor rows" --motors 2 < <(printf '')
# Issue 12: a 1 GB line aborted with bad_alloc; 10 MB fields were echoed whole; 0x10 and 1e-400
# passed.
expect_rejected "200 MB line" "line 2: longer than 65536 bytes" --motors 2 < <(printf '0.1,0.2\n'; head -c 200000000 /dev/zero | tr '\0' '1'; printf '\n')
expect_rejected "60 kB field, quoted short" "... (60000 bytes)' is not a number" --motors 2 < <(printf '0.1,0.2\n0.1,'; head -c 60000 /dev/zero | tr '\0' 'x'; printf '\n')
expect_rejected "hex" "line 1: value 1 '0x10' is not a number" --motors 2 < <(printf '0x10,0.2\n')
expect_rejected "underflow" "line 1: value 2 '1e-400' is too small for a double" --motors 2 < <(printf '0.1,1e-400\n')
expect_rejected "comments only" "no sensor rows" --motors 2 < <(printf '# only\n# comments\n\n')
expect_rejected "--motors 0" "--motors" --motors 0 < <(printf '0.1,0.2\n')
expect_rejected "no --motors" "--motors is required" --eps-c 0.1 < <(printf '0.1,0.2\n')
expect_rejected "eps-c out of range" "'eps_c' = -1 is outside [0, 10]" --motors 2 --eps-c -1 < <(printf '0.1,0.2\n')
expect_rejected "learn flag not 0/1" "'learn_model' is a flag" --motors 2 --learn-model 0.5 < <(printf '0.1,0.2\n')
expect_rejected "non-numeric flag value" "--eps-c" --motors 2 --eps-c abc < <(printf '0.1,0.2\n')
expect_rejected "unknown flag" "--eps-x" --motors 2 --eps-x 1 < <(printf '0.1,0.2\n')
expect_rejected "unwritable --state-out" "/nonexistent-dir/state.json" --motors 2 --state-out /nonexistent-dir/state.json < <(printf '0.1,0.2\n')

# 3. --help documents every parameter of the table.
help=$("$replay" --help)
missing=""
for flag in --motors --eps-c --eps-a --damping --reg --clip-c --clip-a --c-init --a-init \
            --init-random --noise --seed --state-out; do
  grep -q -- "$flag" <<< "$help" || missing="$missing $flag"
done
if [ -z "$missing" ]; then pass "--help lists every flag"; else fail "--help lacks$missing"; fi

# 4. More sensors than motors without reg: the output says E = inf and stderr says why.
"$replay" --motors 2 > "$tmp/out" 2> "$tmp/err" < <(printf '0.1,0.2,0.3\n0.2,0.1,0.0\n0.3,0.0,0.1\n')
if [ $? -eq 0 ] && grep -q ',inf$' "$tmp/out" && grep -q -- "--reg > 0" "$tmp/err"; then
  pass "singular L L^T is reported (E = inf, hint to use --reg)"
else
  fail "singular L L^T: $(cat "$tmp/out" "$tmp/err")"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
