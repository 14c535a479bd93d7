#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The daemons' logs (common/daemon/include/hk/common/daemon_log.hpp): --log-format json writes one
# JSON object a line with level and syslog priority, journal puts the priority in front ("<6>"),
# --log-level warning leaves the info lines out, and a bad level is a usage error (exit 2).
# Each daemon runs with no peer and exits by itself (--idle-exit, --duration).
# Usage: log_format_test.sh BUILD_DIR
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/deploy/lib.sh"  # hk_pick_domain
set -u
build=$1
domain=$(hk_pick_domain 150 209)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
check() {  # name, condition (0 = ok)
  if [ "$2" -eq 0 ]; then echo "ok   $1"; else echo "FAIL $1"; failed=1; fi
}
run() {  # daemon, extra flags...
  local daemon=$1
  shift
  case $daemon in
    hk-controller) timeout 20 "$build/controller/hk-controller" --name logs --domain "$domain" \
                     --idle-exit 0.5 --profile udp "$@" ;;
    hk-plant) timeout 20 "$build/plant/hk-plant" --name logs --domain "$domain" --frames 5 \
                --mode realtime --profile udp "$@" ;;
    hk-monitor) timeout 20 "$build/monitor/hk-monitor" --domain "$domain" --duration 0.5 \
                  --no-figures --view none --out "$work/monitor" --profile udp "$@" ;;
  esac
}
for daemon in hk-controller hk-plant hk-monitor; do
  run "$daemon" --log-format json 2> "$work/json.log" > /dev/null
  check "$daemon with no peer: exits 0 by itself" $?
  python3 - "$work/json.log" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
assert lines, "no log lines"
for line in lines:
    entry = json.loads(line)
    assert set(entry) == {"time", "level", "priority", "message"}, entry
    assert entry["level"] in ("debug", "info", "warning", "error"), entry
    assert entry["priority"] in (3, 4, 6, 7), entry
PY
  check "$daemon --log-format json: every line a JSON object" $?

  run "$daemon" --log-format journal 2> "$work/journal.log" > /dev/null
  [ -s "$work/journal.log" ] && ! grep -qvE '^<[0-7]>' "$work/journal.log"
  check "$daemon --log-format journal: every line starts with its priority" $?

  run "$daemon" --log-format journal --log-level warning 2> "$work/warning.log" > /dev/null
  ! grep -qE '^<[5-7]>' "$work/warning.log"
  check "$daemon --log-level warning: no info line" $?

  run "$daemon" --log-level loud > /dev/null 2>&1
  [ $? -eq 2 ]
  check "$daemon --log-level loud: usage error (exit 2)" $?
done
exit $failed
