#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# hk-monitor as a Foxglove server during a lockstep run of real daemons over real DDS (loopback):
# a client of the protocol's own library (foxglove_client_test.mjs) finds every hk/* channel of
# the robot advertised with its IDL schema, decodes the messages with Foxglove's own CDR decoder,
# and they equal what the monitor recorded of the daemons' samples (sensors, motors, state, pose);
# the scene shows the sphere and its three masses; hostile requests get status errors and break
# nothing; a page of another origin is refused unless --http-origin allows it; a peer's forged
# health (NaN rate) and parameter answers (not from the robot's controller) are refused, not relayed.
# Usage: foxglove_test.sh HK_PLANT HK_CONTROLLER HK_MONITOR NODE_MODULES HK_TEST_ADVERSARY
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -u
plant=$1
controller=$2
monitor=$3
node_modules=$(cd "$4" && pwd)
adversary=$5
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
domain=$(hk_pick_domain 20 99)
cleanup() { kill -9 $(jobs -p) 2> /dev/null; [ -n "${HK_KEEP_TMP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"; }
trap cleanup EXIT
source "$here/../integration/test_report.sh"
source "$here/monitor_address.sh"
frames=200000  # an upper bound: the run is stopped once the client has what it wants

timeout 10 "$monitor" --http 127.0.0.1:0 --http-origin "https://x.example/path" --duration 1 --view none \
  --out "$tmp/bad" > /dev/null 2> "$tmp/bad.log"
[ $? -eq 2 ] && grep -q -- "--http-origin" "$tmp/bad.log" && pass "--http-origin takes an origin only (no path)" ||
  fail "--http-origin with a path"

# --http-token: the streams open only with the token of the file it writes (mode 0600).
timeout 20 "$monitor" --domain $domain --out "$tmp/tok" --view none --no-figures --duration 6 \
  --http 127.0.0.1:0 --http-token "$tmp/token" > /dev/null 2> "$tmp/token.log" &
token_pid=$!
tok_url=$(monitor_address "$tmp/token.log" dashboard)
for _ in $(seq 50); do [ -s "$tmp/token" ] && break; sleep 0.1; done
token=$(cat "$tmp/token" 2> /dev/null)
ws_status() { timeout 10 python3 "$here/ws_client.py" status "$@"; }
[ "$(stat -c %a "$tmp/token" 2> /dev/null)" = 600 ] && [ ${#token} -eq 32 ] &&
  [ "$(ws_status "ws://$tok_url/live")" = 401 ] && [ "$(ws_status "ws://$tok_url/live?token=${token%?}x")" = 401 ] &&
  [ "$(ws_status "ws://$tok_url/?token=wrong" "" foxglove.websocket.v1)" = 401 ] &&
  [ "$(ws_status "ws://$tok_url/live?token=$token")" = 101 ] &&
  [ "$(ws_status "ws://$tok_url/?token=$token" "" foxglove.websocket.v1)" = 101 ] &&
  [ "$(curl -s -o /dev/null -w "%{http_code}" --max-time 5 "http://$tok_url/?token=$token")" = 200 ] &&
  pass "--http-token: a 128-bit token in a 0600 file; streams without it get 401, with it open" ||
  fail "--http-token (mode $(stat -c %a "$tmp/token" 2> /dev/null), token '${token}')"
wait $token_pid

timeout 150 "$monitor" --all --domain $domain --out "$tmp/out" --view none --idle-exit 3 --no-figures \
  --http 127.0.0.1:0 --http-origin https://app.foxglove.dev > /dev/null 2> "$tmp/monitor.log" &
monitor_pid=$!
url=$(monitor_address "$tmp/monitor.log" foxglove)
[ -n "$url" ] && url=ws://$url
[ -n "$url" ] && pass "the monitor logs the Foxglove address ($url)" || fail "no Foxglove address"

fox_status() {  # ORIGIN PATH: the handshake's status for a Foxglove client
  timeout 10 python3 "$here/ws_client.py" status "$url$2" "$1" foxglove.websocket.v1
}
[ "$(fox_status "" /)" = 101 ] && [ "$(fox_status https://app.foxglove.dev /)" = 101 ] &&
  [ "$(fox_status https://attacker.example /)" = 403 ] && [ "$(fox_status "" /live)" = 404 ] &&
  [ "$(timeout 10 python3 "$here/ws_client.py" status "$url/" "" foxglove.sdk.v1)" = 101 ] &&
  [ "$(timeout 10 python3 "$here/ws_client.py" status "$url/live" https://app.foxglove.dev)" = 403 ] &&
  pass "Foxglove clients (either subprotocol name): without an Origin or from --http-origin; that origin may not open the page's stream" ||
  fail "Foxglove origins"

HK_NODE_MODULES=$node_modules timeout 120 node "$here/foxglove_client_test.mjs" "$url" S "$tmp/fox.json" 400 90 \
  > "$tmp/client.log" 2>&1 &
client_pid=$!
timeout 150 "$controller" --name S --mode lockstep --steps $frames --domain $domain --wait-readers 2 \
  --c-init 0 --a-init 0.1 --init-random 0.05 --eps-c 0.1 --eps-a 0.05 --damping 0.001 --reg 0.001 \
  --clip-c 0.01 --clip-a 0.1 --noise 0.05 --state-every 5 --record-motors "$tmp/controller_motors.csv" \
  > "$tmp/c.log" 2>&1 &
controller_pid=$!
timeout 150 "$plant" --robot sphere --sensors axis --noise 0.03 --name S --mode lockstep --frames $frames \
  --domain $domain --wait-readers 2 > "$tmp/p.log" 2>&1 &
plant_pid=$!
timeout 30 "$adversary" --attack observer-lies --victim S --partition S --seconds 5 --measure 0 \
  --domain $domain > /dev/null 2> "$tmp/adversary.log" &
wait $client_pid
client_status=$?
[ $client_status -eq 0 ] && [ -s "$tmp/fox.json" ] && pass "the Foxglove client read the robot's channels" ||
  { fail "Foxglove client (exit $client_status)"; cat "$tmp/client.log"; }
sleep 1  # the monitor records what it sent before the run stops
kill -TERM $plant_pid $controller_pid 2> /dev/null
wait $plant_pid $controller_pid
wait $monitor_pid

python3 - "$tmp/fox.json" "$tmp/out" > "$tmp/checks.txt" 2>&1 << 'PY'
import csv, json, math, sys
try:
    fox = json.load(open(sys.argv[1]))
except Exception as e:
    print(f"FAIL the client's result is unreadable: {e}"); sys.exit(0)
out = sys.argv[2]
def report(ok, what, detail=""):
    print(("PASS " if ok else "FAIL ") + what + (("\n  " + detail) if detail and not ok else ""))
def close(a, b):
    return abs(a - b) <= 1e-9 * max(1.0, abs(a), abs(b))
ch = fox["channels"]
types = {"hk/sensors": "hk::SensorFrame", "hk/motors": "hk::MotorFrame", "hk/state": "hk::ControllerState",
         "hk/pose": "hk::PlantPose", "hk/health": "hk::DaemonHealth", "hk/param_status": "hk::ParameterStatus",
         "hk/monitor_report": "hk::MonitorReport"}
report(all(ch.get(t, {}).get("schemaName") == n and ch[t]["encoding"] == "cdr" and ch[t]["schemaEncoding"] == "omgidl"
           for t, n in types.items()) and ch.get("scene", {}).get("schemaName") == "foxglove.SceneUpdate",
       "every hk/* topic of the robot advertised: encoding cdr, schema omgidl, the type's full name; and its scene",
       json.dumps(ch))
report(not fox["schema_errors"] and not fox["decode_errors"] and not fox["errors"],
       "every schema parses with @foxglove/omgidl-parser and every message decodes",
       json.dumps([fox["schema_errors"], fox["decode_errors"], fox["errors"]])[:2000])
report(fox["server_info"] and fox["server_info"]["capabilities"] == [],
       "serverInfo declares no capability (read-only)", json.dumps(fox["server_info"]))
def rows(name, key):
    return {r[key]: r for r in csv.DictReader(open(f"{out}/S/{name}"))}
sensors = rows("sensors.csv", "seq"); motors = rows("motors.csv", "seq"); states = rows("state.csv", "step")
poses = rows("pose.csv", "seq")
def same(decoded, table, key, fields):
    bad = []
    for m in decoded:
        r = table.get(str(m[key]))
        if r is None or not all(close(get(m), float(r[col])) for col, get in fields):
            bad.append(m[key])
    return len(decoded) >= 400 and not bad, f"{len(decoded)} decoded, mismatched at {bad[:5]}"
d = fox["decoded"]
n = len(d["hk/sensors"][0]["x"]) if d.get("hk/sensors") else 0
ok, why = same(d.get("hk/sensors", []), sensors, "seq",
               [("t", lambda m: m["sim_time_s"])] + [(f"x{i}", (lambda i: lambda m: m["x"][i])(i)) for i in range(3)])
report(ok and n == 3 and all(m["robot"] == "S" and m["wire_version"] == 2 for m in d["hk/sensors"]),
       "hk/sensors decoded equal the monitor's record of the plant's frames (seq, time, x)", why)
ok, why = same(d.get("hk/motors", []), motors, "seq", [(f"y{i}", (lambda i: lambda m: m["y"][i])(i)) for i in range(3)])
report(ok, "hk/motors decoded equal the monitor's record of the controller's frames", why)
# And bit for bit what the controller itself recorded (--record-motors, %.17g), at one fixed offset
# between its step and the frame's seq.
own = {}
for row in csv.reader(open(f"{out}/../controller_motors.csv")):
    if row and row[0].isdigit():
        own[tuple(float(v) for v in row[1:4])] = int(row[0])
offsets = {own.get(tuple(m["y"])) - m["seq"] if tuple(m["y"]) in own else None for m in d.get("hk/motors", [])}
report(len(d.get("hk/motors", [])) >= 400 and len(offsets) == 1 and None not in offsets,
       "hk/motors decoded are bit for bit the controller's own record of what it sent",
       f"offsets step - seq: {sorted(offsets, key=str)[:5]}")
ok, why = same(d.get("hk/state", []), states, "step",
               [("E", lambda m: m["E"])] + [(f"A_{i}_{j}", (lambda k: lambda m: m["A"][k])(3 * i + j))
                                            for i in range(3) for j in range(3)])
report(ok, "hk/state decoded (E and A, row-major) equal the monitor's record of the controller's states", why)
ok, why = same(d.get("hk/pose", []), poses, "seq",
               [("px", lambda m: m["position_m"][0]), ("py", lambda m: m["position_m"][1]),
                ("pz", lambda m: m["position_m"][2]), ("qw", lambda m: m["orientation"][0])])
report(ok, "hk/pose decoded (a fixed-size array) equal the monitor's record", why)
health = d.get("hk/health", [])
report(any(h["daemon"] == "plant" for h in health) and any(h["daemon"] == "controller" for h in health),
       "hk/health of the plant and the controller decoded", json.dumps(health[:3])[:800])
report(any(r["robot"] == "S" and r["det_A"] is not None and math.isfinite(r["det_A"])
           for r in d.get("hk/monitor_report", [])),
       "the monitor's own hk/monitor_report decoded", json.dumps(d.get("hk/monitor_report", [])[:1])[:800])
scene = d.get("scene", [])
def sphere_ok(m):
    e = m["entities"][0]
    return e["id"] == "S" and e["frame_id"] == "world" and len(e["spheres"]) == 4 and \
        e["spheres"][0]["size"]["x"] == 1 and \
        all(math.dist([s["pose"]["position"][k] for k in "xyz"], [e["spheres"][0]["pose"]["position"][k] for k in "xyz"]) <= 0.25 * math.sqrt(3) + 1e-9
            for s in e["spheres"][1:])
report(len(scene) >= 400 and all(sphere_ok(m) for m in scene),
       "the scene: the shell (1 m) and its three masses within their sliders' reach", json.dumps(scene[:1])[:1500])
robot = json.load(open(f"{out}/monitor.json"))["robots"]["S"]
report(robot["invalid_health"] >= 1 and robot["foreign_answers"] >= 1 and
       all(x["rate_hz"] is not None for x in health) and
       not any(a.get("value") == 99 for a in d.get("hk/param_status", [])),
       "a peer's health with a NaN rate and its forged parameter answers are refused, not relayed",
       json.dumps({k: robot[k] for k in ("invalid_health", "foreign_answers")}))
h = fox["hostile"]
names = ["not_json", "no_op", "unknown_op", "set_parameters", "client_advertise", "no_channel", "negative_id",
         "huge_id", "twice", "unsubscribe_none", "binary"]
report(all(h.get(k) for k in names) and "rm -rf" not in json.dumps(h),
       "each hostile request gets a status error (not echoed)", json.dumps(h))
report(h.get("second_subscription_of_a_channel") and h.get("first_subscription_messages", 0) > 0 and h.get("open_after"),
       "a second subscription of a channel is refused, the first keeps its messages, the client stays open", json.dumps(h))
summary = json.load(open(f"{out}/monitor.json"))["dashboard"]
report(summary["foxglove_clients_served"] >= 2 and summary["foxglove_requests_refused"] >= 12 and
       summary["channels_advertised"] == 8 and summary["foxglove_messages_sent"] > 1000,
       "monitor.json counts the Foxglove clients, messages, refusals and channels", json.dumps(summary))
PY
while IFS= read -r line; do
  case "$line" in
    "PASS "*) pass "${line#PASS }" ;;
    "FAIL "*) fail "${line#FAIL }" ;;
    *) echo "$line" ;;
  esac
done < "$tmp/checks.txt"
[ "$(grep -c '^PASS ' "$tmp/checks.txt")" -ge 12 ] || fail "not every check of the client's result ran"
finish foxglove
