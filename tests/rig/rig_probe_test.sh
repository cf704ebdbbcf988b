#!/bin/sh
# rig probe against the real rig-emulate on pseudo-terminals: the table names the
# indicator (at the emulator's --baud and --format, --line-check), the stand and a silent
# pty ("nothing answered"); the printed [indicator] and [stand] sections parse and name the
# right port, baud and format; --json agrees; --write keeps the reference file's other
# sections and every comment, makes the backup, and loads in rigd; --write is refused
# (file unchanged) when the stand was not identified.
# usage: rig_probe_test.sh RIG RIG_EMULATE RIGD REFERENCE_TOML
set -eu
rig=$1 emulate=$2 rigd=$3 reference=$4
tmp=$(mktemp -d)
emu_pid= pty_pid=
cleanup() {
  [ -n "$emu_pid" ] && kill "$emu_pid" 2>/dev/null || true
  [ -n "$pty_pid" ] && kill "$pty_pid" 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
export RIG_SYSTEM_CONFIG= RIG_HOME="$tmp/home"

"$emulate" --indicator-link "$tmp/ind" --stand-link "$tmp/stand" --control "$tmp/emu.sock" \
  --baud 19200 --format cas10 --line-check --duration 60 --log-level debug > "$tmp/emu.out" 2> "$tmp/emu.log" &
emu_pid=$!
# A pty with nothing behind it: its master held open by a sleeping python, never read.
python3 -c 'import os, pty, sys, time
m, s = pty.openpty()
print(os.ttyname(s), flush=True)
time.sleep(60)' > "$tmp/pty" &
pty_pid=$!
for _ in $(seq 50); do
  grep -q '^READY' "$tmp/emu.out" 2>/dev/null && [ -s "$tmp/pty" ] && break
  sleep 0.1
done
grep -q '^READY' "$tmp/emu.out" || fail "rig-emulate not ready: $(cat "$tmp/emu.log")"
silent=$(cat "$tmp/pty")

"$rig" probe "$tmp/ind" "$tmp/stand" "$silent" > "$tmp/out" || fail "rig probe exited $?"
cat "$tmp/out"
head -n 1 "$tmp/out" | grep -Eq '^PORT +ANSWER +SETTINGS +TIME$' || fail "header"
grep -Eq "^$tmp/ind +indicator +19200 8N1 cas10 stream, reads " "$tmp/out" || fail "indicator row"
grep -Eq "^$tmp/stand +stand +9600 8N1 esm303 status=SC travel=0.00 mm " "$tmp/out" || fail "stand row"
grep -Eq "^$silent +nothing answered +tried 9600 19200 38400 57600 115200 4800 2400 1200 8N1 +[0-9]+ ms$" "$tmp/out" ||
  fail "silent pty row"
sed -n '/^\[indicator\]/,$p' "$tmp/out" > "$tmp/sections.toml"
python3 - "$tmp/sections.toml" "$tmp/ind" "$tmp/stand" <<'PY' || exit 1
import sys, tomllib
t = tomllib.load(open(sys.argv[1], 'rb'))
want_i = {'port': sys.argv[2], 'baud': 19200, 'framing': '8N1', 'format': 'cas10', 'mode': 'stream', 'device_id': 0}
want_s = {'port': sys.argv[3], 'baud': 9600, 'framing': '8N1', 'protocol': 'esm303'}
if t.get('indicator') != want_i: sys.exit(f"FAIL: [indicator] {t.get('indicator')}")
if t.get('stand') != want_s: sys.exit(f"FAIL: [stand] {t.get('stand')}")
PY

"$rig" probe --json "$tmp/ind" "$tmp/stand" "$silent" > "$tmp/json" || fail "rig probe --json exited $?"
python3 - "$tmp/json" <<'PY' || exit 1
import json, sys, tomllib
j = json.load(open(sys.argv[1]))
answers = [p['answer'] for p in j['ports']]
if answers != ['indicator', 'stand', 'nothing answered']: sys.exit(f"FAIL: answers {answers}")
if j['ports'][0]['indicator']['format'] != 'cas10' or j['ports'][0]['indicator']['baud'] != 19200:
    sys.exit(f"FAIL: {j['ports'][0]}")
if len(j['ports'][2]['tried']) != 8: sys.exit("FAIL: the silent port's tries")
if tomllib.loads(j['toml'])['stand']['protocol'] != 'esm303': sys.exit("FAIL: toml")
for p in j['ports']:
    print(f"{p['answer']:17s} {p['took_ms']:5d} ms")
PY

# --write into a copy of the annotated reference configuration.
cp "$reference" "$tmp/rigd.toml"
"$rig" probe --write "$tmp/rigd.toml" "$tmp/ind" "$tmp/stand" > /dev/null || fail "--write exited $?"
set -- "$tmp"/rigd.toml.bak-*
[ -f "$1" ] || fail "no backup"
cmp -s "$1" "$reference" || fail "the backup is not the old file"
echo "$1" | grep -Eq 'rigd\.toml\.bak-[0-9]{8}T[0-9]{6}Z$' || fail "backup name $1"
python3 - "$reference" "$tmp/rigd.toml" "$tmp/ind" "$tmp/stand" <<'PY' || exit 1
import sys, tomllib
old_text, new_text = open(sys.argv[1]).read(), open(sys.argv[2]).read()
old, new = tomllib.loads(old_text), tomllib.loads(new_text)
for k in old:
    if k not in ('indicator', 'stand') and old[k] != new[k]: sys.exit(f"FAIL: [{k}] changed")
if set(old) != set(new): sys.exit("FAIL: sections added or lost")
i, s = new['indicator'], new['stand']
if (i['port'], i['baud'], i['format'], s['port']) != (sys.argv[3], 19200, 'cas10', sys.argv[4]): sys.exit(f"FAIL: {i} {s}")
if i['read_hold_ms'] != old['indicator']['read_hold_ms']: sys.exit("FAIL: a key rig probe does not set changed")
comments = lambda t: [l[l.index('#'):] for l in t.splitlines() if '#' in l]
if comments(old_text) != comments(new_text): sys.exit("FAIL: comments changed")
if len(old_text.splitlines()) != len(new_text.splitlines()): sys.exit("FAIL: lines added or lost")
PY
"$rigd" --config "$tmp/rigd.toml" --check-config > /dev/null 2>&1 || fail "rigd does not load the written file"

# Refused when a section could not be identified (the silent pty instead of the stand).
cp "$tmp/rigd.toml" "$tmp/before.toml"
if "$rig" probe --write "$tmp/rigd.toml" "$tmp/ind" "$silent" > /dev/null 2> "$tmp/err"; then fail "--write accepted"; fi
grep -q 'refused: no stand was identified' "$tmp/err" || fail "refusal message: $(cat "$tmp/err")"
cmp -s "$tmp/rigd.toml" "$tmp/before.toml" || fail "a refused --write changed the file"

# The stand heard queries only: 'p', 'x', and the indicator's read command (ignored).
python3 - "$tmp/emu.log" <<'PY' || exit 1
import re, sys
got = ''.join(m.group(1).encode().decode('unicode_escape') for m in re.finditer(r'stand: received "((?:[^"\\]|\\.)*)"', open(sys.argv[1]).read()))
if not got or set(got) & set('udsoeghzi'): sys.exit(f"FAIL: the stand received {got!r}")
PY
status=$(python3 -c 'import socket,sys; s=socket.socket(socket.AF_UNIX); s.connect(sys.argv[1]); s.sendall(b"status\n"); print(s.makefile().readline())' "$tmp/emu.sock")
echo "$status" | python3 -c 'import json,sys; j=json.load(sys.stdin); sys.exit(0 if j["direction"]=="stopped" and j["absolute_travel_mm"]==0 and j["speed_mm_min"]==100 else 1)' ||
  fail "the stand moved or changed: $status"
echo "rig probe: table, sections, --json, --write and its refusal"
