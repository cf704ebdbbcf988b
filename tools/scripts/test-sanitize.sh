#!/usr/bin/env bash
# CI piece (.ci/run): builds everything with ASan+UBSan (CMake preset "asan": clang,
# -DRIG_SANITIZE=ON, no benchmarks) into build-asan/ (or $RIG_ASAN_BUILD_DIR) and runs the
# whole test suite under the sanitizers, except the labels in $RIG_ASAN_EXCLUDE (default
# "slow|fuzz|slurm": the long physics runs, which exercise no code the unit tests do not and
# take ~10x longer sanitized, and the libFuzzer runs, which fuzz-smoke.sh does; the fuzz
# corpora and regressions still run here as the *_replay tests), and the Slurm campaign test,
# which needs the local cluster .ci/run starts around its own slurm step; also "package",
# the .deb installed on the machine, which .ci/run runs in its own step. Any sanitizer report
# aborts the process and fails its test. Extra arguments go to ctest.
#   CXX=g++ tools/scripts/test-sanitize.sh      # gcc's sanitizers instead of clang's
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD_DIR=${RIG_ASAN_BUILD_DIR:-build-asan}
EXCLUDE=${RIG_ASAN_EXCLUDE:-slow|fuzz|browser|slurm|package}  # browser, slurm: chromium and Slurm daemons, not our code; CI minutes
extra=()
[[ -n "${CXX:-}" ]] && extra+=("-DCMAKE_CXX_COMPILER=$CXX")
cmake --preset asan -B "$BUILD_DIR" "${extra[@]}" >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)"
# abort_on_error: a report is a crash the test sees; the leak checker at every exit.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
echo "test-sanitize: ctest in $BUILD_DIR excluding labels '$EXCLUDE' (ASAN_OPTIONS=$ASAN_OPTIONS)"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" --timeout 1800 -LE "$EXCLUDE" "$@"
