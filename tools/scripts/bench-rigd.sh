#!/usr/bin/env bash
# Benchmark: rigd's CPU time while the indicator streams 200 frames/s (CI-600A
# A/D 200/s, interval 0, 115200 baud), idle and during a paper-500 trial (samples stored),
# each over BENCH_SECONDS (default 20). Prints % of one core for rigd and, measured over
# the same seconds, for the emulator that feeds it; run it several times and quote the
# median. Uses an existing build (RIG_BUILD_DIR, default build).
# Also prints the trial's frame arrival -> commit p50/p99 (rigd's status: storage
# commit_p50_ms / commit_p99_ms, over the daemon's life, i.e. that one trial).
# BENCH_WEB_CLIENTS="0 1 5": rigd with its browser view on, once per count of WebSocket
# clients on /ws (each reads every message, as a browser does): a fresh rigd each time,
# the clients connected before its trial starts, so the commit figures are all theirs.
#   tools/scripts/bench-rigd.sh
#   BENCH_SECONDS=5 BENCH_WEB_CLIENTS="0 1 5" tools/scripts/bench-rigd.sh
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
web_clients=${BENCH_WEB_CLIENTS:-}
web_port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
printf '[indicator]\nbaud = 115200\n' > "$home/rigd.toml"
[ -n "${BENCH_READ_HOLD_MS:-}" ] && printf 'read_hold_ms = %s\n' "$BENCH_READ_HOLD_MS" >> "$home/rigd.toml"
[ -n "$web_clients" ] && printf '[web]\nenabled = true\nlisten = "127.0.0.1:%s"\n' "$web_port" >> "$home/rigd.toml"
# A WebSocket client that reads and drops every message (stdlib only).
cat > "$home/ws_reader.py" <<'PY'
import base64, os, socket, sys
s = socket.create_connection(("127.0.0.1", int(sys.argv[1])))
key = base64.b64encode(os.urandom(16)).decode()
s.sendall(f"GET /ws HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
          f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n".encode())
while s.recv(65536):
    pass
PY
start_rigd() {
  "$bin/rigd/rigd" --config "$home/rigd.toml" 2>> "$home/rigd.log" &
  rigd=$!
  pids+=($rigd)
  for _ in $(seq 100); do "$bin/rig/rig" status --json 2>/dev/null | grep -q '"frame_rate_hz": [1-9]' && break; sleep 0.2; done
  hz=$("$bin/rig/rig" status --json | sed -n 's/.*"frame_rate_hz": \([0-9.]*\).*/\1/p' | head -1)
}
stop_rigd() { kill "$rigd" 2>/dev/null || true; wait "$rigd" 2>/dev/null || true; }
# "p50 X ms, p99 Y ms (N samples)" from rigd's status (n/a from a rigd without them).
commit_latency() {
  "$bin/rig/rig" status --json | python3 -c 'import json, sys
s = json.load(sys.stdin)["storage"]
f = lambda k: "%.1f" % s[k] if k in s else "n/a"
print("p50 %s ms, p99 %s ms (%s samples)" % (f("commit_p50_ms"), f("commit_p99_ms"), s.get("commit_samples", "n/a")))'
}
start_rigd
# CPU time in ns from the scheduler's own accounting (schedstat: exact, where /proc/PID/stat
# counts 10 ms ticks), summed over the process's threads; and its threads' context switches,
# i.e. its wake-ups, which the machine's noise does not change.
cpu() { cat /proc/"$1"/task/*/schedstat 2>/dev/null | awk '{ s += $1 } END { printf "%d", s }'; }
wakeups() { cat /proc/"$1"/task/*/status 2>/dev/null | awk '/ctxt_switches/ { s += $2 } END { printf "%d", s }'; }
# Sets rigd_pct, emu_pct and rigd_wps (rigd's wake-ups a second): both over the same interval.
measure() {
  local a b ea eb wa wb
  a=$(cpu $rigd); ea=$(cpu $emu); wa=$(wakeups $rigd); sleep "$secs"; b=$(cpu $rigd); eb=$(cpu $emu); wb=$(wakeups $rigd)
  rigd_pct=$(awk -v d=$((b - a)) -v s="$secs" 'BEGIN { printf "%.2f", 100 * d / 1e9 / s }')
  emu_pct=$(awk -v d=$((eb - ea)) -v s="$secs" 'BEGIN { printf "%.2f", 100 * d / 1e9 / s }')
  rigd_wps=$(awk -v d=$((wb - wa)) -v s="$secs" 'BEGIN { printf "%.0f", d / s }')
}
measure
idle=$rigd_pct idle_emu=$emu_pct idle_wps=$rigd_wps
spec=$("$bin/rig/rig" specimen add --from-reference "sandy loam" --water 20 | sed -n 's/^specimen \([0-9]*\).*/\1/p')
# paper-50 with web clients: 30 mm at 50 mm/min outlasts a measurement.
run_trial() {
  "$bin/rig/rig" run --specimen "$spec" --method "$1" --yes > "$home/run.txt" 2>&1 &
  pids+=($!)
  sleep 3
}
if [ -n "$web_clients" ]; then
  for n in $web_clients; do
    stop_rigd
    start_rigd
    readers=()
    for _ in $(seq "$n"); do python3 "$home/ws_reader.py" "$web_port" & readers+=($!); pids+=($!); done
    sleep 1
    run_trial paper-50
    measure
    state=$("$bin/rig/rig" status --json | grep -c '"state": *"running"' || true)
    echo "rigd CPU during a trial with $n WebSocket client(s): ${rigd_pct} % of one core (emulator ${emu_pct} %, rigd ${rigd_wps} wake-ups/s); frame -> commit $(commit_latency)$([ "$state" = 0 ] && echo " WARNING: the trial ended before the measurement did: $(tail -1 "$home/run.txt")")"
    "$bin/rig/rig" abort --reason "benchmark done" > /dev/null 2>&1 || true
    for r in "${readers[@]}"; do kill "$r" 2>/dev/null || true; done
  done
  exit 0
fi
run_trial paper-500
measure
busy=$rigd_pct busy_emu=$emu_pct busy_wps=$rigd_wps
latency=$(commit_latency)
"$bin/rig/rig" abort --reason "benchmark done" > /dev/null 2>&1 || true
echo "rigd CPU at ${hz} frames/s: idle ${idle} % of one core, during a trial ${busy} % (over ${secs} s each; goal < 2 %)"
echo "rig-emulate CPU, same intervals: idle ${idle_emu} %, during the trial ${busy_emu} %"
echo "rigd wake-ups: idle ${idle_wps}/s, during the trial ${busy_wps}/s"
echo "frame arrival -> commit during the trial: ${latency}"
