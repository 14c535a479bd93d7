#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Fast DDS 2.9.1's lease assertion (README: "Fast DDS 2.9.1's lease assertion"), over repeats:
# the fleet benchmark (fleet_bench.sh --quick: fleets of 10 to 200 robots and ten process pairs)
# RUNS times in a row. Counts the daemons that ran, those that exited with an error and those
# that the assertion aborted. Writes OUT/lease_abort_check.json:
#   {"runs", "daemons", "failed_daemons", "lease_aborts", "max_robots_50hz": [per run]}
# Usage: lease_abort_check.sh OUT_DIR BUILD_DIR RUNS
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$1
build=$2
runs=$3
[[ "$runs" =~ ^[1-9][0-9]?$ ]] || { echo "lease_abort_check.sh: RUNS must be 1 to 99" >&2; exit 2; }
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for ((r = 1; r <= runs; r++)); do
  bash "$here/fleet_bench.sh" "$tmp/run-$r" "$build" --quick > "$tmp/run-$r.log" 2>&1 ||
    echo "lease_abort_check.sh: run $r of the fleet benchmark failed (its log: kept below)" >&2
  echo "lease_abort_check.sh: run $r of $runs done"
done
python3 - "$tmp" "$runs" "$out/lease_abort_check.json" <<'PY'
import json, os, sys
tmp, runs, path = sys.argv[1], int(sys.argv[2]), sys.argv[3]
daemons = failed = aborts = 0
largest, broken = [], []
for r in range(1, runs + 1):
    f = os.path.join(tmp, "run-%d" % r, "fleet.json")
    if not os.path.exists(f):
        broken.append(r)
        sys.stderr.write(open(os.path.join(tmp, "run-%d.log" % r)).read()[-2000:])
        continue
    bench = json.load(open(f))
    for case in bench["cases"] + [bench["pairs"]]:
        daemons += case["participants"]
        failed += case["failed_daemons"]
        aborts += case["lease_aborts"]
    largest.append(bench["max_robots_50hz"])
result = {"runs": runs, "runs_without_result": broken, "daemons": daemons,
          "failed_daemons": failed, "lease_aborts": aborts, "max_robots_50hz": largest}
json.dump(result, open(path, "w"))
print("lease_abort_check.sh: " + json.dumps(result))
PY
