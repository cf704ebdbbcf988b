#!/usr/bin/env bash
# The unit against what the build installs and what rigd does:
#  - every Documentation= file:///usr/local/... is installed by `cmake --install`
#    (component systemd) at that place under the prefix;
#  - rigd exits 2 on a configuration error and on an unknown option, the status the unit
#    names in RestartPreventExitStatus= (so it is not restarted every RestartSec);
#  - a crashed rigd is restarted within 1 s (RestartSec), the stand being left moving.
# usage: unit_contract.sh CMAKE BUILD_DIR SYSTEMD_DIR RIGD_BINARY WORK_DIR
set -euo pipefail
cmake=$1 build=$2 src=$3 rigd=$4 work=$5
unit="$src/soilrig-rigd.service"
rm -rf "$work" && mkdir -p "$work"
"$cmake" --install "$build" --component systemd --prefix "$work/prefix" >/dev/null

docs=$(sed -n 's/^Documentation=//p' "$unit" | tr ' ' '\n' | grep -v '^$')
[ -n "$docs" ] || { echo "no Documentation= in $unit"; exit 1; }
for uri in $docs; do
  case "$uri" in
    file:///usr/local/*) f="$work/prefix/${uri#file:///usr/local/}"
                         [ -f "$f" ] || { echo "$uri is not installed (no $f)"; exit 1; } ;;
    *) echo "$uri: not a file the install rules ship"; exit 1 ;;
  esac
done

grep -qx 'RestartPreventExitStatus=2' "$unit" || { echo "no RestartPreventExitStatus=2 in $unit"; exit 1; }
# A killed rigd leaves the stand moving until the restarted one stops it: restarted within 1 s.
grep -qx 'Restart=on-failure' "$unit" || { echo "no Restart=on-failure in $unit"; exit 1; }
restart_ms=$(sed -n 's/^RestartSec=\([0-9]*\)ms$/\1/p; s/^RestartSec=\([0-9]*\)s$/\1000/p' "$unit")
[ -n "$restart_ms" ] && [ "$restart_ms" -le 1000 ] || { echo "RestartSec in $unit is not within 1 s"; exit 1; }
rc=0; "$rigd" --config "$work/missing.toml" --check-config >/dev/null 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { echo "rigd with a missing config exited $rc, want 2"; exit 1; }
rc=0; "$rigd" --no-such-option >/dev/null 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { echo "rigd with an unknown option exited $rc, want 2"; exit 1; }
echo "unit contract ok"
