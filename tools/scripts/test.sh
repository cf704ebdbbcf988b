#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, and runs every test
# (unit, end-to-end and the labelled slow physics set). Exit code = ctest's.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
"$here/install-deps.sh"
"$here/build.sh"
cd "$here/../.."
# RIG_REQUIRE_ALL=1 (.ci/run sets it): a test whose precondition is missing (root, a
# tmpfs mount, xmllint) fails instead of skipping (tests/support rig/test/require.hpp).
ctest --test-dir "${RIG_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)" --timeout 1200 "$@"
