#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Benchmarks (numbers, not pass/fail): builds in Release with -O3 -march=native into
# build-bench/ and writes JSON results into out/bench/. Options: --quick (fewer repetitions);
# --lease-aborts N: only the fleet benchmark, quick, N times in a row (lease_abort_check.json).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
quick=""
lease_runs=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick="--quick"; shift ;;
    --lease-aborts) [[ "${2:-}" =~ ^[1-9][0-9]?$ ]] ||
                      { echo "bench.sh: --lease-aborts needs 1 to 99 runs" >&2; exit 2; }
                    lease_runs=$2; shift 2 ;;
    -h|--help) sed -n '3,5p' "$0" | sed 's/^# //'; exit 0 ;;
    *) echo "bench.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

"$root/deploy/install-deps.sh"
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DHK_NATIVE=ON -DCMAKE_CXX_FLAGS_RELEASE="-O3 -DNDEBUG"
cmake --build build-bench -j "$(nproc)" --target hk_controller_bench hk_plant_bench \
  hk_dds_ping_pong hk-plant hk-controller hk-monitor
mkdir -p out/bench
if [ -n "$lease_runs" ]; then
  bash tests/bench/lease_abort_check.sh out/bench build-bench "$lease_runs"
  exit 0
fi
# One core, as the controller daemon runs; taskset keeps the scheduler from moving it.
taskset -c 1 build-bench/tests/bench/hk_controller_bench out/bench/controller.json $quick
taskset -c 1 build-bench/tests/bench/hk_plant_bench out/bench/plant.json $quick
bash tests/bench/runtime_bench.sh out/bench build-bench $quick
bash tests/bench/monitor_bench.sh out/bench build-bench $quick
bash tests/bench/fleet_bench.sh out/bench build-bench $quick
bash tests/bench/dashboard_bench.sh out/bench build-bench dashboard/web/node_modules $quick
echo "bench.sh: wrote out/bench/controller.json, plant.json, runtime.json, monitor.json, fleet.json and dashboard.json"
