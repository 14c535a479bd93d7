#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs every Debian 12 package homeokinesis-dds needs to build, test and benchmark.
# Then the dashboard's npm packages (dashboard/web/package-lock.json) into dashboard/web/node_modules.
# Idempotent: when everything is installed it only checks (about a second) and changes nothing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config          # build
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools   # Fast DDS 2.9 and its IDL generator
  libeigen3-dev                      # linear algebra of the controller
  libode-dev                         # physics of the plants
  libfftw3-dev                       # spectra (short-time Fourier transforms) of the monitor
  catch2                             # unit tests (v2)
  libcli11-dev                       # command lines
  nlohmann-json3-dev                 # checkpoints, JSON results
  libspdlog-dev                      # daemon logs: levels, journald priorities, JSON lines
  libtomlplusplus-dev                # --config files and scenarios (TOML)
  python3 python3-numpy              # independent reference of the step (tests only)
  clang-format                       # formatting check
  clang libclang-rt-14-dev           # libFuzzer harnesses (tests/fuzz), run by deploy/test.sh
  gnuplot-nox                        # figures (PNG) of the monitor
  systemd                            # systemd-analyze verify of the units (tests)
  stress-ng                          # background CPU load of deploy/soak.sh --load
  rt-tests                           # cyclictest, the wake-up baseline of deploy/bench.sh
  iproute2                           # ip netns: the hosts of the multi-host test
  openssl                            # deploy/security/make-security.sh (CA, identities, signing)
  tcpdump                            # the security test's capture (no plaintext on the wire)
  cyclonedds-dev cyclonedds-tools    # the interop test: a Cyclone DDS client (idlc) taps our topics
  libwebsocketpp-dev libasio-dev     # the monitor's live dashboard: HTTP + WebSocket server
  chromium                           # the dashboard's browser test (headless)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

root=$(cd "$(dirname "$0")/.." && pwd)
# The dashboard's npm packages (uPlot; puppeteer-core for its test), exactly as the lock file pins
# them; again only when the lock file changed (its copy in node_modules is the stamp).
npm_packages() {
  local web=$root/dashboard/web
  if cmp -s "$web/package-lock.json" "$web/node_modules/.hk-package-lock.json"; then
    echo "install-deps: dashboard npm packages present"
    return
  fi
  echo "install-deps: npm ci in dashboard/web"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$web/package-lock.json" "$web/node_modules/.hk-package-lock.json"
}
# Node.js and npm: Debian's, unless the machine has them already (a newer Node.js with its own
# npm, which Debian's npm package would conflict with).
command -v npm > /dev/null || missing+=(nodejs npm)

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  npm_packages
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing ${missing[*]}; run as root (or with sudo) to install them" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq -o Dpkg::Use-Pty=0 "${missing[@]}"
npm_packages
