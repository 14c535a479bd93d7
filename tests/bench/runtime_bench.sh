#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runtime benchmark: the distributed loop against bare baselines measured in the same run.
#   latency     plant -> controller -> plant round trip (lockstep, hk-plant's own measurement)
#               against a bare Fast DDS ping-pong of the same types, payload, QoS and profile;
#               three alternating rounds, medians of their p50 and p99
#   wake-up     hk-controller's loop at 1 kHz with SCHED_FIFO against cyclictest -p 80 -i 1000
#   throughput  lockstep frames per second, wheeled robot and sphere, against the ping-pong rate
#   cpu         CPU seconds per simulated minute of each daemon at 50 Hz realtime
#   snake_1khz  the 20-motor snake (11 segments, two axes per joint) in realtime at 1 kHz end to
#               end (physics step 1 ms, a sensor frame every step), plant and controller as
#               separate daemons with SCHED_FIFO and the monitor on the robot, for 10 minutes
#               (--quick: 20 s): deadline misses, wake-up and loop latency percentiles and CPU
#               per daemon
# Writes OUT/runtime.json. Usage: runtime_bench.sh OUT_DIR BUILD_DIR [--quick]
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -euo pipefail
out=$1
build=$2
quick=${3:-}
plant=$build/plant/hk-plant
controller=$build/controller/hk-controller
pingpong=$build/tests/bench/hk_dds_ping_pong
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2> /dev/null || true; rm -rf "$tmp"' EXIT
domain=$(hk_pick_domain 200 229)
frames=3000
rounds=5
wake_s=10
snake_s=600
[ "$quick" = "--quick" ] && frames=1000 && rounds=1 && wake_s=3 && snake_s=20
monitor=$build/monitor/hk-monitor

for r in $(seq 1 $rounds); do
  "$pingpong" --role pong --domain $domain --seconds 60 > /dev/null 2>&1 &
  pong=$!
  "$pingpong" --role ping --domain $domain --iterations $frames --out "$tmp/pingpong-$r.json" > /dev/null
  kill $pong; wait $pong 2> /dev/null || true
  for robot in sphere wheeled; do
    "$controller" --name bench --mode lockstep --domain $domain --steps $frames 2> /dev/null &
    c=$!
    "$plant" --robot $robot --name bench --mode lockstep --domain $domain --frames $frames \
      --stats-json "$tmp/lockstep-$robot-$r.json" 2> /dev/null
    wait $c
  done
done

# Wake-up latency at 1 kHz: our loop, then cyclictest, both SCHED_FIFO priority 80.
"$controller" --name wake --mode realtime --rate 1000 --realtime-priority --domain $domain \
  --idle-exit $wake_s --stats-json "$tmp/wakeup.json" 2> "$tmp/wakeup.log"
cyclic_loops=$(( wake_s * 1000 ))
if command -v cyclictest > /dev/null; then
  cyclictest -m -p 80 -i 1000 -l $cyclic_loops -h 5000 -q > "$tmp/cyclictest.txt" 2> /dev/null || true
fi

# CPU per simulated minute at 50 Hz realtime (15 s of wall time).
"$controller" --name cpu --mode realtime --rate 50 --domain $domain --idle-exit 1 \
  --stats-json "$tmp/cpu-controller.json" 2> /dev/null &
c=$!
"$plant" --name cpu --mode realtime --domain $domain --frames 750 --stats-json "$tmp/cpu-plant.json" 2> /dev/null
wait $c

# The 20-motor snake at 1 kHz, with the monitor. Every wait is bounded: the controller leaves 3 s
# after the plant's last frame, the monitor 5 s after, and the whole case after snake_s + 60 s.
"$monitor" --robot snake1k --domain $domain --out "$tmp/snake-monitor" --view none --idle-exit 5 \
  --figures-every 0 --no-figures 2> "$tmp/snake-monitor.log" &
snake_monitor=$!
# The machine's own stalls over the same minutes: cyclictest beside the daemons, one priority below.
if command -v cyclictest > /dev/null; then
  timeout $((snake_s + 60)) cyclictest -m -p 79 -i 1000 -l $((snake_s * 1000)) -h 30000 -q \
    > "$tmp/snake-cyclictest.txt" 2> /dev/null &
fi
timeout $((snake_s + 60)) "$controller" --name snake1k --mode realtime --rate 1000 --realtime-priority \
  --domain $domain --idle-exit 3 --c-init 0 --a-init 0.1 --init-random 0.05 --noise 0.05 \
  --stats-json "$tmp/snake-controller.json" 2> "$tmp/snake-controller.log" &
snake_controller=$!
timeout $((snake_s + 60)) "$plant" --robot snake --segments 11 --snake-axes 2 --name snake1k \
  --mode realtime --step 0.001 --control-interval 1 --realtime-priority --domain $domain \
  --wait-readers 2 --frames $((snake_s * 1000)) --stats-json "$tmp/snake-plant.json" \
  2> "$tmp/snake-plant.log"
wait $snake_controller || true
wait $snake_monitor || true
wait || true

/usr/bin/python3 - "$tmp" "$out/runtime.json" $rounds <<'PY'
import json, statistics, sys, os
tmp, path, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
load = lambda name: json.load(open(os.path.join(tmp, name)))
pp = [load(f"pingpong-{r}.json") for r in range(1, rounds + 1)]
ls = {robot: [load(f"lockstep-{robot}-{r}.json") for r in range(1, rounds + 1)] for robot in ("sphere", "wheeled")}
med = lambda rows, key: statistics.median(row[key] for row in rows)

def cyclictest_histogram(file):
    counts = {}
    if not os.path.exists(file):
        return None
    for line in open(file):
        parts = line.split()
        if len(parts) >= 2 and parts[0].isdigit() and parts[1].isdigit():
            counts[int(parts[0])] = counts.get(int(parts[0]), 0) + int(parts[1])
    total = sum(counts.values())
    if total == 0:
        return None
    def quantile(q):
        seen = 0
        for us in sorted(counts):
            seen += counts[us]
            if seen >= q * total:
                return float(us)
        return float(max(counts))
    return {"samples": total, "p50_us": quantile(0.5), "p99_us": quantile(0.99), "max_us": float(max(counts))}

ours = {"p50_us": med(ls["sphere"], "round_trip_p50_us"), "p99_us": med(ls["sphere"], "round_trip_p99_us")}
bare = {"p50_us": med(pp, "round_trip_p50_us"), "p99_us": med(pp, "round_trip_p99_us")}
wake = load("wakeup.json")
cyc = cyclictest_histogram(os.path.join(tmp, "cyclictest.txt"))
cpu_p, cpu_c = load("cpu-plant.json"), load("cpu-controller.json")
sim_min = cpu_p["simulated_s"] / 60
result = {
    "latency": {"ours_plant_controller_plant": ours, "bare_ping_pong": bare, "rounds": rounds},
    "latency_ratio_median": ours["p50_us"] / bare["p50_us"],
    "latency_ratio_p99": ours["p99_us"] / bare["p99_us"],
    "wakeup_1khz": {"ours": {"p50_us": wake["wakeup_p50_us"], "p99_us": wake["wakeup_p99_us"],
                             "max_us": wake["wakeup_max_us"], "ticks": wake["loop_ticks"],
                             "overruns": wake["overruns"]},
                    "cyclictest": cyc},
    "wakeup_ratio_p99": (wake["wakeup_p99_us"] / cyc["p99_us"]) if cyc and cyc["p99_us"] > 0 else None,
    "lockstep_throughput": {robot: {"frames_per_s": med(rows, "frames_per_s")} for robot, rows in ls.items()},
    "bare_ping_pong_per_s": med(pp, "round_trips_per_s"),
    "cpu_s_per_simulated_minute_50hz": {"plant": cpu_p["cpu_s"] / sim_min, "controller": cpu_c["cpu_s"] / sim_min},
    "raw": {"ping_pong": pp, "lockstep": ls, "wakeup": wake, "cpu_plant": cpu_p, "cpu_controller": cpu_c},
}
def snake_case():
    try:
        p, c, m = load("snake-plant.json"), load("snake-controller.json"), load("snake-monitor/monitor.json")
    except (OSError, ValueError) as e:
        return {"error": f"a daemon of the 1 kHz snake run left no stats: {e}"}
    loop = lambda s: {k: s[k] for k in ("loop_ticks", "overruns", "wakeup_p50_us", "wakeup_p99_us",
                                       "wakeup_max_us", "loop_p50_us", "loop_p99_us", "loop_max_us")}
    cpu = lambda s: 100 * s["cpu_s"] / s["wall_s"] if s.get("wall_s") else None
    return {"robot": "snake, 11 segments, 2 axes per joint", "motors": 20, "rate_hz": 1000,
            "wall_s": p["wall_s"], "frames": p["frames"],
            "plant": dict(loop(p), deadline_misses=p["deadline_misses"], safe_state_resumes=p["safe_state_resumes"],
                          cpu_percent=cpu(p)),
            "controller": dict(loop(c), deadline_misses=c["deadline_misses"], answers=c["answers"], cpu_percent=cpu(c)),
            "monitor": {"cpu_percent": 100 * m["cpu_s"] / p["wall_s"] if p["wall_s"] else None,
                        "missed_frames": sum(r["missed_sensor_frames"] + r["missed_motor_frames"]
                                             for r in m["robots"].values())},
            "cyclictest_alongside": cyclictest_histogram(os.path.join(tmp, "snake-cyclictest.txt"))}
result["snake_1khz"] = snake_case()
json.dump(result, open(path, "w"), indent=2)
print(f"latency p50: ours {ours['p50_us']:.0f} us, bare {bare['p50_us']:.0f} us, ratio {result['latency_ratio_median']:.2f}")
if cyc:
    print(f"wake-up p99 at 1 kHz: ours {wake['wakeup_p99_us']:.0f} us, cyclictest {cyc['p99_us']:.0f} us, ratio {result['wakeup_ratio_p99']:.2f}")
print("lockstep frames/s: " + ", ".join(f"{r} {v['frames_per_s']:.0f}" for r, v in result['lockstep_throughput'].items())
      + f"; bare ping-pong {result['bare_ping_pong_per_s']:.0f}/s")
sn = result["snake_1khz"]
if "error" in sn:
    print("snake at 1 kHz: " + sn["error"])
else:
    print(f"snake at 1 kHz, 20 motors, {sn['wall_s']:.0f} s: deadline misses plant {sn['plant']['deadline_misses']}, "
          f"controller {sn['controller']['deadline_misses']}; overruns {sn['plant']['overruns']}, {sn['controller']['overruns']}; "
          f"wake-up p99 {sn['plant']['wakeup_p99_us']:.0f} / {sn['controller']['wakeup_p99_us']:.0f} us; CPU "
          f"{sn['plant']['cpu_percent']:.0f} / {sn['controller']['cpu_percent']:.0f} / {sn['monitor']['cpu_percent']:.0f} %")
print("CPU s per simulated minute at 50 Hz: " + ", ".join(f"{k} {v:.2f}" for k, v in result['cpu_s_per_simulated_minute_50hz'].items()))
PY
