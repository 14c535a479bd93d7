#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Every binary answers --version with its name, the project's version and the wire contract's,
# exits 0 and needs no other flag: "hk-plant 0.6.0 (wire contract 2)"; and every usage error exits
# 2, the one usage status (CLI11's own codes differ by error).
# Usage: version_test.sh BUILD_DIR VERSION WIRE_VERSION
set -u
build=$1
version=$2
wire=$3
failed=0
for binary in plant/hk-plant controller/hk-controller controller/hk-param controller/hk-replay \
  monitor/hk-monitor monitor/hk-signatures experiment/hk-experiment; do
  name=$(basename "$binary")
  out=$("$build/$binary" --version 2>&1)
  status=$?
  if [ $status -eq 0 ] && [ "$out" = "$name $version (wire contract $wire)" ]; then
    echo "ok   $out"
  else
    echo "FAIL $name --version: exit $status, '$out'"
    failed=1
  fi
  "$build/$binary" --no-such-flag > /dev/null 2>&1
  status=$?
  if [ $status -eq 2 ]; then
    echo "ok   $name --no-such-flag: exit 2"
  else
    echo "FAIL $name --no-such-flag: exit $status, not 2"
    failed=1
  fi
done
exit $failed
