#!/usr/bin/env bash
# Benchmark: rigd's CPU time while the indicator streams 200 frames/s (CI-600A
# A/D 200/s, interval 0, 115200 baud), idle and during a paper-500 trial (samples stored),
# each over BENCH_SECONDS (default 20). Prints % of one core for rigd and, measured over
# the same seconds, for the emulator that feeds it; run it several times and quote the
# median. Uses an existing build (RIG_BUILD_DIR, default build).
#   tools/scripts/bench-rigd.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$(cd "$root" && realpath -m "${RIG_BUILD_DIR:-build}")/tools"
secs=${BENCH_SECONDS:-20}
home=$(mktemp -d -t bench-rigd.XXXXXX)
export RIG_HOME="$home"
mkdir -p "$home/dev"
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null; rm -rf "$home"' EXIT
cat > "$home/emulate.toml" <<TOML
indicator-link = "$home/dev/indicator"
stand-link = "$home/dev/stand"
control = "$home/emulate.sock"
[indicator]
baud = 115200
adc-rate = 200
interval = 0
TOML
"$bin/emulate/rig-emulate" --config "$home/emulate.toml" > "$home/emulate.out" 2>/dev/null &
emu=$!
pids+=($emu)
for _ in $(seq 100); do grep -q '^READY' "$home/emulate.out" 2>/dev/null && break; sleep 0.1; done
printf '[indicator]\nbaud = 115200\n' > "$home/rigd.toml"
"$bin/rigd/rigd" --config "$home/rigd.toml" 2> "$home/rigd.log" &
rigd=$!
pids+=($rigd)
for _ in $(seq 100); do "$bin/rig/rig" status --json 2>/dev/null | grep -q '"frame_rate_hz": [1-9]' && break; sleep 0.2; done
hz=$("$bin/rig/rig" status --json | sed -n 's/.*"frame_rate_hz": \([0-9.]*\).*/\1/p' | head -1)
tck=$(getconf CLK_TCK)
cpu() { awk '{print $14 + $15}' "/proc/$1/stat"; }
# Sets rigd_pct and emu_pct: both processes over the same interval.
measure() {
  local a b ea eb
  a=$(cpu $rigd); ea=$(cpu $emu); sleep "$secs"; b=$(cpu $rigd); eb=$(cpu $emu)
  rigd_pct=$(awk -v d=$((b - a)) -v t="$tck" -v s="$secs" 'BEGIN { printf "%.2f", 100 * d / t / s }')
  emu_pct=$(awk -v d=$((eb - ea)) -v t="$tck" -v s="$secs" 'BEGIN { printf "%.2f", 100 * d / t / s }')
}
measure
idle=$rigd_pct idle_emu=$emu_pct
spec=$("$bin/rig/rig" specimen add --from-reference "sandy loam" --water 20 | sed -n 's/^specimen \([0-9]*\).*/\1/p')
"$bin/rig/rig" run --specimen "$spec" --method paper-500 --yes > "$home/run.txt" 2>&1 &
pids+=($!)
sleep 3
measure
busy=$rigd_pct busy_emu=$emu_pct
"$bin/rig/rig" abort --reason "benchmark done" > /dev/null 2>&1 || true
echo "rigd CPU at ${hz} frames/s: idle ${idle} % of one core, during a trial ${busy} % (over ${secs} s each; goal < 2 %)"
echo "rig-emulate CPU, same intervals: idle ${idle_emu} %, during the trial ${busy_emu} %"
