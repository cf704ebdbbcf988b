#!/bin/sh
# rig's command-line conventions (README "Running a trial"): `rig --version` prints the
# project version (and the git commit when built from a checkout); exit 0 ok, 1 the
# command failed, 2 a usage or configuration error, CLI11's parse errors included; every
# error message starts "rig: "; `rig --help` lists the exit codes and the environment.
# Usage: rig_cli_test.sh RIG_BINARY PROJECT_VERSION
set -u
rig="$1" version="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# run ARGS...: exit status in $rc, stdout in $tmp/out, stderr in $tmp/err
run() { RIG_HOME="$tmp/home" "$rig" "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?; }
# expect_error RC WHAT: exit status RC, a message starting "rig: " and nothing on stdout
expect_error() {
  [ "$rc" -eq "$1" ] || fail "$2: exit $rc, want $1 (stderr: $(cat "$tmp/err"))"
  head -n 1 "$tmp/err" | grep -q '^rig: ' || fail "$2: message without 'rig: ': $(cat "$tmp/err")"
  [ ! -s "$tmp/out" ] || fail "$2: wrote to stdout: $(cat "$tmp/out")"
}

run --version
[ "$rc" -eq 0 ] || fail "--version: exit $rc"
grep -Eqx "rig $version( \(git [^ ]+\))?" "$tmp/out" || fail "--version printed: $(cat "$tmp/out")"

run --help
[ "$rc" -eq 0 ] || fail "--help: exit $rc"
for word in "Exit status: 0" "1 the command failed" "2 usage or configuration error" \
            RIG_HOME RIG_DB RIG_SOCKET USER; do
  grep -qF "$word" "$tmp/out" || fail "--help does not mention '$word'"
done

run --no-such-flag trials
expect_error 2 "unknown flag"
grep -qF -- "--no-such-flag" "$tmp/err" || fail "unknown flag not named: $(cat "$tmp/err")"
run
expect_error 2 "no command"
run no-such-command
expect_error 2 "unknown command"
run trials --json --db "$tmp/a.db" --bogus
expect_error 2 "unknown flag of a command"

run --config "$tmp/none.toml" status
expect_error 2 "missing config"
printf '[indicator]\nmode = "poll"\n' > "$tmp/bad.toml"
run --config "$tmp/bad.toml" trials
expect_error 2 "wrong config value"

run --db "$tmp/a.db" show 424242
expect_error 1 "unknown trial"
run --socket "$tmp/none.sock" status
expect_error 1 "no daemon"
echo ok
