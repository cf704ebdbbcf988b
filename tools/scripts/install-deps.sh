#!/usr/bin/env bash
# Installs the Debian 12 packages SoilRig builds and tests with, if any are missing.
# Everything comes from Debian, except uPlot (rigd's browser plots): the build runs
# `npm ci` on tools/rigd/web/package-lock.json (exact version and hash).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libboost-dev            # Asio, Beast, Math (header-only in 1.74)
  libserialport-dev       # serial ports (open, configure, enumerate)
  libsqlite3-dev libsqlitecpp-dev sqlite3
  libeigen3-dev libspdlog-dev libcli11-dev nlohmann-json3-dev libtomlplusplus-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsystemd-dev systemd  # sd_notify; systemd-analyze verify in the tests
  udev                    # udevadm test of the installed udev rule (the package test)
  lintian                 # the package test checks the .deb has no lintian errors
  libxml2-utils           # xmllint: the SVG well-formedness test
  librsvg2-bin            # rsvg-convert: `rig plot --out FILE.png`
  groff-base              # groff: the generated man pages are rendered by their test
  clang libclang-rt-14-dev  # libFuzzer targets and sanitizer runtimes
  nodejs npm              # npm ci: uPlot for rigd's browser view
  python3 chromium chromium-driver  # the browser test (tests/browser, label browser)
  slurm-wlm munge         # the campaign tests' local cluster (tools/scripts/slurm-local.sh)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && continue
  # A Node.js from elsewhere (e.g. NodeSource's nodejs, which bundles npm and conflicts
  # with Debian's npm package) serves `npm ci` as well: only a missing command is missing.
  if { [ "$p" = nodejs ] && command -v node >/dev/null; } || { [ "$p" = npm ] && command -v npm >/dev/null; }; then
    continue
  fi
  missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
