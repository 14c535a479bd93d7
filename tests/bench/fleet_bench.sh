#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Fleet benchmark (issue 16): sphere robots at 50 Hz in realtime, as a fleet: one hk-plant
# --robots fleet:N, one hk-controller --robots fleet:N and one hk-monitor --all, three
# participants in all, for 60 s (20 s with --quick), for N = 10, 25, 50, 100, and 150, 200, 256
# while the one before holds. A fleet holds when no robot misses a deadline while both daemons run (the
# plant's motor deadline, the controller's sensor deadline; each controller robot freezes once at
# the end, when the plant stops first: not counted) and every robot is answered for at least 95 %
# of the plant's frames. CPU is each process's CPU time over its own wall time (the monitor and
# the controller live a few seconds longer than the plant), summed. Then the same 10 robots as one process pair each (20 participants), for
# the comparison. Writes OUT/fleet.json:
#   {"cases": [{"robots", "rate_hz", "robot", "deadline_misses", "loop_p99_us", "cpu_percent",
#     "rss_mb", "holds", ...}], "max_robots_50hz": N, "pairs": {...}}
# Usage: fleet_bench.sh OUT_DIR BUILD_DIR [--quick]
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -euo pipefail
out=$1
build=$2
quick=${3:-}
seconds=60
[ "$quick" = "--quick" ] && seconds=20
frames=$((seconds * 50))
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2> /dev/null || true; rm -rf "$tmp"' EXIT
python=$(command -v python3)
# Plant and controller on SCHED_FIFO with locked memory where allowed, as a realtime robot runs.
controller_flags=(--rate 50 --idle-exit 5 --fresh --c-init 0.1 --a-init 0.1 --init-random 0.05
                  --noise 0.05 --realtime-priority)

# CASE_DIR ROBOTS KIND: the case's figures as one JSON object (stdout).
summarise() {
  "$python" - "$@" <<'PY'
import glob, json, os, statistics, sys
case, robots, kind, seconds = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4])
def times(name):  # CPU seconds over the process's life, its wall seconds, its peak RSS in MB
    user, system, rss, wall = open(os.path.join(case, name + ".time")).read().split()[-4:]
    return float(user) + float(system), float(wall), int(rss) / 1024.0
def per_robot(stats):
    return stats.get("per_robot", [stats])
plants = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(case, "plant*.json")))]
controllers = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(case, "controller*.json")))]
robots_p = [r for p in plants for r in per_robot(p)]
robots_c = [r for c in controllers for r in per_robot(c)]
frames = max([p["frames"] for p in plants] or [1])  # a daemon that died wrote no stats
plant_misses = sum(r["deadline_misses"] for r in robots_p)
controller_misses = sum(max(0, r["deadline_misses"] - 1) for r in robots_c)
answered = sorted(r["steps"] / frames for r in robots_c) or [0.0]
cpu = rss = 0.0
daemons = {}
for name in sorted(os.path.basename(f)[:-5] for f in glob.glob(os.path.join(case, "*.time"))):
    c, w, r = times(name)
    cpu += 100 * c / w  # percent of a core over the process's own life
    rss += r
    role = name.rstrip("0123456789")
    d = daemons.setdefault(role, {"processes": 0, "cpu_percent": 0.0, "rss_mb": 0.0})
    d["processes"] += 1
    d["cpu_percent"] = round(d["cpu_percent"] + 100 * c / w, 1)
    d["rss_mb"] = round(d["rss_mb"] + r, 1)
monitor_json = os.path.join(case, "m", "monitor.json")
monitor = json.load(open(monitor_json)) if os.path.exists(monitor_json) else {"robots": {}}
seen = monitor["robots"].values()
loop_p99 = max([p.get("loop_p99_us", 0) for p in plants] + [c.get("loop_p99_us", 0) for c in controllers] + [0])
misses = plant_misses + controller_misses
# Daemons that exited with an error, and those that Fast DDS 2.9.1's lease assertion aborted
# (README: "Fast DDS 2.9.1's lease assertion").
exits = os.path.join(case, "exits")
failed_daemons = len(open(exits).read().split("\n")) - 1 if os.path.exists(exits) else 0
known_abort = "check_remote_participant_liveliness"
lease_aborts = sum(known_abort in open(f, errors="replace").read()
                   for f in glob.glob(os.path.join(case, "*.log")))
holds = misses == 0 and len(robots_c) == robots and answered[0] >= 0.95 and failed_daemons == 0
print(json.dumps({
    "robots": robots, "kind": kind, "rate_hz": 50, "robot": "sphere", "seconds": seconds,
    "participants": len(plants) + len(controllers) + 1,
    "deadline_misses": misses, "plant_deadline_misses": plant_misses,
    "controller_deadline_misses": controller_misses,
    "loop_p99_us": loop_p99,
    "plant_loop_p99_us": max([p.get("loop_p99_us", 0) for p in plants] or [0]),
    "controller_loop_p99_us": max([c.get("loop_p99_us", 0) for c in controllers] or [0]),
    "cpu_percent": round(cpu, 1), "rss_mb": round(rss, 1),
    "cpu_percent_per_robot": round(cpu / robots, 2),
    "daemons": daemons,
    "answered_min": round(answered[0], 4), "answered_median": round(statistics.median(answered), 4),
    "failed_writes": sum(p.get("failed_writes", 0) for p in plants) + sum(c.get("failed_writes", 0) for c in controllers),
    "monitor_robots_seen": len(monitor["robots"]),
    "monitor_missed_frames": sum(r["missed_sensor_frames"] + r["missed_motor_frames"] for r in seen),
    "monitor_states_min": min((r.get("state_samples", 0) for r in seen), default=0),
    "failed_daemons": failed_daemons, "lease_aborts": lease_aborts,
    "holds": holds}))
PY
}

# CASE_DIR DOMAIN: hk-monitor --all in the background ($! is its pid).
start_monitor() {
  /usr/bin/time -f "%U %S %M %e" -o "$1/monitor.time" "$build/monitor/hk-monitor" --all \
    --max-robots 256 --domain $2 --out "$1/m" --view none --idle-exit 5 \
    --figures-every 0 2> "$1/monitor.log" &
}

# ROBOTS: one fleet plant, one fleet controller, one monitor.
run_fleet() {
  local robots=$1 case=$tmp/fleet-$1 domain
  mkdir -p "$case"
  domain=$(hk_pick_domain 200 229)
  start_monitor "$case" $domain
  local monitor=$!
  /usr/bin/time -f "%U %S %M %e" -o "$case/controller.time" "$build/controller/hk-controller" \
    --robots fleet:$robots --domain $domain "${controller_flags[@]}" \
    --stats-json "$case/controller.json" 2> "$case/controller.log" &
  local controller=$!
  sleep 2
  /usr/bin/time -f "%U %S %M %e" -o "$case/plant.time" "$build/plant/hk-plant" --robot sphere \
    --robots fleet:$robots --frames $frames --domain $domain --realtime-priority \
    --stats-json "$case/plant.json" \
    2> "$case/plant.log" || echo "plant $?" >> "$case/exits"
  wait $controller || echo "controller $?" >> "$case/exits"
  wait $monitor || echo "monitor $?" >> "$case/exits"
  summarise "$case" $robots fleet $seconds
}

# ROBOTS: a plant and a controller process per robot, one monitor.
run_pairs() {
  local robots=$1 case=$tmp/pairs-$1 domain pids=()
  mkdir -p "$case"
  domain=$(hk_pick_domain 200 229)
  start_monitor "$case" $domain
  local monitor=$!
  for i in $(seq 1 $robots); do
    /usr/bin/time -f "%U %S %M %e" -o "$case/controller$i.time" "$build/controller/hk-controller" \
      --name r$i --domain $domain "${controller_flags[@]}" \
      --stats-json "$case/controller$i.json" 2> "$case/controller$i.log" &
    pids+=($!)
  done
  sleep 2
  for i in $(seq 1 $robots); do
    /usr/bin/time -f "%U %S %M %e" -o "$case/plant$i.time" "$build/plant/hk-plant" --robot sphere \
      --name r$i --frames $frames --domain $domain --realtime-priority \
      --stats-json "$case/plant$i.json" \
      2> "$case/plant$i.log" &
    pids+=($!)
  done
  for pid in "${pids[@]}" $monitor; do wait $pid || echo "$pid $?" >> "$case/exits"; done
  summarise "$case" $robots pairs $seconds
}

cases=()
largest=0
for robots in 10 25 50 100 150 200 256; do
  # Past 100, only while the case before held.
  previous=${last_case:-0}
  [ $robots -gt 100 ] && [ $largest -lt $previous ] && break
  last_case=$robots
  result=$(run_fleet $robots)
  echo "fleet bench: $result"
  cases+=("$result")
  if [ "$("$python" -c 'import json, sys; print(json.loads(sys.argv[1])["holds"])' "$result")" = True ]; then
    largest=$robots
  fi
done
pairs=$(run_pairs 10)
echo "fleet bench: $pairs"
(IFS=,; printf '{"benchmark": "fleet", "cases": [%s], "max_robots_50hz": %d, "pairs": %s}\n' \
  "${cases[*]}" $largest "$pairs") > "$out/fleet.json"
