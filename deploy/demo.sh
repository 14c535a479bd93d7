#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The whole system in one command: installs what is missing, builds, runs hk-plant, hk-controller
# and hk-monitor as separate processes over DDS on loopback (lockstep by default: a few simulated
# minutes in seconds), shows the monitor's live view, writes its figures, records and a summary
# into out/demo/, stops every process it started and exits 0. The monitor serves the live
# dashboard on loopback and the demo prints its address (http://127.0.0.1:PORT; a free port, or
# --port P) and the Foxglove address on the same port (ws://127.0.0.1:PORT); --realtime runs the robot at 50 Hz so that the page can be watched as it learns
# (M minutes take M minutes).
#
#   deploy/demo.sh [SCENARIO] [--minutes M] [--realtime] [--port P]
#
# SCENARIO is ROBOT-SENSORS-ENV: sphere-axis-flat (default), sphere-ir-flat, sphere-axis-basin,
# sphere-vertical-basin, sphere-vertical-flat, sphere-ir-basin, wheeled-wheel-flat,
# wheeled-wheel-basin. The controller starts from "do nothing / know nothing" (small C and A)
# with light motor noise.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

scenario=sphere-axis-flat
minutes=3
mode=lockstep
port=0
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes)
      if [ $# -lt 2 ]; then echo "demo.sh: --minutes needs a number of minutes (see --help)" >&2; exit 2; fi
      minutes=$2; shift 2 ;;
    --realtime) mode=realtime; shift ;;
    --port)
      [[ "${2:-}" =~ ^[0-9]{1,5}$ ]] || { echo "demo.sh: --port needs a port number (see --help)" >&2; exit 2; }
      port=$2; shift 2 ;;
    -h|--help) sed -n '3,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "demo.sh: unknown option $1" >&2; exit 2 ;;
    *) scenario=$1; shift ;;
  esac
done
case $minutes in
  '' | *[!0-9]* | 0) echo "demo.sh: --minutes must be a positive whole number, not '$minutes'" >&2; exit 2 ;;
esac
IFS=- read -r robot sensors env <<< "$scenario"
case "$robot-$sensors-$env" in
  sphere-axis-flat|sphere-ir-flat|sphere-axis-basin|sphere-vertical-basin|sphere-vertical-flat|sphere-ir-basin|wheeled-wheel-flat|wheeled-wheel-basin) ;;
  *) echo "demo.sh: unknown scenario '$scenario' (see --help)" >&2; exit 2 ;;
esac

source "$root/deploy/lib.sh"
hk_build hk-plant hk-controller hk-monitor

out=$root/out/demo
hk_fresh_out "$out" || exit 2
frames=$(( minutes * 60 * 50 ))
domain=$(hk_pick_domain 150 199)
echo "demo: $scenario for $minutes simulated minutes ($frames frames at 50 Hz), domain $domain, loopback only"

# The monitor's live view on this terminal (refreshed in place; plain lines when piped).
window=2
[ "$sensors" = ir ] && window=10
terrain=()  # the page draws the basin's contours (the plant's default curvature)
[ "$env" = basin ] && terrain=(--basin-curvature 0.05)
hk_start "$out/monitor.log" /dev/stdout build/monitor/hk-monitor --robot demo --domain $domain \
  --out "$out" --idle-exit 3 --sensor-window $window --sensor-hop 1 --figures-every 30 \
  --http "127.0.0.1:$port" "${terrain[@]}"
monitor_pid=$HK_STARTED
for _ in $(seq 100); do
  url=$(sed -n 's/.*dashboard at \(http:[^ ]*\).*/\1/p' "$out/monitor.log")
  [ -n "$url" ] && break
  kill -0 "$monitor_pid" 2> /dev/null || { echo "demo: hk-monitor stopped: $(tail -n 1 "$out/monitor.log")" >&2; exit 1; }
  sleep 0.1
done
echo "demo: dashboard at ${url:-(none: see $out/monitor.log)}"
foxglove=$(sed -n 's/.*Foxglove at \(ws:[^ ]*\).*/\1/p' "$out/monitor.log")
echo "demo: Foxglove at ${foxglove:-(none: see $out/monitor.log)} (Foxglove or Lichtblick: open connection, Foxglove WebSocket)"
[ "$mode" = lockstep ] || sleep 3  # time to open the page before the robot starts
hk_start "$out/controller.log" /dev/null build/controller/hk-controller --name demo --mode $mode \
  --domain $domain --steps $frames --wait-readers 2 \
  --c-init 0 --a-init 0.1 --init-random 0.05 --noise 0.05 --reg 0.001 --clip-c 0.01 \
  --clip-a 0.1 --damping 0.001 --eps-c 0.1 --eps-a 0.05 --state-every 5 \
  --checkpoint "$out/controller.json" --fresh
hk_start "$out/plant.log" /dev/null build/plant/hk-plant --robot "$robot" --sensors "$sensors" \
  --env "$env" --name demo --mode $mode --domain $domain --frames $frames --wait-readers 2
plant_pid=$HK_STARTED
wait "$plant_pid" || true
wait "$monitor_pid" || true
wait
HK_PIDS=()

records="$out/demo"
steps=$(( $(wc -l < "$records/motors.csv") - 1 ))
awk -F, -v steps=$steps -v scenario=$scenario '
  NR > 1 { block = (NR - 1 < steps / 10) ? "early" : (NR - 1 >= steps * 9 / 10 ? "late" : "");
           if (block != "") { for (i = 3; i <= NF; i++) sq[block] += $i * $i; n[block] += NF - 2 } }
  END { printf "{\"scenario\": \"%s\", \"steps\": %d, \"simulated_s\": %.2f, ", scenario, steps, steps / 50;
        printf "\"motor_rms_first_tenth\": %.4f, \"motor_rms_last_tenth\": %.4f}\n",
               sqrt(sq["early"] / n["early"]), sqrt(sq["late"] / n["late"]) }' \
  "$records/motors.csv" > "$out/summary.json"

tail -n 1 "$out/plant.log"
tail -n 1 "$out/controller.log"
tail -n 1 "$out/monitor.log"
echo "demo: summary $(cat "$out/summary.json")"
echo "demo: figures $(ls "$records"/*.png | tr '\n' ' ')"
echo "demo: records (CSV) and logs in $out/"
