#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The test command: installs what is missing, configures, builds on every core and runs ctest;
# then builds the unit tests again with AddressSanitizer + UBSan and runs them; then builds the
# libFuzzer harnesses with clang and runs each for a bounded time (tests/fuzz).
# Exit status is non-zero on any failure. Build trees: build/, build-sanitize/ and build-fuzz/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=$(nproc)

"$root/deploy/install-deps.sh"

echo "== build (RelWithDebInfo) =="
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j "$jobs"
echo "== ctest =="
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600

echo "== unit tests under AddressSanitizer + UBSan =="
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DHK_SANITIZE=ON
cmake --build build-sanitize -j "$jobs" --target hk_unit_test_binaries
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j "$jobs" -L unit --timeout 900
echo "== fuzzers (libFuzzer, clang) =="
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DHK_FUZZ=ON
cmake --build build-fuzz -j "$jobs" --target hk_fuzzers
ctest --test-dir build-fuzz --output-on-failure -j "$jobs" -L fuzz --timeout 300
echo "== all tests passed =="
