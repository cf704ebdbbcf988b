#!/bin/sh
# An installed rig (README "Running a trial"): with no RIG_HOME, --config, --db or
# --socket, rig takes the database and socket from the system config (RIG_SYSTEM_CONFIG
# here, /etc/soilrig/rigd.toml installed); RIG_HOME, a flag or RIG_DB/RIG_SOCKET win; a
# broken system config is a configuration error (exit 2) naming the file.
# Usage: rig_system_config_test.sh RIG_BINARY
set -u
rig="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
printf '[storage]\ndatabase = "%s/sys.db"\n[control]\nsocket = "%s/sys.sock"\n' "$tmp" "$tmp" > "$tmp/rigd.toml"
# run ARGS...: rig without RIG_HOME on the test's system config; exit status in $rc, stderr in $tmp/err
run() { env -u RIG_HOME -u RIG_DB -u RIG_SOCKET RIG_SYSTEM_CONFIG="$tmp/rigd.toml" "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?; }

run "$rig" status
[ "$rc" -eq 1 ] || fail "status: exit $rc, want 1: $(cat "$tmp/err")"
grep -qF "$tmp/sys.sock" "$tmp/err" || fail "status did not use the system config's socket: $(cat "$tmp/err")"
run "$rig" trials
grep -qF "$tmp/sys.db" "$tmp/err" || fail "trials did not use the system config's database: $(cat "$tmp/err")"

run env RIG_HOME="$tmp/home" "$rig" status
grep -qF "$tmp/home/rigd.sock" "$tmp/err" || fail "RIG_HOME did not win over the system config: $(cat "$tmp/err")"
run "$rig" --socket "$tmp/flag.sock" status
grep -qF "$tmp/flag.sock" "$tmp/err" || fail "--socket did not win: $(cat "$tmp/err")"
run env RIG_SOCKET="$tmp/env.sock" "$rig" status
grep -qF "$tmp/env.sock" "$tmp/err" || fail "RIG_SOCKET did not win: $(cat "$tmp/err")"
run env RIG_SYSTEM_CONFIG= "$rig" status
grep -qF "var/rigd.sock" "$tmp/err" || fail "an empty RIG_SYSTEM_CONFIG still read a config: $(cat "$tmp/err")"

printf '[control]\nsocket = \n' > "$tmp/rigd.toml"
run "$rig" status
[ "$rc" -eq 2 ] || fail "broken system config: exit $rc, want 2: $(cat "$tmp/err")"
grep -qF "rig: configuration error: $tmp/rigd.toml" "$tmp/err" || fail "broken system config not named: $(cat "$tmp/err")"
run "$rig" --help
[ "$rc" -eq 0 ] || fail "--help failed on a broken system config"
grep -qF RIG_SYSTEM_CONFIG "$tmp/out" || fail "--help does not mention RIG_SYSTEM_CONFIG"
echo ok
