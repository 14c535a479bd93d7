#!/usr/bin/env bash
# The whole system in one command: installs what is missing, builds, runs hk-plant and
# hk-controller as separate processes over DDS on loopback (lockstep, a few simulated minutes),
# shows the controller's progress live, writes figures and a summary into out/demo/, stops every
# process it started and exits 0.
#
#   deploy/demo.sh [SCENARIO] [--minutes M]
#
# SCENARIO is ROBOT-SENSORS-ENV: sphere-axis-flat (default), sphere-ir-flat, sphere-axis-basin,
# sphere-ir-basin, wheeled-wheel-flat, wheeled-wheel-basin. The controller starts from "do
# nothing / know nothing" (small C and A) with light motor noise.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

scenario=sphere-axis-flat
minutes=3
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) minutes=$2; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "demo.sh: unknown option $1" >&2; exit 2 ;;
    *) scenario=$1; shift ;;
  esac
done
IFS=- read -r robot sensors env <<< "$scenario"
case "$robot-$sensors-$env" in
  sphere-axis-flat|sphere-ir-flat|sphere-axis-basin|sphere-ir-basin|wheeled-wheel-flat|wheeled-wheel-basin) ;;
  *) echo "demo.sh: unknown scenario '$scenario' (see --help)" >&2; exit 2 ;;
esac

"$root/deploy/install-deps.sh"
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build build -j "$(nproc)" --target hk-plant hk-controller

out=out/demo
mkdir -p "$out"
rm -f "$out"/*.csv "$out"/*.log "$out"/*.png "$out"/summary.json "$out"/controller.json
frames=$(( minutes * 60 * 50 ))
domain=$(( 150 + $$ % 50 ))
echo "demo: $scenario for $minutes simulated minutes ($frames frames at 50 Hz), domain $domain, loopback only"

pids=()
stop_all() { for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done; wait 2> /dev/null || true; }
trap stop_all EXIT

build/controller/hk-controller --name demo --mode lockstep --domain $domain --steps $frames \
  --c-init 0.1 --a-init 0.1 --init-random 0.05 --noise 0.05 --reg 0.001 --clip-c 0.01 \
  --clip-a 0.1 --damping 0.001 --checkpoint "$out/controller.json" --fresh \
  --record-sensors "$out/sensors.csv" --record-motors "$out/motors.csv" 2> "$out/controller.log" &
pids+=($!)
build/plant/hk-plant --robot "$robot" --sensors "$sensors" --env "$env" --name demo --mode lockstep \
  --domain $domain --frames $frames 2> "$out/plant.log" &
plant_pid=$!
pids+=($plant_pid)

# Live view: one line a second from the controller's record.
while kill -0 "$plant_pid" 2> /dev/null; do
  sleep 1
  [ -s "$out/motors.csv" ] || continue
  tail -n 51 "$out/motors.csv" | head -n 50 | awk -F, -v total=$frames '
    $1 ~ /^[0-9]+$/ { n++; for (i = 2; i < NF; i++) s += $i * $i; m = NF - 2; step = $1; e = $NF }
    END { if (n) printf "demo: step %6d / %d  t = %6.1f s  motor RMS %.3f  E %.3g\n",
                        step, total, step / 50, sqrt(s / (n * m)), e }'
done
wait "$plant_pid" || true
wait
pids=()

steps=$(( $(wc -l < "$out/motors.csv") - 1 ))
awk -F, -v steps=$steps -v scenario=$scenario '
  NR > 1 { block = ($1 < steps / 10) ? "early" : ($1 >= steps * 9 / 10 ? "late" : "");
           if (block != "") { for (i = 2; i < NF; i++) sq[block] += $i * $i; n[block] += NF - 2 } }
  END { printf "{\"scenario\": \"%s\", \"steps\": %d, \"simulated_s\": %.2f, ", scenario, steps, steps / 50;
        printf "\"motor_rms_first_tenth\": %.4f, \"motor_rms_last_tenth\": %.4f}\n",
               sqrt(sq["early"] / n["early"]), sqrt(sq["late"] / n["late"]) }' \
  "$out/motors.csv" > "$out/summary.json"

columns=$(head -1 "$out/motors.csv" | awk -F, '{ print NF }')
gnuplot <<GNUPLOT
set terminal pngcairo size 1200,500 noenhanced
set datafile separator ","
set key outside right
set xlabel "time (s)"
set output "$out/motors.png"
set title "$scenario: motor values y_i (controller output)"
plot for [i=2:$((columns - 1))] "$out/motors.csv" using (\$1/50):i with lines title columnheader(i)
set output "$out/sensors.png"
set title "$scenario: sensor values x_i"
plot for [i=1:$(head -1 "$out/sensors.csv" | awk -F, '{ print NF }')] "$out/sensors.csv" using (\$0/50):i with lines title sprintf("x%d", i - 1)
set output "$out/error.png"
set logscale y
set title "$scenario: time-loop error E (Eq. 8)"
plot "$out/motors.csv" using (\$1/50):$columns with lines title "E"
GNUPLOT

tail -n 1 "$out/plant.log"
tail -n 1 "$out/controller.log"
echo "demo: summary $(cat "$out/summary.json")"
echo "demo: figures $out/motors.png $out/sensors.png $out/error.png; logs and records in $out/"
