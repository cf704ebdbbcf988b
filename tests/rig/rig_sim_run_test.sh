#!/bin/sh
# `rig sim run`: one line per seed on stdout, a curve CSV and a metadata JSON per seed; with
# the pore field on (pore.storage_modulus_pa > 0) two more columns, the water's part of the
# compressive peak and the bed's mean excess pressure there, the same values as the JSON's.
# One seed of the paper's bed, the first 0.3 mm of the extraction (a few seconds each).
# Usage: rig_sim_run_test.sh RIG_BINARY
set -u
rig="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run() { "$rig" sim run --texture "sandy loam" --water 15 --method paper-500 --seeds 1 --threads 1 \
          --set replay.extraction_window_mm=0.3 "$@"; }

run --out "$tmp/dry" >"$tmp/dry.txt" 2>"$tmp/dry.err" || fail "run without the field: $(tail -3 "$tmp/dry.err")"
head -n 1 "$tmp/dry.txt" | grep -q '^seed,particles,bulk_density_g_cm3,compressive_n,compressive_at_mm,adhesive_n,adhesive_at_mm,wall_s$' \
  || fail "header without the field: $(head -n 1 "$tmp/dry.txt")"
[ "$(wc -l <"$tmp/dry.txt")" -eq 2 ] || fail "not one row per seed: $(cat "$tmp/dry.txt")"
# The curve CSV has CRLF line ends (RFC 4180, as every CSV rig writes).
head -n 1 "$tmp/dry-1.csv" | tr -d '\r' | grep -q '^t_s,displacement_mm,force_n,phase$' || fail "curve CSV header"
grep -q pore_at_compressive_peak "$tmp/dry-1.json" && fail "metadata has a pore part without the field"

run --set pore.storage_modulus_pa=3e5 --out "$tmp/wet" >"$tmp/wet.txt" 2>"$tmp/wet.err" \
  || fail "run with the field: $(tail -3 "$tmp/wet.err")"
head -n 1 "$tmp/wet.txt" | grep -q ',wall_s,pore_force_at_compressive_peak_n,pore_pressure_at_compressive_peak_kpa$' \
  || fail "header with the field: $(head -n 1 "$tmp/wet.txt")"
row=$(sed -n 2p "$tmp/wet.txt")
[ "$(echo "$row" | awk -F, '{print NF}')" -eq 10 ] || fail "row with the field: $row"
force=$(echo "$row" | cut -d, -f9)
kpa=$(echo "$row" | cut -d, -f10)
# The JSON carries the same values (N and Pa); stdout rounds to 4 decimals.
python3 - "$tmp/wet-1.json" "$force" "$kpa" <<'PY' || fail "stdout and metadata differ: $row"
import json, sys
j = json.load(open(sys.argv[1]))["pore_at_compressive_peak"]
assert abs(j["tool_force_n"] - float(sys.argv[2])) < 1e-4, (j, sys.argv[2])
assert abs(j["mean_excess_pressure_pa"] / 1e3 - float(sys.argv[3])) < 1e-4, (j, sys.argv[3])
assert j["mean_excess_pressure_pa"] > 0, j  # the cone's volume entering an undrained bed
PY
echo ok
