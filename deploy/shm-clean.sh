#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Removes the Fast DDS shared-memory files of processes that are gone: first `fastdds shm clean`
# (zombie segments and ports it recognises), then every /dev/shm/fastrtps_* and sem.fastrtps_* file that no running
# process has open or mapped (Fast DDS 2.9 leaves the port files of a SIGKILLed participant, and
# `shm clean` does not remove them). Run it before starting a daemon after a crash; the systemd
# units do. Prints what it removed. Safe while other daemons run: files they use are open/mapped.
# Run it as root with every capability (the systemd units run it outside their sandbox): a
# process whose maps it cannot read (a container's PID 1, say) is counted and named in the last
# line, and files only such a process uses could be removed. The list of files in use is kept in
# memory, not in a temporary file (a read-only /tmp must not empty it).
set -u
fastdds shm clean > /dev/null 2>&1 || true
in_use=""
unreadable=0
for p in /proc/[0-9]*; do
  if ! maps=$(cat "$p/maps" 2> /dev/null) || ! fds=$(ls -l "$p/fd" 2> /dev/null); then
    [ -d "$p" ] && unreadable=$((unreadable + 1))
    continue
  fi
  in_use+=$(awk '$6 ~ /^\/dev\/shm\// { print $6 }' <<< "$maps")$'\n'
  in_use+=$(awk '$NF ~ /^\/dev\/shm\// { print $NF }' <<< "$fds")$'\n'
done
used() { grep -qxF -- "$1" <<< "$in_use"; }
removed=0
for f in /dev/shm/fastrtps_*; do
  [ -e "$f" ] || continue
  used "$f" && continue
  case "$f" in *_el|*_sl) base=${f%_*}; used "$base" && continue ;; esac
  rm -f "$f" && removed=$((removed + 1)) && echo "shm-clean: removed $f"
done
# A port's named mutex goes only with its port file (a live port may have it closed between uses).
for f in /dev/shm/sem.fastrtps_*_mutex; do
  [ -e "$f" ] || continue
  port=${f#/dev/shm/sem.}
  port=/dev/shm/${port%_mutex}
  [ -e "$port" ] && continue
  used "$f" && continue
  rm -f "$f" && removed=$((removed + 1)) && echo "shm-clean: removed $f"
done
echo "shm-clean: $removed stale file(s) removed$([ "$unreadable" = 0 ] || echo "; $unreadable process(es) could not be read")"
