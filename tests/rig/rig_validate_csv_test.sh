#!/bin/sh
# `rig validate --csv -`: the per-condition CSV alone on stdout, the report on stderr; the
# same CSV as --csv FILE. On a quick calibration (1 seed, 1 evaluation per condition,
# loam, the first 1 mm of the extraction at x100: plumbing, not physics).
# Usage: rig_validate_csv_test.sh RIG_BINARY
set -u
rig="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
db="$tmp/v.db"

"$rig" --db "$db" import-reference >/dev/null 2>&1 || fail "import-reference"
"$rig" --db "$db" calibrate --seeds 1 --texture loam --max-evals 1 --extraction-speedup 100 \
  --allow-unvalidated-speedup --extraction-window-mm 1 --threads 1 --name quick >"$tmp/cal.log" 2>&1 \
  || fail "calibrate: $(tail -5 "$tmp/cal.log")"

# --speed 500: the calibration's own series (in-sample), so the twin runs no beds for
# Table 11's 50 mm/min series (held out by default): this test is about where the CSV goes.
"$rig" --db "$db" validate --speed 500 --seeds 1 --csv "$tmp/file.csv" >"$tmp/report.txt" 2>&1 || fail "validate --csv FILE"
"$rig" --db "$db" validate --speed 500 --seeds 1 --csv - >"$tmp/stdout.csv" 2>"$tmp/stderr.txt" || fail "validate --csv -"
head -n 1 "$tmp/stdout.csv" | grep -q '^texture,water_content_pct,' || fail "stdout is not the CSV: $(head -n 3 "$tmp/stdout.csv")"
cmp -s "$tmp/stdout.csv" "$tmp/file.csv" || fail "--csv - and --csv FILE differ"
grep -q "^validate 'quick'" "$tmp/stderr.txt" || fail "the report is not on stderr: $(head -n 3 "$tmp/stderr.txt")"
[ ! -e ./- ] || fail "wrote a file named '-'"
echo ok
