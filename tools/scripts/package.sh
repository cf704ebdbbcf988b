#!/usr/bin/env bash
# Builds the Debian package soilrig_<version>-<release>_amd64.deb from the build folder
# (build/, or $RIG_BUILD_DIR): configures it for /usr (CMAKE_INSTALL_PREFIX=/usr, which the
# package's units name), builds what is out of date, runs `cpack -G DEB` and prints the
# .deb's path, its only line on stdout (the build's output goes to stderr).
# RIG_PACKAGE_VERSION=0.1.1 packages the build as that version (cpack -D
# CPACK_PACKAGE_VERSION; the build itself is unchanged). The .deb is written to
# $RIG_PACKAGE_DIR (default: the build folder). Extra arguments go to cmake's configure.
# Install it with `apt install ./soilrig_*.deb` (README.md, "Install the package").
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD_DIR=${RIG_BUILD_DIR:-build}
OUT_DIR=${RIG_PACKAGE_DIR:-$BUILD_DIR}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=${RIG_BUILD_TYPE:-RelWithDebInfo} \
      -DCMAKE_INSTALL_PREFIX=/usr "$@" >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)" >&2
mkdir -p "$OUT_DIR"
OUT_DIR=$(cd "$OUT_DIR" && pwd)
args=(-G DEB --config "$BUILD_DIR/CPackConfig.cmake" -B "$OUT_DIR")
[ -z "${RIG_PACKAGE_VERSION:-}" ] || args+=(-D "CPACK_PACKAGE_VERSION=$RIG_PACKAGE_VERSION")
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! cpack "${args[@]}" >"$log" 2>&1; then
  cat "$log" >&2
  echo "package.sh: cpack failed" >&2
  exit 1
fi
deb=$(sed -n 's/^CPack: - package: \(.*\.deb\) generated\.$/\1/p' "$log" | tail -n 1)
[ -n "$deb" ] && [ -f "$deb" ] || { cat "$log" >&2; echo "package.sh: cpack named no .deb" >&2; exit 1; }
# cpack's own staging copy is of no further use.
rm -rf "$OUT_DIR/_CPack_Packages"
echo "$deb"
