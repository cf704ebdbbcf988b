#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, then runs the main job on
# its embedded defaults - the emulated instruments, the daemon on a local SQLite file, one
# trial at 500 mm/min on a demo specimen, its CSV export, its replay in the DEM twin and
# the comparison report - and prints where everything is.
#   DEMO_METHOD=paper-500  DEMO_SEEDS=2  DEMO_TEXTURE="sandy loam"  DEMO_WATER=20  DEMO_EMULATE_SEED=1
#   RIG_HOME=./var  (environment overrides)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
"$here/install-deps.sh"
"$here/build.sh"
bin="$(cd "$root" && realpath -m "${RIG_BUILD_DIR:-build}")/tools"
RIG="$bin/rig/rig"
export RIG_HOME="${RIG_HOME:-$PWD/var}"
METHOD="${DEMO_METHOD:-paper-500}"
SEEDS="${DEMO_SEEDS:-2}"
mkdir -p "$RIG_HOME/dev" "$RIG_HOME/exports" "$RIG_HOME/reports" "$RIG_HOME/logs"

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

# The demo specimen (step 3), which the emulated soil stands for: one pair of variables
# for both, so the replay compares like with like.
DEMO_TEXTURE="${DEMO_TEXTURE:-sandy loam}"
DEMO_WATER="${DEMO_WATER:-20}"
DEMO_EMULATE_SEED="${DEMO_EMULATE_SEED:-1}"

# 1. The emulated CI-600A and stand (no hardware configured), over the soil law of the
#    demo specimen: its peaks at 500 mm/min are the paper's Table 10 values (74.1 N
#    compressive, 1.765 N adhesive for sandy loam at 20 %), at 50 mm/min (DEMO_METHOD=paper-50)
#    its Table 11 values (45.1 N, 1.785 N), a power law between (paper-250), times the
#    replicate scatter of the seed's first penetration (5 % SD; seed 1: 0.987 and 1.080,
#    tools/emulate/README.md).
cat > "$RIG_HOME/emulate.toml" <<TOML
indicator-link = "$RIG_HOME/dev/indicator"
stand-link = "$RIG_HOME/dev/stand"
control = "$RIG_HOME/emulate.sock"
seed = $DEMO_EMULATE_SEED
[indicator]
baud = 115200
[soil]
texture = "$DEMO_TEXTURE"
water-pct = $DEMO_WATER
TOML
"$bin/emulate/rig-emulate" --config "$RIG_HOME/emulate.toml" > "$RIG_HOME/logs/emulate.out" 2> "$RIG_HOME/logs/emulate.log" &
pids+=($!)
for _ in $(seq 100); do grep -q '^READY' "$RIG_HOME/logs/emulate.out" 2>/dev/null && break; sleep 0.1; done
grep '^READY' "$RIG_HOME/logs/emulate.out" || { echo "demo: rig-emulate did not start (see $RIG_HOME/logs/emulate.log)"; exit 1; }

# 2. The daemon on its embedded defaults ($RIG_HOME/soilrig.db, $RIG_HOME/rigd.sock,
#    the emulators' links), but at the emulator's 115200 baud, with the browser view on
#    http://127.0.0.1:${RIG_DEMO_WEB_PORT:-8080}/ (control token printed below).
web_token=demo-$(od -An -N8 -tx8 /dev/urandom | tr -d ' ')
cat > "$RIG_HOME/rigd.toml" <<TOML
[indicator]
baud = 115200
[web]
enabled = true
listen = "127.0.0.1:${RIG_DEMO_WEB_PORT:-8080}"
control_tokens = ["$web_token"]
TOML
echo "demo: browser view http://127.0.0.1:${RIG_DEMO_WEB_PORT:-8080}/ (control token $web_token)"
"$bin/rigd/rigd" --config "$RIG_HOME/rigd.toml" 2> "$RIG_HOME/logs/rigd.log" &
pids+=($!)
for _ in $(seq 100); do "$RIG" status >/dev/null 2>&1 && break; sleep 0.2; done
for _ in $(seq 50); do "$RIG" status --json 2>/dev/null | grep -q '"frame_rate_hz": [1-9]' && break; sleep 0.2; done
"$RIG" status || echo "demo: an instrument is not answering yet (rig status above); the trial will say what is missing"

# 3. The demo specimen: sandy loam at 20 % water content (paper Tables 1 and 8).
#    (DEMO_METHOD: paper-500, paper-250 or paper-50, the paper's protocol at that speed.)
spec=$("$RIG" specimen add --from-reference "$DEMO_TEXTURE" --water "$DEMO_WATER" --label demo | sed -n 's/^specimen \([0-9]*\).*/\1/p' | head -1)
[ -n "$spec" ] || { echo "demo: could not add the demo specimen"; exit 1; }

# 4. One trial.
echo "demo: running $METHOD on specimen $spec (30 mm in, out at 5 mm/min: several minutes)"
"$RIG" run --specimen "$spec" --method "$METHOD" --yes --json > "$RIG_HOME/logs/run.json"
trial=$(sed -n 's/.*"trial_id":\([0-9]*\).*/\1/p' "$RIG_HOME/logs/run.json" | tail -1)
csv="$RIG_HOME/exports/trial-$trial.csv"
"$RIG" export "$trial" --csv "$csv"

# 5. Its replay in the twin and the comparison report. The twin's Δγ and f0
#    (and G and the rate law's beta) come from the active calibration; a fresh database has
#    none, so the demo calibrates the demo specimen's texture against the shipped Tables 10
#    and 11 (500 and 50 mm/min) first - cheaply: 2 seeds instead of 10, the first 10 mm of the
#    extraction at x10, which is quasi-static in the twin (rig calibrate's default;
#    sim/README.md "Extraction window and speed-up"). The replay then runs the trial's own
#    speed with the compression the rate law gives there (sim/README.md "Rate law").
replay_note=""
"$RIG" import-reference > "$RIG_HOME/logs/import.txt" 2>&1 || true
ncal=$(sqlite3 "$RIG_HOME/soilrig.db" "SELECT count(*) FROM calibrations" 2>/dev/null || echo 0)
if [ "${ncal:-0}" = "0" ]; then
  echo "demo: no calibration yet: calibrating $DEMO_TEXTURE on the paper's Tables 10 and 11 (2 seeds, about 4 minutes on 2 cores)"
  "$RIG" calibrate --texture "$DEMO_TEXTURE" --speed 50 --speed 500 --seeds 2 --name "demo-${DEMO_TEXTURE// /-}" > "$RIG_HOME/logs/calibrate.txt" 2>&1 || echo "demo: calibration failed (see $RIG_HOME/logs/calibrate.txt)"
fi
if "$RIG" replay "$trial" --seeds "$SEEDS" --out "$RIG_HOME/reports/trial-$trial" > "$RIG_HOME/logs/replay.txt" 2>&1; then
  cat "$RIG_HOME/logs/replay.txt"
  replay_note="replay:   $RIG_HOME/reports/trial-$trial/"
else
  replay_note="replay:   failed (see $RIG_HOME/logs/replay.txt)"
fi
"$RIG" report --out "$RIG_HOME/reports" > "$RIG_HOME/logs/report.txt" 2>&1 && replay_note="$replay_note
report:   $RIG_HOME/reports/index.html"

echo
echo "database: $RIG_HOME/soilrig.db"
echo "CSV:      $csv"
[ -n "$replay_note" ] && echo "$replay_note"
"$RIG" show "$trial" | grep -Ei 'status|compressive|adhesive' || true
