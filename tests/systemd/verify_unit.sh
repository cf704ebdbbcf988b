#!/usr/bin/env bash
# usage: verify_unit.sh SYSTEMD_ANALYZE SYSTEMD_DIR RIGD_BINARY WORK_DIR
set -euo pipefail
sa=$1 src=$2 rigd=$3 work=$4
mkdir -p "$work"
sed "s|/usr/local/bin/rigd|$rigd|" "$src/soilrig-rigd.service" > "$work/soilrig-rigd.service"
out=$("$sa" verify "$work/soilrig-rigd.service" 2>&1) || { echo "$out"; exit 1; }
# verify prints warnings without failing: treat any output about our unit as a failure.
if echo "$out" | grep -q "soilrig-rigd.service"; then echo "$out"; exit 1; fi
grep -q '^Type=notify' "$work/soilrig-rigd.service"
grep -q '^SupplementaryGroups=dialout' "$work/soilrig-rigd.service"
if grep -q '^PrivateDevices=yes' "$work/soilrig-rigd.service"; then echo "PrivateDevices=yes hides the serial ports"; exit 1; fi
score=$("$sa" security --offline=yes "$work/soilrig-rigd.service" 2>/dev/null | sed -n 's/.*Overall exposure level for [^:]*: \([0-9.]*\).*/\1/p')
echo "systemd-analyze security exposure: $score"
awk -v s="$score" 'BEGIN { exit !(s != "" && s <= 2.0) }' || { echo "exposure $score above 2.0"; exit 1; }
echo "unit ok"
