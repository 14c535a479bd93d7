#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# hk-monitor's live dashboard during a lockstep run of real daemons over real DDS (loopback):
#   - what a hostile peer can send it: paths, methods, other Host and Origin headers, more
#     clients than allowed, a client that never reads (its frames are dropped, the monitor's
#     records stay complete);
#   - the page in headless Chromium (dashboard_browser_test.mjs): every panel has data, the values
#     change, det A shown at a step equals the monitor's record of that step, no console error; the
#     robot runs in the basin and the path shows its contours.
# Usage: dashboard_test.sh HK_PLANT HK_CONTROLLER HK_MONITOR NODE_MODULES [SCREENSHOT]
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -u
plant=$1
controller=$2
monitor=$3
node_modules=$(cd "$4" && pwd)
screenshot=${5:-}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
domain=$(hk_pick_domain 20 99)
cleanup() { kill -9 $(jobs -p) 2> /dev/null; [ -n "${HK_KEEP_TMP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"; }
trap cleanup EXIT
source "$here/../integration/test_report.sh"
source "$here/monitor_address.sh"
ws() { timeout 20 python3 "$here/ws_client.py" "$@"; }
code() { curl -s -o /dev/null -w "%{http_code}" --max-time 5 "$@"; }
frames=200000  # an upper bound: the run is stopped once the browser has read the page

# --http takes an IPv4 address and a port, nothing else.
for bad in "127.0.0.1:65536" "127.0.0.1:80;touch $tmp/pwned" "example.com:80" "::1" "127.0.0.1:"; do
  timeout 10 "$monitor" --http "$bad" --duration 1 --view none --out "$tmp/bad" > /dev/null 2> "$tmp/bad.log"
  status=$?
  [ $status -eq 2 ] && grep -q -- "--http" "$tmp/bad.log" && [ ! -e "$tmp/pwned" ] &&
    pass "--http '$bad' refused with a message (exit 2)" || fail "--http '$bad': exit $status"
done

timeout 10 "$monitor" --http-control --duration 1 --view none --out "$tmp/bad" > /dev/null 2> "$tmp/bad.log"
[ $? -eq 2 ] && grep -q -- "--http" "$tmp/bad.log" && pass "--http-control needs --http" || fail "--http-control alone"
timeout 10 "$monitor" --http 0.0.0.0:0 --http-control --duration 1 --view none --out "$tmp/bad" > /dev/null 2> "$tmp/bad.log"
[ $? -eq 2 ] && grep -q "loopback" "$tmp/bad.log" && pass "--http-control only on a loopback address" ||
  fail "--http-control on 0.0.0.0"
timeout 10 "$monitor" --http 127.0.0.1:0 --http-control --duration 1 --view none --out "$tmp/bad" > /dev/null 2> "$tmp/bad.log"
[ $? -eq 2 ] && grep -q -- "--http-token" "$tmp/bad.log" && pass "--http-control only with --http-token" ||
  fail "--http-control without a token"

# Without --http-control the page's commands are counted and ignored. The same monitor takes the
# floods: handshakes at once, pings, and TCP connections that never speak.
timeout 40 "$monitor" --domain $domain --out "$tmp/off" --view none --no-figures --duration 14 \
  --http 127.0.0.1:0 --http-max-clients 4 > /dev/null 2> "$tmp/off.log" &
off_pid=$!
off_url=$(monitor_address "$tmp/off.log" dashboard)
ws send "ws://$off_url/live" '{"type":"set","robot":"S","name":"eps_c","value":5}' > /dev/null
accepted=$(ws many "ws://$off_url/live" 20)
[ "$accepted" -le 4 ] && [ "$accepted" -ge 1 ] &&
  pass "20 handshakes at once: $accepted accepted (--http-max-clients 4)" || fail "handshakes at once: '$accepted'"
[ "$(ws pingflood "ws://$off_url/live" 5000)" = closed ] &&
  pass "a client flooding pings is closed (its pongs would queue without bound)" || fail "ping flood"
off_monitor=$(pgrep -f -- "^$monitor --domain $domain --out $tmp/off" | head -1)
before=$(ls /proc/$off_monitor/fd 2> /dev/null | wc -l)
timeout 20 python3 "$here/ws_client.py" sockets "ws://$off_url/live" 300 3 > "$tmp/sockets.txt" &
sockets_pid=$!
sleep 2
during=$(ls /proc/$off_monitor/fd 2> /dev/null | wc -l)
wait $sockets_pid
closed_at_once=$(head -1 "$tmp/sockets.txt")
[ "${closed_at_once:-0}" -ge 200 ] && [ "$during" -le $((before + 80)) ] &&
  pass "300 silent TCP connections: $closed_at_once closed at once, descriptors $before -> $during" ||
  fail "silent connections: closed '$closed_at_once', descriptors $before -> $during"
sleep 0.5
[ "$(code "http://$off_url/")" = 200 ] && pass "the page is served again once they are gone" || fail "page after the flood"
wait $off_pid
python3 -c 'import json, sys; d = json.load(open(sys.argv[1]))["dashboard"]; sys.exit(not (d["client_messages"] == 1 and d["commands_taken"] == 0 and d["clients_closed_pinging"] == 1 and d["connections_refused"] >= 200))' \
  "$tmp/off/monitor.json" 2> /dev/null && grep -q "parameter control is off" "$tmp/off.log" &&
  pass "without --http-control a command is counted, logged and ignored; the floods are counted" || fail "control off"

timeout 150 "$monitor" --all --domain $domain --out "$tmp/out" --view none --idle-exit 3 --no-figures \
  --http 127.0.0.1:0 --http-max-clients 2 --http-control --http-token "$tmp/token" --basin-curvature 0.05 \
  > /dev/null 2> "$tmp/monitor.log" &
monitor_pid=$!
url=$(monitor_address "$tmp/monitor.log" dashboard)
[ -n "$url" ] && url=http://$url
[ -n "$url" ] && pass "the monitor logs the dashboard's address ($url)" || fail "no dashboard address"
for _ in $(seq 50); do [ -s "$tmp/token" ] && break; sleep 0.1; done
token=$(cat "$tmp/token" 2> /dev/null)
live=${url/http:/ws:}/live?token=$token
hostport=${url#http://}
[ "$(ws status "${url/http:/ws:}/live" "http://$hostport")" = 401 ] &&
  pass "with --http-control the stream needs the token" || fail "control stream without the token"

[ "$(code "$url/")" = 200 ] && curl -s -D - -o /dev/null "$url/" | grep -qi "content-security-policy: default-src 'self'" &&
  pass "the page is served with a content security policy" || fail "page"
[ "$(code --path-as-is "$url/../../../etc/passwd")" = 404 ] && [ "$(code "$url/node_modules/uplot/package.json")" = 404 ] &&
  [ "$(code "$url/%2e%2e/index.html")" = 404 ] && [ "$(code -X POST "$url/")" = 404 ] &&
  pass "only the page's own files are served (paths, encodings, methods)" || fail "paths"
[ "$(code -H "Host: attacker.example:${hostport#*:}" "$url/")" = 403 ] &&
  pass "a request for another host name (DNS rebinding) is refused" || fail "Host"
[ "$(ws status "$live" "http://attacker.example")" = 403 ] && [ "$(ws status "$live" "http://$hostport")" = 101 ] &&
  [ "$(ws status "${url/http:/ws:}/other?token=$token" "http://$hostport")" = 404 ] &&
  pass "the stream opens for the page's own origin only" || fail "Origin"

# Two clients at most (--http-max-clients 2): a stalled one, a reading one, then a third is refused.
ws stall "$live" 60 > "$tmp/stall.txt" &
stall_pid=$!
ws hold "$live" 4 > "$tmp/hold.txt" &
hold_pid=$!
sleep 1.5
[ "$(ws status "$live")" = 503 ] && pass "a client beyond --http-max-clients is refused (503)" || fail "max clients"
wait $hold_pid

HK_NODE_MODULES=$node_modules timeout 120 node "$here/dashboard_browser_test.mjs" "$url/?token=$token" "$tmp/page.png" \
  "$tmp/page.json" > "$tmp/browser.log" 2>&1 &
browser_pid=$!
for _ in $(seq 600); do [ -e "$tmp/page.json.ready" ] || ! kill -0 $browser_pid 2> /dev/null && break; sleep 0.1; done
timeout 150 "$controller" --name S --mode lockstep --steps $frames --domain $domain --wait-readers 2 \
  --c-init 0 --a-init 0.1 --init-random 0.05 --eps-c 0.1 --eps-a 0.05 --damping 0.001 --reg 0.001 \
  --clip-c 0.01 --clip-a 0.1 --noise 0.05 --state-every 5 > "$tmp/c.log" 2>&1 &
controller_pid=$!
timeout 150 "$plant" --robot sphere --sensors axis --env basin --noise 0.03 --name S --mode lockstep --frames $frames \
  --domain $domain --wait-readers 2 > "$tmp/p.log" 2>&1 &
plant_pid=$!
wait $browser_pid
browser_status=$?
[ $browser_status -eq 0 ] && pass "headless Chromium opened the page and read it twice" ||
  { fail "browser test (exit $browser_status)"; cat "$tmp/browser.log"; }
kill -TERM $plant_pid $controller_pid 2> /dev/null
wait $plant_pid $controller_pid
sent=$(sed -n 's/.*stopped[a-z ]*: \([0-9]*\) frames.*/\1/p' "$tmp/p.log")
[ -n "$sent" ] && [ "$sent" -gt 1000 ] && pass "the plant stopped on SIGTERM after $sent frames" || fail "plant stop '$sent'"
wait $monitor_pid
kill $stall_pid 2> /dev/null

check() {  # NAME PYTHON-EXPRESSION over page (the page's JSON), summary (monitor.json)
  python3 - "$tmp/page.json" "$tmp/out/monitor.json" "$2" << 'PY' && pass "$1" || fail "$1"
import json, sys
try:
    page = json.load(open(sys.argv[1])); summary = json.load(open(sys.argv[2]))
except Exception as e:
    sys.exit(f"  unreadable: {e}")
ok = eval(sys.argv[3])
if not ok:
    print("  page:", json.dumps(page)[:1500]); print("  dashboard:", summary.get("dashboard"))
sys.exit(0 if ok else 1)
PY
}
check "every panel has data (charts, A and C, plant and controller health)" \
  'all(all(min(v) > 10 for v in page[r]["points"].values()) and page[r]["matrix_cells"] == {"A": 9, "C": 9} and sorted(page[r]["health_rows"]) == ["controller", "plant"] for r in ("first", "second"))'
check "the values shown change as the run goes on" \
  'int(page["second"]["step_shown"]) > int(page["first"]["step_shown"]) and page["second"]["det_A_shown"] != page["first"]["det_A_shown"] and page["second"]["frames"] > page["first"]["frames"]'
check "no error in the browser's console" \
  'not page["console_errors"] and not page["page_errors"] and not page["first"]["errors"]'
check "the stalled client missed frames, counted; the page kept receiving" \
  'summary["dashboard"]["frames_dropped_for_clients"] > 0 and summary["dashboard"]["clients_refused"] >= 1'
check "the monitor's records stay complete with a stalled client (at most 1% missed)" \
  'summary["robots"]["S"]["sensor_frames"] >= 0.99 * '${sent:-1000000}' and summary["robots"]["S"]["missed_sensor_frames"] <= 0.01 * '${sent:-0}
check "the page shows the parameters in force (asked of the controller at its start)" \
  'page["before_set"]["in_force"].get("eps_c") == 0.1 and page["before_set"]["in_force"].get("eps_a") == 0.05'
check "a parameter set from the page reaches the controller, which applies it; the page says so" \
  'page["second"]["in_force"]["eps_c"] == 0.05 and any("eps_c = 0.05: applied" in a for a in page["second"]["answers_shown"]) and "learn_model: applied" in page["second"]["form_status"]'
check "the changes are marked on the time axes" 'page["second"]["marks"] == ["eps_c = 0.05", "learn_model = 0"]'
check "a learning switch set from the page reaches the controller; the header shows it" \
  'page["learning_switch"] == "learning on (C on, A off)" and page["second"]["in_force"]["learn_model"] == 0'
check "a command the monitor refuses is answered on the page with the reason" \
  'page["refused"]["shown"] == "refused: no such robot tracked"'
check "the path shows the basin's contours (--basin-curvature 0.05: five, rim at 5 m)" \
  'page["second"]["contours"] == "5" and page["second"]["terrain"] == {"basin_curvature": 0.05, "rim_radius_m": 5}'
grep -q "parameter request from the dashboard: S: eps_c = 0.05" "$tmp/monitor.log" &&
  pass "the monitor logs the page's request" || fail "no log of the page's request"

# det A on the page equals the monitor's own record of that step.
for read in first second; do
  step=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]]["det_A_step"])' "$tmp/page.json" $read)
  shown=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]]["det_A_shown"])' "$tmp/page.json" $read)
  python3 - "$tmp/out/S/state.csv" "$step" "$shown" << 'PY' && pass "det A shown at step $step ($shown) is the monitor's record" || fail "det A at step $step"
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["step"] == sys.argv[2]]
shown = float(sys.argv[3])
ok = len(rows) == 1 and abs(float(rows[0]["det_A"]) - shown) <= 1e-5 * abs(shown) + 1e-12
if not ok:
    print("  record:", rows[0]["det_A"] if rows else "no row of that step")
sys.exit(0 if ok else 1)
PY
done
# In realtime at 50 Hz, with a page client that never reads and a Foxglove client subscribed to
# every channel that never reads either: the loops keep their rate, nothing is missed.
timeout 60 "$monitor" --all --domain $domain --out "$tmp/rt" --view none --idle-exit 3 --no-figures \
  --http 127.0.0.1:0 > /dev/null 2> "$tmp/rt-monitor.log" &
rt_monitor=$!
rt_url=$(monitor_address "$tmp/rt-monitor.log" dashboard)
ws stall "ws://$rt_url/live" 20 > /dev/null &
HK_NODE_MODULES=$node_modules timeout 30 node "$here/foxglove_client_test.mjs" "ws://$rt_url" R "$tmp/rt-fox.json" \
  100000 14 --stall > /dev/null 2>&1 &
rt_fox=$!
timeout 60 "$controller" --name R --domain $domain --steps 500 --c-init 0 --a-init 0.1 --noise 0.05 \
  --state-every 5 --stats-json "$tmp/rt-c.json" > "$tmp/rt-c.log" 2>&1 &
rt_controller=$!
timeout 60 "$plant" --robot sphere --name R --domain $domain --frames 500 --wait-readers 2 --stats-json "$tmp/rt-p.json" \
  > "$tmp/rt-p.log" 2>&1
wait $rt_controller $rt_monitor
wait $rt_fox
python3 - "$tmp/rt-p.json" "$tmp/rt-c.json" "$tmp/rt/monitor.json" << 'PY' && pass "realtime 50 Hz with a stalled page and a stalled Foxglove client: rates held, no frame missed by the monitor" || fail "realtime with stalled clients"
import json, sys
p, c, m = (json.load(open(f)) for f in sys.argv[1:4])
r = m["robots"]["R"]
# Deadline misses are the machine's (ctest runs other tests beside this one): at most 1 % of the
# frames; the rates and the monitor's records are what a stalled client could break.
ok = (p["frames"] == 500 and p["deadline_misses"] <= 5 and abs(p["frames_per_s"] - 50) < 1 and
      c["deadline_misses"] <= 5 and abs(c["rate_hz"] - 50) < 1 and
      r["sensor_frames"] == 500 and r["missed_sensor_frames"] == 0 and m["dashboard"]["foxglove_clients_served"] >= 1)
print(f"  plant {p['frames']} frames at {p['frames_per_s']:.2f}/s, {p['deadline_misses']} misses; controller {c['rate_hz']} Hz, "
      f"{c['deadline_misses']} misses; monitor {r['sensor_frames']} frames, {r['missed_sensor_frames']} missed; dashboard {m['dashboard']}")
sys.exit(0 if ok else 1)
PY
[ -n "$screenshot" ] && [ -s "$tmp/page.png" ] && cp "$tmp/page.png" "$screenshot"
finish dashboard
