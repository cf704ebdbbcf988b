#!/bin/sh
# `rig --config FILE` takes the control socket and the database from rigd's TOML (read by
# rigd's parser); --socket / --db given as well win; a missing or wrong file is exit 2
# with a message naming it. Usage: rig_config_test.sh RIG_BINARY
set -u
rig="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

out=$("$rig" --config "$tmp/none.toml" status 2>&1); rc=$?
[ "$rc" -eq 2 ] || fail "missing file: exit $rc, want 2 ($out)"
echo "$out" | grep -qF "$tmp/none.toml" || fail "missing file not named: $out"

printf '[indicator]\nmode = "poll"\n' > "$tmp/bad.toml"
out=$("$rig" --config "$tmp/bad.toml" status 2>&1); rc=$?
[ "$rc" -eq 2 ] || fail "wrong value: exit $rc, want 2 ($out)"
echo "$out" | grep -qF "$tmp/bad.toml:2: key 'indicator.mode'" || fail "wrong value not located: $out"

printf '[control]\nsocket = "%s/from-config.sock"\n[storage]\ndatabase = "%s/from-config.db"\n' "$tmp" "$tmp" \
  > "$tmp/rigd.toml"
out=$(RIG_SOCKET="$tmp/env.sock" "$rig" --config "$tmp/rigd.toml" status 2>&1); rc=$?
[ "$rc" -ne 0 ] || fail "status without a daemon succeeded: $out"
echo "$out" | grep -qF "$tmp/from-config.sock" || fail "socket not taken from the config: $out"

out=$("$rig" --config "$tmp/rigd.toml" --socket "$tmp/explicit.sock" status 2>&1)
echo "$out" | grep -qF "$tmp/explicit.sock" || fail "--socket did not win over --config: $out"

out=$(RIG_DB="$tmp/env.db" "$rig" --config "$tmp/rigd.toml" trials 2>&1)
echo "$out" | grep -qF "$tmp/from-config.db" || fail "database not taken from the config: $out"
echo ok
