#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Removes the Fast DDS shared-memory files of processes that are gone: first `fastdds shm clean`
# (zombie segments and ports it recognises), then every /dev/shm/fastrtps_* and sem.fastrtps_* file that no running
# process has open or mapped (Fast DDS 2.9 leaves the port files of a SIGKILLed participant, and
# `shm clean` does not remove them). Run it before starting a daemon after a crash; the systemd
# units do. Prints what it removed. Safe while other daemons run: files they use are open/mapped.
set -u
fastdds shm clean > /dev/null 2>&1 || true
in_use=$(mktemp)
trap 'rm -f "$in_use"' EXIT
for p in /proc/[0-9]*; do
  cat "$p/maps" 2> /dev/null | awk '$6 ~ /^\/dev\/shm\// { print $6 }'
  ls -l "$p/fd" 2> /dev/null | awk '$NF ~ /^\/dev\/shm\// { print $NF }'
done | sort -u > "$in_use"
removed=0
for f in /dev/shm/fastrtps_*; do
  [ -e "$f" ] || continue
  grep -qxF "$f" "$in_use" && continue
  case "$f" in *_el|*_sl) base=${f%_*}; grep -qxF "$base" "$in_use" && continue ;; esac
  rm -f "$f" && removed=$((removed + 1)) && echo "shm-clean: removed $f"
done
# A port's named mutex goes only with its port file (a live port may have it closed between uses).
for f in /dev/shm/sem.fastrtps_*_mutex; do
  [ -e "$f" ] || continue
  port=${f#/dev/shm/sem.}
  port=/dev/shm/${port%_mutex}
  [ -e "$port" ] && continue
  grep -qxF "$f" "$in_use" && continue
  rm -f "$f" && removed=$((removed + 1)) && echo "shm-clean: removed $f"
done
echo "shm-clean: $removed stale file(s) removed"
