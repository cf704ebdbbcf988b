#!/usr/bin/env bash
# The shipped units pass `systemd-analyze verify` (ExecStart= pointing at the binaries
# built here, since verify checks that they exist) with no message about them, and keep a
# low exposure in `systemd-analyze security --offline`:
#  - soilrig-rigd.service: Type=notify, SupplementaryGroups=dialout, no PrivateDevices=yes;
#    AF_INET and AF_INET6 allowed and no PrivateNetwork=yes (the browser view's TCP
#    listener), IP traffic on loopback only (IPAddressAllow=localhost);
#  - soilrig-backup.timer with soilrig-backup.service (verify loads the service the timer
#    starts from the same folder): a oneshot as soilrig, its folder and count from
#    /etc/soilrig/backup.env (optional) with the defaults backup.env documents, daily and
#    Persistent=true, the default folder made by the tmpfiles file.
# usage: verify_unit.sh SYSTEMD_ANALYZE SYSTEMD_DIR RIGD_BINARY RIG_BINARY WORK_DIR
set -euo pipefail
sa=$1 src=$2 rigd=$3 rig=$4 work=$5
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

# verify prints warnings without failing: any output about our units is a failure.
verify() {
  local out
  out=$("$sa" verify "$@" 2>&1) || { echo "$out"; exit 1; }
  if echo "$out" | grep -q "soilrig-"; then echo "$out"; exit 1; fi
}
# exposure UNIT: systemd-analyze security's overall figure, at most 2.0.
exposure() {
  local score
  score=$("$sa" security --offline=yes "$1" 2>/dev/null | sed -n 's/.*Overall exposure level for [^:]*: \([0-9.]*\).*/\1/p')
  echo "systemd-analyze security exposure of $(basename "$1"): $score"
  awk -v s="$score" 'BEGIN { exit !(s != "" && s <= 2.0) }' || fail "exposure $score above 2.0"
}

rigd_unit="$work/soilrig-rigd.service"
sed "s|/usr/local/bin/rigd|$rigd|" "$src/soilrig-rigd.service" > "$rigd_unit"
verify "$rigd_unit"
grep -q '^Type=notify' "$rigd_unit" || fail "no Type=notify in soilrig-rigd.service"
grep -q '^SupplementaryGroups=dialout' "$rigd_unit" || fail "no SupplementaryGroups=dialout in soilrig-rigd.service"
if grep -q '^PrivateDevices=yes' "$rigd_unit"; then fail "PrivateDevices=yes hides the serial ports"; fi
# The browser view's TCP listener ([web] listen) must be possible under the unit.
grep -Eq '^RestrictAddressFamilies=.*\bAF_INET\b' "$rigd_unit" && grep -Eq '^RestrictAddressFamilies=.*\bAF_INET6\b' "$rigd_unit" ||
  fail "soilrig-rigd.service's RestrictAddressFamilies= lacks AF_INET or AF_INET6: the web view cannot listen on TCP"
if grep -q '^PrivateNetwork=yes' "$rigd_unit"; then fail "PrivateNetwork=yes: the web view's TCP listener is unreachable"; fi
grep -qx 'IPAddressAllow=localhost' "$rigd_unit" || fail "no IPAddressAllow=localhost in soilrig-rigd.service (the default listen is loopback)"
exposure "$rigd_unit"

backup_unit="$work/soilrig-backup.service"
sed "s|/usr/local/bin/rig |$rig |" "$src/soilrig-backup.service" > "$backup_unit"
cp "$src/soilrig-backup.timer" "$work/soilrig-backup.timer"
verify "$work/soilrig-backup.timer" "$backup_unit"
for line in 'Type=oneshot' 'User=soilrig' 'EnvironmentFile=-/etc/soilrig/backup.env'; do
  grep -qx "$line" "$backup_unit" || fail "no $line in soilrig-backup.service"
done
grep -q '^ExecStart=.* backup --dir ${SOILRIG_BACKUP_DIR} --keep ${SOILRIG_BACKUP_KEEP}$' "$backup_unit" ||
  fail "soilrig-backup.service's ExecStart= does not take its folder and count from the environment"
# The unit's defaults are the ones backup.env documents, and the default folder is made.
for var in SOILRIG_BACKUP_DIR SOILRIG_BACKUP_KEEP; do
  unit_value=$(sed -n "s/^Environment=$var=//p" "$backup_unit")
  env_value=$(sed -n "s/^$var=//p" "$src/backup.env")
  [ -n "$unit_value" ] && [ "$unit_value" = "$env_value" ] ||
    fail "$var: the unit's default '$unit_value' is not backup.env's '$env_value'"
done
default_dir=$(sed -n 's/^Environment=SOILRIG_BACKUP_DIR=//p' "$backup_unit")
grep -q "^d $default_dir " "$src/soilrig.tmpfiles" || fail "soilrig.tmpfiles does not create $default_dir"
for line in 'OnCalendar=daily' 'Persistent=true' 'WantedBy=timers.target'; do
  grep -qx "$line" "$work/soilrig-backup.timer" || fail "no $line in soilrig-backup.timer"
done
exposure "$backup_unit"
echo "units ok"
