# SPDX-License-Identifier: Apache-2.0
# What the deploy scripts share (sourced, not run): building once, picking a domain the same way
# everywhere, starting daemons in the background and stopping them all on exit.
#
#   source "$root/deploy/lib.sh"
#   hk_build hk-plant hk-controller        # install-deps, configure, build these targets (once)
#   domain=$(hk_pick_domain 100 199)       # a domain in [lo, hi] no running hk daemon uses
#   hk_start "$out/plant.log" /dev/null "$bin/plant/hk-plant" --name r ...  # pid in $HK_STARTED
#   hk_stop_all                             # SIGTERM to every started daemon, then wait
#   hk_fresh_out "$out" || exit 2           # empty a run's output folder (or refuse to)
#
# hk_start installs hk_stop_all as the EXIT trap the first time.

HK_PIDS=()
HK_STARTED=""

# Installs the packages, configures build/ (RelWithDebInfo) and builds the given targets.
hk_build() {
  local root
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  "$root/deploy/install-deps.sh"
  cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
  cmake --build "$root/build" -j "$(nproc)" --target "$@" > /dev/null
}

# Empties DIR for a run's output and makes it again, marked as a run's (.hk-run-output). A DIR
# given on the command line is deleted whole, so only one of these: a new or empty folder, one
# marked by an earlier run of this user (the mark and the folder ours, the folder not writable by
# others), or one strictly under the repository's out/. Never /, the home folder, the
# repository or a folder holding either (checked on the resolved path, links followed). Prints the
# reason and returns 1 otherwise.
hk_fresh_out() {
  local dir=$1 root real home
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd -P)
  real=$(realpath -m -- "$dir") || return 1
  home=$(realpath -m -- "${HOME:-/root}")
  if [ "$real" = / ] || [[ "$home/" == "$real/"* ]] || [[ "$root/" == "$real/"* ]]; then
    echo "refusing to empty $dir ($real): it is /, or holds the home folder or the repository" >&2
    return 1
  fi
  if [ -e "$real" ] && [ ! -d "$real" ]; then
    echo "refusing to empty $dir: it is not a folder" >&2
    return 1
  fi
  # A run's: the mark is ours (our user's, in a folder others cannot write), or it is strictly
  # under out/ (not out/ itself, which holds every earlier run).
  if [ -d "$real" ] && [ -n "$(ls -A -- "$real")" ] &&
     ! { [ -O "$real/.hk-run-output" ] && [ -O "$real" ] && [ -z "$(find "$real" -maxdepth 0 -perm -o+w)" ]; } &&
     [[ "$real" != "$root/out/"?* ]]; then
    echo "refusing to empty $dir: it holds files no run made (remove it yourself, or name a new folder)" >&2
    return 1
  fi
  rm -rf -- "$real" && mkdir -p -- "$real" && : > "$real/.hk-run-output"
}

# A domain id in [lo, hi] that no running hk daemon was started with (--domain N), drawn at
# random so that scripts started together rarely meet.
hk_pick_domain() {
  local lo=$1 hi=$2 used candidate tries
  used=$(ps -eo args= 2> /dev/null | grep -oE 'hk-[a-z]+ .*--domain[ =][0-9]+' |
         grep -oE -- '--domain[ =][0-9]+' | grep -oE '[0-9]+' | sort -u || true)
  for tries in $(seq 1 50); do
    candidate=$(( lo + (RANDOM + $$ + tries) % (hi - lo + 1) ))
    if ! printf '%s\n' "$used" | grep -qx "$candidate"; then
      echo "$candidate"
      return 0
    fi
  done
  echo "$lo"
}

# Starts `command...` in the background, its stderr appended to ERR_LOG and its stdout to OUT_LOG;
# its pid is $HK_STARTED.
hk_start() {
  local err=$1 out=$2
  shift 2
  [ ${#HK_PIDS[@]} -gt 0 ] || trap hk_stop_all EXIT
  "$@" >> "$out" 2>> "$err" &
  HK_STARTED=$!
  HK_PIDS+=("$HK_STARTED")
}

# SIGTERM to every daemon hk_start started, then waits for them.
hk_stop_all() {
  local p
  for p in "${HK_PIDS[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  HK_PIDS=()
}
