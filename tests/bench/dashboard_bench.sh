#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Dashboard benchmark: hk-monitor's CPU following ROBOTS sphere robots in realtime at 50 Hz (plant
# and controller daemons each) for SECONDS, without the dashboard and then with it serving 3
# pages in headless Chromium; and the latency from a sensor frame's publication to the page
# drawing it (median and p99 over every frame the pages drew: of the frame's newest sample, and of
# its oldest, which also waited for the monitor's --http-every tick). Writes OUT/dashboard.json,
# and the same under "dashboard" in OUT/monitor.json when monitor_bench.sh wrote it.
# Usage: dashboard_bench.sh OUT_DIR BUILD_DIR NODE_MODULES [--quick]
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -euo pipefail
out=$1
build=$2
node_modules=$(cd "$3" && pwd)
quick=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
# Only the script itself cleans up (not a subshell of it that exits).
cleanup() { [ "$BASHPID" = "$$" ] || return 0; kill $(jobs -p) 2> /dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
robots=${HK_BENCH_ROBOTS:-10}
seconds=40
[ "$quick" = "--quick" ] && seconds=15
frames=$((seconds * 50))
runs=()
for clients in 0 ${HK_BENCH_PAGES:-3}; do
  domain=$(hk_pick_domain 200 229)
  http=()
  [ $clients -gt 0 ] && http=(--http 127.0.0.1:0)
  "$build/monitor/hk-monitor" --all --domain $domain --out "$tmp/m$clients" --view none \
    --idle-exit 3 --no-figures "${http[@]}" 2> "$tmp/monitor-$clients.log" &
  monitor=$!
  sleep 1
  controllers=()
  plants=()
  for i in $(seq 1 $robots); do
    timeout $((seconds + 60)) "$build/controller/hk-controller" --name r$i --domain $domain \
      --c-init 0 --a-init 0.1 --init-random 0.05 --noise 0.05 --state-every 5 2> /dev/null &
    controllers+=($!)
    timeout $((seconds + 60)) "$build/plant/hk-plant" --robot sphere --name r$i --frames $frames \
      --domain $domain 2> /dev/null &
    plants+=($!)
  done
  echo '[]' > "$tmp/pages-$clients.json"
  if [ $clients -gt 0 ]; then
    url=$(sed -n 's/.*dashboard at \(http:[^ ]*\).*/\1/p' "$tmp/monitor-$clients.log")
    HK_NODE_MODULES=$node_modules timeout $((seconds + 60)) node "$here/dashboard_pages.mjs" "$url" \
      $clients $((seconds - 10)) > "$tmp/pages-$clients.json"
  fi
  wait "${plants[@]}" || true  # --frames: each ends by itself after SECONDS
  kill -TERM "${controllers[@]}" 2> /dev/null || true
  wait "${controllers[@]}" || true
  wait $monitor
  python3 - "$tmp/m$clients/monitor.json" "$tmp/pages-$clients.json" $clients $seconds \
    > "$tmp/run-$clients.json" << 'PY'
import json, sys
m = json.load(open(sys.argv[1]))
pages = json.load(open(sys.argv[2]))
def pct(values, q):
    v = sorted(values)
    return round(v[min(len(v) - 1, int(q * len(v)))], 1) if v else None
first = [x for p in pages for x in p["latency_ms"]["first"]]
last = [x for p in pages for x in p["latency_ms"]["last"]]
# The same after each page's first 10 s (its start-up, with three browsers launching beside the
# robots): whether the tail is the start or a steady one.
steady = [x for p in pages for x, at in zip(p["latency_ms"]["last"], p["latency_ms"].get("at_s", []))
          if at >= 10]
run = {"clients": int(sys.argv[3]), "robots_seen": len(m["robots"]),
       "monitor_cpu_percent": round(100 * m["cpu_s"] / float(sys.argv[4]), 1),
       "missed_frames": sum(r["missed_sensor_frames"] for r in m["robots"].values())}
if pages:
    run.update({"latency_newest_sample_ms": {"median": pct(last, 0.5), "p99": pct(last, 0.99)},
                "latency_oldest_sample_ms": {"median": pct(first, 0.5), "p99": pct(first, 0.99)},
                "latency_newest_sample_after_10s_ms": {"median": pct(steady, 0.5), "p99": pct(steady, 0.99)},
                "frames_drawn": len(last),
                "page_busy_ms": [p["busy_ms"] for p in pages], "frames_dropped_for_pages": sum(p["dropped"] for p in pages),
                "dashboard": m.get("dashboard")})
print(json.dumps(run))
PY
  runs+=("$(cat "$tmp/run-$clients.json")")
  echo "dashboard bench: $(cat "$tmp/run-$clients.json")"
done
printf '{"benchmark": "dashboard", "robots": %d, "rate_hz": 50, "seconds": %d, "runs": [%s, %s]}\n' \
  $robots $seconds "${runs[0]}" "${runs[1]}" > "$out/dashboard.json"
# The issue's place for it: out/bench/monitor.json (monitor_bench.sh's), under "dashboard".
[ -s "$out/monitor.json" ] && python3 - "$out/monitor.json" "$out/dashboard.json" << 'PY'
import json, sys
monitor = json.load(open(sys.argv[1]))
monitor["dashboard"] = json.load(open(sys.argv[2]))
json.dump(monitor, open(sys.argv[1], "w"), indent=2)
PY
