#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Other DDS tools can tap the topics: a Cyclone DDS client (hk_test_cyclone_tap, types from Cyclone's
# idlc) runs next to hk-plant, hk-controller and hk-monitor (Fast DDS, `default` profile) in a
# lockstep scenario. It must decode hk/sensors and hk/motors exactly as our processes sent them (the
# controller's own records, 17 significant digits, compared field by field), decode hk/monitor_report
# with the det A the monitor recorded, and publish a ParameterUpdate (eps_c at step 500) that the
# controller schedules, applies at that step and keeps (its checkpoint).
# Usage: cyclone_interop_test.sh BUILD_DIR OUT_DIR
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -u
build=$1
out=$2
domain=$(hk_pick_domain 200 229)
robot=CYCLONE
frames=1500
tmp=$(mktemp -d)
cleanup() { kill -9 $(jobs -p) 2> /dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
source "$(dirname "$0")/test_report.sh"
rm -rf "$out"
mkdir -p "$out/tap"

# The tap first: the plant and the controller wait for three readers (controller or plant, monitor,
# tap), so it sees every frame from 0 on.
"$build/tests/hk_test_cyclone_tap" --robot $robot --out "$out/tap" --seconds 15 --domain $domain \
  --set eps_c --value 0.123 --at-step 500 > "$tmp/tap.log" 2>&1 &
tap=$!
timeout 60 "$build/controller/hk-controller" --name $robot --mode lockstep --steps $frames --wait-readers 3 \
  --domain $domain --fresh --checkpoint "$out/checkpoint.json" --record-sensors "$out/sensors.csv" \
  --record-motors "$out/motors.csv" > "$tmp/controller.log" 2>&1 &
c=$!
timeout 60 "$build/monitor/hk-monitor" --robot $robot --out "$out/monitor" --view none --no-figures \
  --idle-exit 3 --domain $domain > "$tmp/monitor.log" 2>&1 &
m=$!
timeout 60 "$build/plant/hk-plant" --robot sphere --name $robot --mode lockstep --frames $frames \
  --wait-readers 3 --domain $domain --stats-json "$tmp/plant.json" > "$tmp/plant.log" 2>&1
p_status=$?
wait $c
c_status=$?
wait $m
# The monitor publishes a report every second; the tap listens a little longer than the run.
wait $tap
t_status=$?

[ $p_status -eq 0 ] && [ $c_status -eq 0 ] && [ $t_status -eq 0 ] &&
  [ "$(json "$tmp/plant.json" frames)" = $frames ] &&
  [ "$(json "$tmp/plant.json" motor_frames)" = $frames ] &&
  pass "lockstep with a Cyclone DDS participant on the domain: $frames frames answered ($(cat "$tmp/tap.log"))" ||
  fail "the run (plant $p_status, controller $c_status, tap $t_status)"

result=$(/usr/bin/python3 - "$out" $frames << 'EOF'
import csv, json, math, sys
out, frames = sys.argv[1], int(sys.argv[2])
def rows(path, skip_header):
    with open(path) as f:
        lines = [l.rstrip("\n").split(",") for l in f if l.strip() and not l.startswith("#")]
    return lines[1:] if skip_header else lines
sent_x = rows(out + "/sensors.csv", False)            # the controller's record, row = seq
sent_y = {r[0]: r[1:-1] for r in rows(out + "/motors.csv", True)}  # step,y..,E
tap_x = rows(out + "/tap/sensors.csv", True)          # seq,x..
tap_y = rows(out + "/tap/motors.csv", True)           # seq,y..
x_ok = sum(1 for r in tap_x if int(r[0]) < len(sent_x) and r[1:] == sent_x[int(r[0])])
y_ok = sum(1 for r in tap_y if sent_y.get(r[0]) == r[1:])
# det A of each report against the monitor's state record of the same controller step.
state = {}
with open(out + "/monitor/CYCLONE/state.csv") as f:
    for r in csv.DictReader(f):
        state[r["step"]] = float(r["det_A"])
# A report before the first state has no A yet (det_A NaN, no singular values).
reports = [r for r in rows(out + "/tap/reports.csv", True) if r[1] != "nan"]
det_ok = sum(1 for r in reports if r[0] in state and
             math.isclose(float(r[1]), state[r[0]], rel_tol=1e-8, abs_tol=1e-12) and r[2] == "6")
status = rows(out + "/tap/status.csv", True)
applied = [r for r in status if r[1] == "eps_c" and r[2] == "applied"]
applied_ok = len(applied) == 1 and float(applied[0][3]) == 0.123 and applied[0][4] == "500"
kept = json.load(open(out + "/checkpoint.json"))["params"]["eps_c"] == 0.123
print(len(tap_x), x_ok, len(tap_y), y_ok, len(reports), det_ok, int(applied_ok), int(kept))
EOF
)
read -r n_x x_ok n_y y_ok n_reports det_ok applied_ok kept <<< "${result:-0 0 0 0 0 0 0 0}"
# Every frame reaches the tap when the kernel grants the 4 MiB socket buffers the tap asks for.
[ "$n_x" -ge $((frames * 99 / 100)) ] && [ "$x_ok" -eq "$n_x" ] && [ "$n_y" -ge $((frames * 99 / 100)) ] &&
  [ "$y_ok" -eq "$n_y" ] &&
  pass "Cyclone decoded $n_x hk/sensors and $n_y hk/motors frames, every value equal to what was sent (of $frames)" ||
  fail "sensor/motor values: $x_ok of $n_x sensor frames and $y_ok of $n_y motor frames equal"
[ "$n_reports" -ge 1 ] && [ "$det_ok" -eq "$n_reports" ] &&
  pass "Cyclone decoded $n_reports hk/monitor_report samples: det A equal to the monitor's record, 6 channels" ||
  fail "monitor reports: $det_ok of $n_reports match"
[ "$applied_ok" = 1 ] && [ "$kept" = 1 ] &&
  pass "Cyclone's ParameterUpdate (eps_c = 0.123 at step 500): applied at step 500 and in the controller's checkpoint" ||
  fail "parameter from Cyclone (applied $applied_ok, kept $kept): $(cat "$out/tap/status.csv" | tr '\n' ' ')"

finish "cyclone interop"
