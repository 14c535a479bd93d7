#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Soak test: hk-plant, hk-controller and hk-monitor in realtime mode on the two cores (taskset),
# for a given time, optionally under CPU load and with restart churn. Every 5 s it samples each
# daemon's RSS, CPU time, open file descriptors and threads and the /dev/shm files; the monitor
# records the plant's and the controller's health (deadline misses, overruns, wake-up latency,
# rejected frames). At the end it writes OUT/samples.csv, OUT/summary.json and OUT/soak.png and
# prints the pass criteria. Exit 0 when every criterion holds, 1 when one does not, 2 on usage.
#
#   deploy/soak.sh [--minutes 10 | --seconds S] [--rate 100|1000] [--load] [--churn N]
#                  [--warmup S] [--out out/soak] [--no-build]
#
# --rate 1000 runs the 1 kHz variant (physics step 1 ms). --load adds stress-ng on both cores.
# --churn N kills (SIGKILL) and restarts the plant, N seconds later the controller, and so on.
# Criteria: RSS growth after warm-up under 1 MB per daemon (the monitor's records grow on disk,
# not in memory); no deadline misses beyond those explained by churn (two per restart: the
# other side's) when there is no --load; the controller's learnt state carried across every
# restart (it resumes from its checkpoint at a later step each time); no shared-memory files
# left in /dev/shm after the daemons stop. A killed daemon cannot remove its own shared-memory
# files: before each restart the script runs deploy/shm-clean.sh, as the systemd units do.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
usage() { sed -n '3,18p' "$0" | sed 's/^# \{0,1\}//'; }
seconds=600
rate=100
load=0
churn=0
warmup=""
out=$root/out/soak
build=1
# A number from the command line is checked before any arithmetic sees it (bash evaluates a
# variable's text there, command substitutions in subscripts included).
whole() { [[ "$2" =~ ^[0-9]{1,7}$ ]] || { echo "soak.sh: $1 needs a whole number, not '$2'" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) whole --minutes "${2:-}"; seconds=$(( 10#$2 * 60 )); shift 2 ;;
    --seconds) whole --seconds "${2:-}"; seconds=$((10#$2)); shift 2 ;;
    --rate) rate=${2:-}; shift 2 ;;
    --load) load=1; shift ;;
    --churn) whole --churn "${2:-}"; churn=$((10#$2)); shift 2 ;;
    --warmup) whole --warmup "${2:-}"; warmup=$((10#$2)); shift 2 ;;
    --out) out=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "soak.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
done
case "$rate" in 100) step=0.01 ;; 1000) step=0.001 ;; *) echo "soak.sh: --rate 100 or 1000" >&2; exit 2 ;; esac
[ -n "$warmup" ] || warmup=$(( seconds / 5 < 60 ? seconds / 5 : 60 ))
bin=${HK_BIN:-$root/build}
source "$root/deploy/lib.sh"
[ "$build" = 0 ] || hk_build hk-plant hk-controller hk-monitor
if [ "$load" = 1 ] && ! command -v stress-ng > /dev/null; then
  echo "soak.sh: --load needs stress-ng (deploy/install-deps.sh installs it)" >&2
  exit 2
fi

hk_fresh_out "$out" || exit 2
robot=soak
domain=$(hk_pick_domain 200 229)
ls /dev/shm | grep -E '^fastrtps_|^sem.fastrtps_|^fast_datasharing' | sort > "$out/shm_before.txt" || true
echo "soak: ${seconds} s at $rate Hz, load $load, churn ${churn:-0} s, warm-up $warmup s, domain $domain; $out"

declare -A pid
start_plant() {
  hk_start "$out/plant.log" "$out/plant.log" taskset -c 0 "$bin/plant/hk-plant" --robot sphere \
    --sensors axis --env flat --name $robot --mode realtime --step $step --control-interval 1 \
    --domain $domain --noise 0.01 --realtime-priority
  pid[plant]=$HK_STARTED
}
start_controller() {
  hk_start "$out/controller.log" "$out/controller.log" taskset -c 1 \
    "$bin/controller/hk-controller" --name $robot --mode realtime --rate $rate \
    --domain $domain --checkpoint "$out/checkpoint.json" --checkpoint-every $(( rate * 2 )) \
    --c-init 0 --a-init 0.1 --init-random 0.05 --noise 0.05 --reg 0.001 --clip-c 0.01 \
    --sensor-deadline 0.5 --realtime-priority
  pid[controller]=$HK_STARTED
}

hk_start "$out/monitor.log" /dev/null taskset -c 0 "$bin/monitor/hk-monitor" --robot $robot \
  --domain $domain --out "$out/monitor" --view none --figures-every 0 --no-figures
pid[monitor]=$HK_STARTED
start_controller
start_plant
if [ "$load" = 1 ]; then
  hk_start "$out/stress.log" "$out/stress.log" stress-ng --cpu 2 --cpu-load 80 --timeout "${seconds}s"
fi

sample() {  # t
  local t=$1 role p rss cpu fds threads shm
  shm=$(ls /dev/shm | grep -c -E '^fastrtps_|^sem.fastrtps_|^fast_datasharing' || true)
  for role in plant controller monitor; do
    p=${pid[$role]}
    [ -r "/proc/$p/status" ] || continue
    rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$p/status")
    threads=$(awk '/^Threads:/ { print $2 }' "/proc/$p/status")
    cpu=$(awk -v hz="$(getconf CLK_TCK)" '{ print ($14 + $15) / hz }' "/proc/$p/stat")
    fds=$(ls "/proc/$p/fd" 2> /dev/null | wc -l)
    echo "$t,$role,$p,$rss,$cpu,$fds,$threads,$shm" >> "$out/samples.csv"
  done
}
echo "t,role,pid,rss_kb,cpu_s,fds,threads,shm_files" > "$out/samples.csv"
restarts=0
next_churn=$churn
churn_role=plant
t0=$(date +%s)
while :; do
  sleep 5
  t=$(( $(date +%s) - t0 ))
  if [ "$churn" -gt 0 ] && [ "$t" -ge "$next_churn" ] && [ "$t" -lt "$seconds" ]; then
    kill -KILL "${pid[$churn_role]}" 2> /dev/null || true
    wait "${pid[$churn_role]}" 2> /dev/null || true
    echo "soak: t = $t s: killed the $churn_role (SIGKILL), restarting it"
    echo "$t,$churn_role" >> "$out/restarts.csv"
    # As the systemd units do before a start: remove the killed process's shared-memory files.
    "$root/deploy/shm-clean.sh" >> "$out/shm-clean.log" 2>&1 || true
    if [ "$churn_role" = plant ]; then start_plant; churn_role=controller; else start_controller; churn_role=plant; fi
    restarts=$(( restarts + 1 ))
    next_churn=$(( next_churn + churn ))
  fi
  sample $t
  [ "$t" -ge "$seconds" ] && break
done
hk_stop_all
sleep 1
ls /dev/shm | grep -E '^fastrtps_|^sem.fastrtps_|^fast_datasharing' | sort > "$out/shm_after.txt" || true
comm -13 "$out/shm_before.txt" "$out/shm_after.txt" > "$out/shm_left_at_stop.txt"
"$root/deploy/shm-clean.sh" >> "$out/shm-clean.log" 2>&1 || true
ls /dev/shm | grep -E '^fastrtps_|^sem.fastrtps_|^fast_datasharing' | sort > "$out/shm_after.txt" || true
comm -13 "$out/shm_before.txt" "$out/shm_after.txt" > "$out/shm_stale.txt"
shm_before=$(wc -l < "$out/shm_before.txt")
shm_after=$(( shm_before + $(wc -l < "$out/shm_stale.txt") ))

status=0
left_at_stop=$(wc -l < "$out/shm_left_at_stop.txt")
python3 - "$out" "$warmup" "$load" "$restarts" "$shm_before" "$shm_after" "$seconds" "$rate" "$left_at_stop" <<'PY' || status=$?
import csv, json, re, sys
out, warmup, load, restarts, shm_before, shm_after, seconds, rate, left_at_stop = sys.argv[1:]
warmup, load, restarts = float(warmup), load == "1", int(restarts)
rows = list(csv.DictReader(open(f"{out}/samples.csv")))
criteria = []
def criterion(name, value, threshold, holds, meaning):
    criteria.append({"name": name, "value": value, "threshold": threshold, "holds": bool(holds),
                     "meaning": meaning})
# RSS growth per daemon instance, from its first sample past its own warm-up (a restarted
# daemon warms up again) to its last.
growth = {}
for role in ("plant", "controller", "monitor"):
    by_pid, first_t = {}, {}
    for r in rows:
        if r["role"] != role:
            continue
        first_t.setdefault(r["pid"], float(r["t"]))
        if float(r["t"]) - first_t[r["pid"]] >= warmup:
            by_pid.setdefault(r["pid"], []).append(int(r["rss_kb"]))
    runs = [v for v in by_pid.values() if len(v) >= 3]
    growth[role] = max((v[-1] - v[0] for v in runs), default=0)
    criterion(f"rss_growth_kb_{role}", growth[role], 1024, growth[role] < 1024,
              f"RSS growth of the {role} after the warm-up (KB, longest-lived instances)")
# Deadline misses from the health the monitor recorded (cumulative per daemon instance).
misses = {0: 0, 1: 0}
try:
    last = {}
    for r in csv.DictReader(open(f"{out}/monitor/soak/health.csv")):
        d = int(r["daemon"])
        if d in misses:
            m = int(r["deadline_misses"])
            if m < last.get(d, 0):  # a restarted daemon counts from 0 again
                misses[d] += last[d]
            last[d] = m
    for d, m in last.items():
        misses[d] += m
except FileNotFoundError:
    pass
total = misses[0] + misses[1]
explained = 2 * restarts
if not load:
    criterion("unexplained_deadline_misses", max(0, total - explained), 0,
              total <= explained,
              f"deadline misses of plant and controller ({total}) beyond two per restart ({explained})")
# The learnt state across restarts: each controller start after the first resumes at a later step.
steps = [int(m.group(1)) for m in re.finditer(r"resumed from checkpoint .* at step (\d+)",
                                                open(f"{out}/controller.log").read())]
controller_restarts = sum(1 for line in open(f"{out}/restarts.csv")
                          if line.strip().endswith("controller")) if restarts else 0
carried = len(steps) == controller_restarts and all(s > 0 for s in steps) and steps == sorted(steps)
criterion("state_carried_across_restarts", len(steps), controller_restarts, carried,
          f"controller restarts resumed from the checkpoint (steps {steps})")
criterion("stale_shm_files", int(shm_after) - int(shm_before), 0, int(shm_after) <= int(shm_before),
          "Fast DDS files in /dev/shm that were not there before, after the daemons stopped and "
          f"deploy/shm-clean.sh ran ({left_at_stop} were left at the stop, by killed daemons)")
holds = all(c["holds"] for c in criteria)
summary = {"holds": holds, "criteria": criteria, "seconds": int(seconds), "rate_hz": int(rate),
           "load": load, "restarts": restarts, "shm_files_left_at_stop": int(left_at_stop), "deadline_misses": {"plant": misses[0], "controller": misses[1]}}
json.dump(summary, open(f"{out}/summary.json", "w"), indent=2)
for c in criteria:
    print(f"soak: {c['name']:32s} {c['value']!s:>10} (threshold {c['threshold']}) "
          f"{'holds' if c['holds'] else 'DOES NOT HOLD'}")
print("soak: " + ("every criterion holds" if holds else "not every criterion holds"))
sys.exit(0 if holds else 1)
PY
if command -v gnuplot > /dev/null; then
  gnuplot <<GP 2> "$out/figure.log" || true
set terminal pngcairo size 1200,700 noenhanced
set output "$out/soak.png"
set datafile separator ","
set multiplot layout 2,1 title "soak: $rate Hz, ${seconds} s"
set key outside right
set ylabel "RSS (KB)"
plot for [r in "plant controller monitor"] "$out/samples.csv" using (strcol(2) eq r ? \$1 : NaN):4 with linespoints title r
set ylabel "CPU (s)"
set xlabel "time (s)"
plot for [r in "plant controller monitor"] "$out/samples.csv" using (strcol(2) eq r ? \$1 : NaN):5 with linespoints title r
unset multiplot
GP
fi
echo "soak: $out/summary.json, $out/samples.csv, $out/soak.png"
exit $status
