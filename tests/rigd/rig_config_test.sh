#!/bin/sh
# `rig --config FILE` takes the control socket and the database from rigd's TOML (read by
# rigd's parser); --socket / --db given as well win; a missing or wrong file is exit 2
# with a message naming it. Its [campaign] section gives `rig calibrate` and `rig campaign`
# their executor defaults, which the flags override. Usage: rig_config_test.sh RIG_BINARY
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

# [campaign]: executor, campaign_root and rig_binary from the file (the Slurm executor opens
# its folder before the calibration looks for data, so an empty database is enough).
printf '[campaign]\nexecutor = "slurm"\ncampaign_root = "%s/camp"\nrig_binary = "/opt/soilrig/bin/rig"\n' "$tmp" \
  > "$tmp/camp.toml"
"$rig" --config "$tmp/camp.toml" --db "$tmp/e.db" calibrate --campaign cfg >/dev/null 2>&1
[ -f "$tmp/camp/cfg/manifest.json" ] || fail "[campaign] executor and campaign_root not taken from the config"
grep -qF "'/opt/soilrig/bin/rig' sim task" "$tmp/camp/cfg/job.sh" || fail "[campaign] rig_binary not taken: $(cat "$tmp/camp/cfg/job.sh")"
"$rig" --config "$tmp/camp.toml" campaign list | grep -q '^cfg ' || fail "rig campaign list did not use [campaign] campaign_root"
"$rig" --config "$tmp/camp.toml" --db "$tmp/e.db" calibrate --campaign flag --campaign-root "$tmp/flag" >/dev/null 2>&1
[ -f "$tmp/flag/flag/manifest.json" ] && [ ! -d "$tmp/camp/flag" ] || fail "--campaign-root did not win over [campaign]"
"$rig" --config "$tmp/camp.toml" --db "$tmp/e.db" calibrate --campaign loc --executor local >/dev/null 2>&1
[ ! -d "$tmp/camp/loc" ] || fail "--executor local did not win over [campaign]"

printf '[campaign]\nexecutor = "slurm"\nqueue = "short"\n' > "$tmp/badcamp.toml"
out=$("$rig" --config "$tmp/badcamp.toml" --db "$tmp/e.db" calibrate 2>&1); rc=$?
[ "$rc" -eq 2 ] || fail "bad [campaign] key: exit $rc, want 2 ($out)"
echo "$out" | grep -qF "$tmp/badcamp.toml:3: key 'campaign.queue': unknown key" || fail "bad [campaign] key not named: $out"
echo ok
