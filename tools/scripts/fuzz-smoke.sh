#!/usr/bin/env bash
# CI piece (.ci/run): builds the libFuzzer targets (CMake preset "fuzz": clang,
# -fsanitize=fuzzer,address,undefined) into build-fuzz/ (or $RIG_FUZZ_BUILD_DIR) and fuzzes
# each for $RIG_FUZZ_SECONDS s (default 30) from its seed corpus (tests/fuzz/corpus/<t>)
# and its regressions (tests/fuzz/regressions/<t>). New corpus entries stay in the build
# tree; a crash is written to build-fuzz/artifacts/<t>/ and fails the script: copy it to
# tests/fuzz/regressions/<t>/<what-it-found> with the fix. A missing or empty seed corpus
# fails the target too. Prints one line per target
# (executions, corpus size, coverage) and a total. Targets: all, or the ones named.
#   RIG_FUZZ_SECONDS=600 tools/scripts/fuzz-smoke.sh fuzz_rigd_config
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD_DIR=${RIG_FUZZ_BUILD_DIR:-build-fuzz}
SECS=${RIG_FUZZ_SECONDS:-30}
TARGETS=("$@")
if [[ ${#TARGETS[@]} -eq 0 ]]; then
  TARGETS=(fuzz_cas22 fuzz_cas10 fuzz_and18 fuzz_ci600_reply fuzz_indicator_framer fuzz_esm303_reply
           fuzz_rigd_config fuzz_method_json fuzz_control_request fuzz_web_routes fuzz_force_table)
fi
cmake --preset fuzz -B "$BUILD_DIR" -DRIG_FUZZ_SECONDS="$SECS" >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)" --target "${TARGETS[@]}"
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
total=0
failed=()
for t in "${TARGETS[@]}"; do
  # libFuzzer starts from nothing when a corpus directory is missing and still "passes":
  # a missing or empty seed corpus is a failure.
  if [[ -z "$(ls -A "tests/fuzz/corpus/$t" 2>/dev/null)" ]]; then
    failed+=("$t")
    echo "fuzz-smoke: $t FAILED: no seed corpus in tests/fuzz/corpus/$t"
    continue
  fi
  work="$BUILD_DIR/tests/fuzz/corpus/$t"
  art="$BUILD_DIR/artifacts/$t"
  rm -rf "$art"
  mkdir -p "$work" "$art"
  log="$BUILD_DIR/artifacts/$t.log"
  set +e
  "$BUILD_DIR/tests/fuzz/$t" -max_total_time="$SECS" -print_final_stats=1 -artifact_prefix="$art/" \
      -timeout=10 -rss_limit_mb=2048 "$work" "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  corp=$(ls "$work" | wc -l)
  total=$((total + ${execs:-0}))
  if [[ $rc -ne 0 ]]; then
    failed+=("$t")
    echo "fuzz-smoke: $t FAILED (exit $rc): $(ls "$art" | tr '\n' ' '); log $log"
    grep -m5 -E 'ERROR|runtime error|invariant failed|deadly signal' "$log" || true
  else
    echo "fuzz-smoke: $t ok: ${execs:-?} executions in ${SECS}s, coverage ${cov:-?}, corpus $corp"
  fi
done
echo "fuzz-smoke: ${#TARGETS[@]} targets, $total executions, ${#failed[@]} finding(s)${failed:+: ${failed[*]}}"
[[ ${#failed[@]} -eq 0 ]]
