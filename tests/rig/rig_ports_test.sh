#!/bin/sh
# rig ports on this machine, whatever ports it has (a CI container often only ttyS*, or
# none): a header of seven columns and one row of seven a port, "-" where a port has no
# value (no empty cells, so the columns line up), every BY-ID a /dev/serial/by-id/ link to
# the row's port; --json an array with the same paths, by_id where the table has one.
# usage: rig_ports_test.sh RIG
set -eu
rig=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
RIG_SYSTEM_CONFIG= "$rig" ports > "$tmp/table" || fail "rig ports exited $?"
RIG_SYSTEM_CONFIG= "$rig" ports --json > "$tmp/json" || fail "rig ports --json exited $?"
if grep -q '^no serial ports found' "$tmp/table"; then
  python3 -c 'import json,sys; a=json.load(open(sys.argv[1])); sys.exit(0 if a == [] else 1)' "$tmp/json" ||
    fail "no ports in the table, some in --json: $(cat "$tmp/json")"
  echo "rig ports: no ports here"; exit 0
fi
head -n 1 "$tmp/table" | grep -Eq '^PATH +TRANSPORT +VID:PID +SERIAL +MANUFACTURER +PRODUCT +BY-ID$' ||
  fail "header: $(head -n 1 "$tmp/table")"
python3 - "$tmp/table" "$tmp/json" <<'PY' || exit 1
import json, os, re, sys
lines = open(sys.argv[1]).read().splitlines()
ports = json.load(open(sys.argv[2]))
header = lines[0]
starts = [m.start() for m in re.finditer(r'\S+', header)]
rows = lines[1:]
if len(rows) != len(ports):
    sys.exit(f"FAIL: {len(rows)} rows, {len(ports)} ports in --json")
for row, port in zip(rows, ports):
    cells = [row[a:b].strip() for a, b in zip(starts, starts[1:] + [None])]
    if any(c == '' for c in cells):
        sys.exit(f"FAIL: an empty cell or a misaligned column: {row!r}")
    if cells[0] != port['path']:
        sys.exit(f"FAIL: row {cells[0]} against --json {port['path']}")
    by_id = cells[6]
    if by_id != port.get('by_id', '-'):
        sys.exit(f"FAIL: BY-ID {by_id} against --json {port.get('by_id')}")
    if by_id != '-' and (not by_id.startswith('/dev/serial/by-id/') or os.path.realpath(by_id) != os.path.realpath(port['path'])):
        sys.exit(f"FAIL: {by_id} is not a by-id link to {port['path']}")
    if ('usb_vid' in port) != (cells[2] != '-'):
        sys.exit(f"FAIL: VID:PID {cells[2]} against --json {port}")
print(f"rig ports: {len(rows)} ports, columns aligned")
PY
