#!/bin/sh
# `rig specimen add` checks its input against itself and says so in terms of its flags:
# the water content against the masses, the height against the container, the texture
# from the USDA classes (case and spacing ignored, stored in one spelling). A refused
# specimen is a usage error: exit 2, "rig: " and the flag, nothing stored.
# Usage: rig_specimen_input_test.sh RIG_BINARY
set -u
rig="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run() { "$rig" --db "$tmp/lab.db" "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?; }
# refused WANT ARGS...: exit 2, stderr starts "rig: " and contains WANT, nothing on stdout
refused() {
  want="$1"; shift
  run specimen add "$@"
  [ "$rc" -eq 2 ] || fail "specimen add $*: exit $rc, want 2 ($(cat "$tmp/err"))"
  head -n 1 "$tmp/err" | grep -q '^rig: ' || fail "no 'rig: ' prefix: $(cat "$tmp/err")"
  grep -qF -- "$want" "$tmp/err" || fail "specimen add $*: message lacks '$want': $(cat "$tmp/err")"
  [ ! -s "$tmp/out" ] || fail "specimen add $*: wrote to stdout: $(cat "$tmp/out")"
}
ok="--sand 70 --silt 20 --clay 10 --pl 20 --ll 30 --dry-mass 300 --height 40"

refused "--water 500: must be 0-200 %" --texture loam --water 500 --water-mass 1500 $ok
refused "--water (against --water-mass / --dry-mass) 10: disagrees with the masses, 100 x 45 g / 300 g = 15 %" \
        --texture loam --water 10 --water-mass 45 $ok
refused "--texture 'sandy gravel': not a USDA texture class" --texture "sandy gravel" --water 10 --water-mass 30 $ok
refused "--height 45: must be in (0, 44] mm" --texture loam --water 10 --water-mass 30 \
        --sand 70 --silt 20 --clay 10 --pl 20 --ll 30 --dry-mass 300 --height 45
refused "--sand + --silt + --clay 110: sand + silt + clay must be 100 +- 1 %" --texture loam --water 10 \
        --water-mass 30 --sand 80 --silt 20 --clay 10 --pl 20 --ll 30 --dry-mass 300 --height 40
# --from-reference with a typed water mass that contradicts Table 8's dry mass
refused "--water (against --water-mass / --dry-mass) 10: disagrees" --from-reference "sandy loam" --water 10 --water-mass 50
# Refused before the database is touched: nothing stored (no file, or no specimen in it).
if [ -e "$tmp/lab.db" ]; then
  run specimen list --json
  [ "$rc" -eq 0 ] || fail "specimen list: exit $rc: $(cat "$tmp/err")"
  if grep -q '"id"' "$tmp/out"; then fail "a refused specimen was stored: $(cat "$tmp/out")"; fi
fi

# Accepted: Table 8's 43.4 mm in the 40 mm container (within 10 % above the rim), and a
# texture typed in another case with stray spaces, stored as the canonical class.
run specimen add --texture "  Sandy   Loam " --water 10 --water-mass 31.44 --sand 70 --silt 20 --clay 10 \
    --pl 20 --ll 30 --dry-mass 314.37 --height 43.4
[ "$rc" -eq 0 ] || fail "Table 8-like specimen refused: $(cat "$tmp/err")"
run specimen list --json
grep -q '"texture": "sandy loam"' "$tmp/out" || fail "texture not stored as 'sandy loam': $(cat "$tmp/out")"
echo "ok"
