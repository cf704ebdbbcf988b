#!/usr/bin/env bash
# The shipped udev rule (systemd/60-soilrig.rules) parses and says what it should:
#  - every rule line is comma-separated KEY OP "VALUE" pairs, with keys udev(7) knows,
#    match operators (==, !=) on match keys and assignments (=, +=, :=) on the others;
#  - the four USB-serial vendors (FTDI 0403, Prolific 067b, WCH/CH340 1a86, Silicon Labs
#    CP210x 10c4) each get GROUP="soilrig", MODE="0660" on the tty subsystem, and the
#    group is the one soilrig.sysusers creates;
#  - `udevadm verify` (systemd 253 and later) accepts it where it exists; Debian 12's
#    udevadm (252) has no verify: there the package test runs `udevadm test` on the
#    installed rule (tests/package/package_test.sh).
# usage: udev_rule.sh SYSTEMD_DIR
set -euo pipefail
src=$1
rules="$src/60-soilrig.rules"
fail() { echo "FAIL: $*"; exit 1; }
[ -f "$rules" ] || fail "no $rules"

match='ACTION|DEVPATH|KERNEL|KERNELS|NAME|SYMLINK|SUBSYSTEM|SUBSYSTEMS|DRIVER|DRIVERS|ATTR\{[^}]+\}|ATTRS\{[^}]+\}|SYSCTL\{[^}]+\}|ENV\{[^}]+\}|CONST\{[^}]+\}|TAG|TAGS|TEST(\{[0-7]+\})?|PROGRAM|RESULT'
assign='NAME|SYMLINK|OWNER|GROUP|MODE|SECLABEL\{[^}]+\}|ATTR\{[^}]+\}|SYSCTL\{[^}]+\}|ENV\{[^}]+\}|TAG|RUN(\{[a-z]+\})?|LABEL|GOTO|IMPORT\{[a-z]+\}|OPTIONS'
n=0
while IFS= read -r line || [ -n "$line" ]; do
  n=$((n + 1))
  case "$line" in ''|'#'*) continue ;; esac
  rest=$line
  while [ -n "$rest" ]; do
    if [[ $rest =~ ^[[:space:]]*(($match)(==|!=)|($assign)(=|\+=|:=))\"[^\"]*\"[[:space:]]*(,[[:space:]]*|$)(.*)$ ]]; then
      rest=${BASH_REMATCH[-1]}
    else
      fail "60-soilrig.rules:$n: not a list of KEY OP \"VALUE\" pairs udev knows, at: $rest"
    fi
  done
done < "$rules"

group=$(sed -n 's/^u \([a-z_][a-z0-9_-]*\) .*/\1/p' "$src/soilrig.sysusers")
[ "$group" = soilrig ] || fail "soilrig.sysusers does not create soilrig (found '$group')"
for vid in 0403 067b 1a86 10c4; do
  line=$(grep -E "ATTRS\{idVendor\}==\"$vid\"" "$rules" || true)
  [ -n "$line" ] || fail "no rule for USB vendor $vid"
  for want in 'SUBSYSTEM=="tty"' 'SUBSYSTEMS=="usb"' "GROUP=\"$group\"" 'MODE="0660"'; do
    case "$line" in *"$want"*) ;; *) fail "the rule for vendor $vid lacks $want: $line" ;; esac
  done
done
if command -v udevadm >/dev/null && udevadm verify --help >/dev/null 2>&1; then
  udevadm verify --resolve-names=never "$rules" || fail "udevadm verify refuses $rules"
  echo "udevadm verify: ok"
fi
echo "udev rule ok"
