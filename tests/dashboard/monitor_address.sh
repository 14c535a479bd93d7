# SPDX-License-Identifier: Apache-2.0
# Sourced by the dashboard's tests. monitor_address LOG KIND: the address a starting hk-monitor
# logs ("dashboard at http://HOST:PORT" for KIND dashboard, "Foxglove at ws://HOST:PORT" for
# foxglove), printed as HOST:PORT once it is in LOG; empty after 10 s without it.
monitor_address() {
  local pattern address=""
  case "$2" in
    dashboard) pattern='s/.*dashboard at http:\/\/\([0-9.]*:[0-9]*\).*/\1/p' ;;
    foxglove) pattern='s/.*Foxglove at ws:\/\/\([0-9.]*:[0-9]*\).*/\1/p' ;;
  esac
  for _ in $(seq 100); do
    address=$(sed -n "$pattern" "$1" 2> /dev/null | head -1)
    [ -n "$address" ] && break
    sleep 0.1
  done
  echo "$address"
}
