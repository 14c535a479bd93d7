#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Monitor benchmark: hk-monitor's CPU time per second of monitored data (simulated seconds at
# 50 Hz, summed over robots), following 1 and then 10 lockstep plant/controller pairs (sphere with
# axis sensors, state every 5 steps), with the records written and the figures rendered at exit
# (gnuplot runs in a child process: its CPU is reported apart). Writes OUT/monitor.json.
# Usage: monitor_bench.sh OUT_DIR BUILD_DIR [--quick]
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -euo pipefail
out=$1
build=$2
quick=${3:-}
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2> /dev/null || true; rm -rf "$tmp"' EXIT
frames=3000
[ "$quick" = "--quick" ] && frames=1000
results=()
for robots in 1 10; do
  domain=$(hk_pick_domain 200 229)
  /usr/bin/time -f "%U %S" -o "$tmp/time-$robots" "$build/monitor/hk-monitor" --all \
    --domain $domain --out "$tmp/m$robots" --view none --idle-exit 3 --figures-every 0 \
    2> "$tmp/monitor-$robots.log" &
  monitor=$!
  sleep 1
  pairs=()
  for i in $(seq 1 $robots); do
    "$build/controller/hk-controller" --name r$i --mode lockstep --steps $frames --domain $domain \
      --idle-exit 30 --c-init 0.1 --a-init 0.1 --init-random 0.05 --noise 0.05 --state-every 5 2> /dev/null &
    pairs+=($!)
    "$build/plant/hk-plant" --robot sphere --name r$i --mode lockstep --frames $frames \
      --answer-timeout 30 --domain $domain 2> /dev/null &
    pairs+=($!)
  done
  wait "${pairs[@]}"
  wait $monitor
  "$(command -v python3)" - "$tmp/m$robots/monitor.json" "$tmp/time-$robots" $robots > "$tmp/r$robots.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
user, system = map(float, open(sys.argv[2]).read().split()[-2:])
frames = sum(r["sensor_frames"] for r in m["robots"].values())
missed = sum(r["missed_sensor_frames"] + r["missed_motor_frames"] for r in m["robots"].values())
seconds = frames / 50.0
print(json.dumps({"robots": int(sys.argv[3]), "robots_seen": len(m["robots"]),
                  "monitored_simulated_s": seconds, "monitor_cpu_s": m["cpu_s"],
                  "monitor_cpu_ms_per_monitored_s": 1000 * m["cpu_s"] / seconds,
                  "with_gnuplot_cpu_s": user + system, "missed_frames": missed}))
PY
  results+=("$(cat "$tmp/r$robots.json")")
  echo "monitor bench: $(cat "$tmp/r$robots.json")"
done
printf '{"benchmark": "monitor", "frames_per_robot": %d, "runs": [%s, %s]}\n' $frames \
  "${results[0]}" "${results[1]}" > "$out/monitor.json"
