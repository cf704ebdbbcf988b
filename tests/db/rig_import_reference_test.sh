#!/bin/sh
# `rig import-reference --forces FILE...` is all or nothing: every file is checked before
# anything is stored, so a file whose 3rd row is bad leaves the database without any
# reference series (not even the shipped Tables 10 and 11), and the error names the file, the line
# and the column; a row the store refuses in the second file leaves nothing of the first. Usage: rig_import_reference_test.sh RIG_BINARY
set -u
rig="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
header=texture,water_content_pct,penetration_speed_mm_min,extraction_speed_mm_min,compressive_force_N,adhesive_force_N

printf '%s\nloam,10,250,5,40,1\nloam,15,250,5,50,1.2\nloam,20,250,5,3N,1.4\n' "$header" > "$tmp/bad.csv"
out=$("$rig" --db "$tmp/r.db" import-reference --forces "$tmp/bad.csv" 2>&1); rc=$?
[ "$rc" -ne 0 ] || fail "bad 3rd row accepted: $out"
echo "$out" | grep -qF "$tmp/bad.csv line 4, column 'compressive_force_N'" || fail "error not located: $out"
if [ -e "$tmp/r.db" ]; then
  n=$(sqlite3 "$tmp/r.db" 'SELECT count(*) FROM reference_series' 2>&1)
  [ "$n" = "0" ] || fail "a failed import stored $n reference series"
fi

printf '%s\nloam,10,250,5,"12,5",1\n' "$header" > "$tmp/comma.csv"
out=$("$rig" --db "$tmp/r.db" import-reference --forces "$tmp/comma.csv" 2>&1); rc=$?
[ "$rc" -ne 0 ] || fail "decimal comma accepted: $out"
echo "$out" | grep -qF "$tmp/comma.csv line 2, column 'compressive_force_N'" || fail "error not located: $out"

# Both files parse, but the second holds one condition twice with different values (the
# store refuses the second row: reference data is immutable): the whole import is one
# transaction, so nothing of the first file (nor Tables 10 and 11) is stored either.
printf '%s\nclay,10,250,5,40,1\nclay,15,250,5,50,1.2\n' "$header" > "$tmp/first.csv"
printf '%s\nsilt,10,250,5,40,1\nsilt,10,250,5,41,1\n' "$header" > "$tmp/second.csv"
out=$("$rig" --db "$tmp/t.db" import-reference --forces "$tmp/first.csv" --forces "$tmp/second.csv" 2>&1); rc=$?
[ "$rc" -ne 0 ] || fail "a conflicting row in the second file accepted: $out"
echo "$out" | grep -qF "immutable" || fail "error does not say why: $out"
if [ -e "$tmp/t.db" ]; then
  n=$(sqlite3 "$tmp/t.db" 'SELECT count(*) FROM reference_series' 2>&1)
  [ "$n" = "0" ] || fail "a failed import stored $n reference series (first file kept?)"
fi

printf '%s\nloam,10,250,5,40,1\nloam,15,250,5,50,1.2\nloam,20,250,5,60,1.4\n' "$header" > "$tmp/good.csv"
out=$("$rig" --db "$tmp/r.db" import-reference --forces "$tmp/good.csv" 2>&1) || fail "good file refused: $out"
n=$(sqlite3 "$tmp/r.db" 'SELECT count(*) FROM reference_series')
[ "$n" = "27" ] || fail "want 12 (Table 10) + 12 (Table 11) + 3 series, got $n: $out"
n=$(sqlite3 "$tmp/r.db" "SELECT count(*) FROM reference_series WHERE source = 'paper Table 11' AND penetration_speed_mm_min = 50")
[ "$n" = "12" ] || fail "want Table 11's 12 series at 50 mm/min, got $n: $out"
echo "$out" | grep -qF "12 series from paper Table 11" || fail "the output does not name Table 11: $out"
echo ok
