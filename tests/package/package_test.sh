#!/usr/bin/env bash
# The Debian package installed, upgraded, removed and purged on this machine, as root:
#  1. package.sh builds soilrig_<version>_amd64.deb from the build folder; a second one,
#     version <version>+pkgtest1 with a changed rigd.toml, by cpack -D; lintian (when
#     installed) reports no error;
#  2. apt-get installs the first: rigd and rig answer --version from /usr/bin, the installed
#     units pass `systemd-analyze verify` and name files that exist, the soilrig user and
#     group exist (in dialout), /var/lib/soilrig and its folders are made (tmpfiles), the
#     configs are conffiles, nothing is enabled, rigd accepts the shipped config, rig finds
#     it (its socket /run/soilrig/rigd.sock), udevadm test reads the udev rule without a
#     complaint;
#  3. with /etc/soilrig/rigd.toml edited and a database made by the installed rig as
#     soilrig, dpkg upgrades to the second without a prompt (--force-confold): the edited
#     file stays (the new one beside it as rigd.toml.dpkg-dist), the database is unchanged;
#  4. dpkg -r leaves the conffiles, the data folder and the database; dpkg --purge removes
#     the conffiles and still keeps the database; reinstalled and purged with
#     SOILRIG_PURGE_DATA=yes, the data folder goes.
# Then the machine is as before: package purged, /etc/soilrig and /var/lib/soilrig gone,
# the soilrig user and group deleted unless they were there before.
# Not root, dpkg missing, or SoilRig already installed or its folders present (a lab
# machine, not a test one): skipped, or failed under RIG_REQUIRE_ALL=1 (CI).
# usage: package_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
start=$(date +%s%N)
fail() { echo "FAIL: $*"; exit 1; }
skip() {
  echo "SKIP: $*"
  if [ "${RIG_REQUIRE_ALL:-0}" = 1 ]; then echo "FAIL: RIG_REQUIRE_ALL=1, so this skip fails"; exit 1; fi
  exit 77
}
step() { awk -v s="$start" -v n="$(date +%s%N)" -v what="$1" 'BEGIN { printf "== package test: %s (%.1f s)\n", what, (n - s) / 1e9 }'; }

[ "$(id -u)" -eq 0 ] || skip "needs root: installs the package on this machine"
for c in dpkg dpkg-deb apt-get cpack systemd-analyze systemd-sysusers systemd-tmpfiles sqlite3 runuser; do
  command -v "$c" >/dev/null || skip "no $c"
done
if dpkg-query -W -f='${Status}' soilrig 2>/dev/null | grep -qv 'not-installed'; then
  skip "the soilrig package is installed here ($(dpkg-query -W -f='${Status} ${Version}' soilrig))"
fi
for d in /etc/soilrig /var/lib/soilrig /usr/lib/systemd/system/soilrig-rigd.service /usr/local/lib/systemd/system/soilrig-rigd.service; do
  [ ! -e "$d" ] || skip "$d exists: SoilRig is installed on this machine"
done

had_user=no had_group=no
getent passwd soilrig >/dev/null && had_user=yes
getent group soilrig >/dev/null && had_group=yes
work=$(mktemp -d /tmp/rig-package-test.XXXXXX)
cleanup() {
  dpkg --purge soilrig >/dev/null 2>&1 || true
  rm -rf /etc/soilrig /var/lib/soilrig /run/soilrig
  [ "$had_user" = yes ] || ! getent passwd soilrig >/dev/null || userdel soilrig || true
  [ "$had_group" = yes ] || ! getent group soilrig >/dev/null || groupdel soilrig || true
  rm -rf "$work"
}
trap cleanup EXIT
export DEBIAN_FRONTEND=noninteractive

step "build the package (tools/scripts/package.sh)"
deb1=$(RIG_BUILD_DIR="$build" RIG_PACKAGE_DIR="$work/v1" "$src/tools/scripts/package.sh" 2>"$work/package.log") ||
  { cat "$work/package.log"; fail "package.sh failed"; }
[ -f "$deb1" ] || fail "package.sh printed '$deb1', not a file"
version1=$(dpkg-deb -f "$deb1" Version)
case "$(basename "$deb1")" in "soilrig_${version1}_amd64.deb") ;; *) fail "the package is named $(basename "$deb1")";; esac
upstream1=${version1%-*} release=${version1##*-}
version2="$upstream1+pkgtest1-$release"
step "a second package, $version2, with a changed rigd.toml (cpack -D)"
mkdir -p "$work/conf"
cp "$src/systemd/backup.env" "$work/conf/"
{ cat "$src/systemd/rigd.toml"; echo "# shipped by $version2"; } > "$work/conf/rigd.toml"
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/v2" -D "CPACK_PACKAGE_VERSION=$upstream1+pkgtest1" \
      -D "CPACK_SOILRIG_CONFIG_DIR=$work/conf" >"$work/cpack2.log" 2>&1 || { cat "$work/cpack2.log"; fail "cpack of $version2"; }
deb2="$work/v2/soilrig_${version2}_amd64.deb"
[ -f "$deb2" ] || { cat "$work/cpack2.log"; fail "no $deb2"; }
rm -rf "$work/v2/_CPack_Packages"
dpkg --compare-versions "$version2" gt "$version1" || fail "$version2 is not newer than $version1"

if command -v lintian >/dev/null; then
  step "lintian"
  lintian "$deb1" > "$work/lintian.txt" 2>&1 || true
  cat "$work/lintian.txt"
  if grep -q '^E: ' "$work/lintian.txt"; then fail "lintian reports errors"; fi
elif [ "${RIG_REQUIRE_ALL:-0}" = 1 ]; then
  fail "lintian is not installed (tools/scripts/install-deps.sh installs it)"
else
  echo "(lintian not installed: not run; apt-get install lintian)"
fi

step "install $version1 (apt-get)"
apt-get install -y -q --no-install-recommends "$deb1" > "$work/install.log" 2>&1 ||
  { cat "$work/install.log"; fail "apt-get install $deb1"; }
[ "$(dpkg-query -W -f='${Status} ${Version}' soilrig)" = "install ok installed $version1" ] ||
  fail "dpkg says: $(dpkg-query -W -f='${Status} ${Version}' soilrig)"
[ "$(command -v rigd)" = /usr/bin/rigd ] && [ "$(command -v rig)" = /usr/bin/rig ] && [ -x /usr/bin/rig-emulate ] ||
  fail "rigd, rig, rig-emulate are not /usr/bin's: $(command -v rigd) $(command -v rig)"
rigd --version | grep -q "^rigd $upstream1 " || fail "rigd --version: $(rigd --version 2>&1)"
rig --version | grep -q "^rig $upstream1 " || fail "rig --version: $(rig --version 2>&1)"
for u in soilrig-rigd.service soilrig-backup.service soilrig-backup.timer; do
  f=/usr/lib/systemd/system/$u
  [ -f "$f" ] || fail "no $f"
  out=$(systemd-analyze verify "$f" 2>&1) || fail "systemd-analyze verify $f: $out"
  if echo "$out" | grep -q "soilrig-"; then fail "systemd-analyze verify $f: $out"; fi
  for p in $(sed -n 's|^Documentation=file://||p; s|^ExecStart=\(/[^ ]*\).*|\1|p' "$f"); do
    [ -e "$p" ] || fail "$u names $p, which the package does not install"
  done
  [ ! -e "/etc/systemd/system/multi-user.target.wants/$u" ] && [ ! -e "/etc/systemd/system/timers.target.wants/$u" ] ||
    fail "$u was enabled by the package"
done
grep -qx 'ExecStart=/usr/bin/rigd --config /etc/soilrig/rigd.toml' /usr/lib/systemd/system/soilrig-rigd.service ||
  fail "the installed unit does not run /usr/bin/rigd --config /etc/soilrig/rigd.toml"
[ "$(getent passwd soilrig | cut -d: -f6)" = /var/lib/soilrig ] || fail "no soilrig user with home /var/lib/soilrig: $(getent passwd soilrig)"
getent group soilrig >/dev/null || fail "no soilrig group"
id -nG soilrig | tr ' ' '\n' | grep -qx dialout || fail "soilrig is not in dialout: $(id -nG soilrig)"
for d in /var/lib/soilrig /var/lib/soilrig/recovery /var/lib/soilrig/backups /var/lib/soilrig/exports; do
  [ -d "$d" ] || fail "no $d (tmpfiles)"
  [ "$(stat -c %U:%G "$d")" = soilrig:soilrig ] || fail "$d is $(stat -c %U:%G "$d")"
done
[ "$(stat -c %a /var/lib/soilrig)" = 750 ] || fail "/var/lib/soilrig is $(stat -c %a /var/lib/soilrig), want 750"
for f in /etc/soilrig/rigd.toml /etc/soilrig/backup.env; do
  dpkg-query -W -f='${Conffiles}\n' soilrig | grep -q "^ $f " || fail "$f is not a conffile"
done
[ -f /usr/share/soilrig/web/index.html ] && [ -f /usr/share/soilrig/web/uPlot.iife.min.js ] || fail "no web view in /usr/share/soilrig/web"
[ -f /usr/share/man/man1/rig.1.gz ] && [ -f /usr/share/bash-completion/completions/rig ] || fail "no man page or completion"
runuser -u soilrig -- rigd --config /etc/soilrig/rigd.toml --check-config >"$work/check.out" 2>&1 ||
  fail "rigd --check-config of the shipped config, as soilrig: $(cat "$work/check.out")"
# rig with no options reads the installed config: its socket, where rigd is not running.
rc=0; env -u RIG_HOME -u RIG_DB -u RIG_SOCKET -u RIG_SYSTEM_CONFIG rig status >"$work/status.out" 2>&1 || rc=$?
[ "$rc" -ne 0 ] && grep -q /run/soilrig/rigd.sock "$work/status.out" ||
  fail "rig status did not go to the installed config's socket (exit $rc): $(cat "$work/status.out")"
if command -v udevadm >/dev/null; then
  dev=$(ls -d /sys/class/tty/* | head -n 1)
  udevadm test --action=add "$dev" > "$work/udev.log" 2>&1 || true
  grep -q 'Reading rules file: /usr/lib/udev/rules.d/60-soilrig.rules' "$work/udev.log" ||
    fail "udevadm test did not read 60-soilrig.rules: $(grep -i rules "$work/udev.log" | head -5)"
  if grep '60-soilrig.rules:[0-9]' "$work/udev.log"; then fail "udevadm test complains about 60-soilrig.rules"; fi
elif [ "${RIG_REQUIRE_ALL:-0}" = 1 ]; then
  fail "no udevadm (Debian: udev) and RIG_REQUIRE_ALL=1"
else
  echo "(no udevadm: the installed udev rule is not checked)"
fi

step "edit rigd.toml, add a database, upgrade to $version2 (dpkg -i --force-confold)"
sed -i 's|^port = "/dev/ttyUSB0".*|port = "/dev/serial/by-id/usb-FTDI_FT232R_USB_UART_PKGTEST-if00-port0"|' /etc/soilrig/rigd.toml
grep -q PKGTEST /etc/soilrig/rigd.toml || fail "could not edit /etc/soilrig/rigd.toml"
edited=$(sha256sum < /etc/soilrig/rigd.toml)
db=/var/lib/soilrig/soilrig.db
runuser -u soilrig -- env RIG_SYSTEM_CONFIG= rig --db "$db" specimen add --from-reference "sandy loam" --water 20 \
  --label PKGTEST >"$work/specimen.out" 2>&1 || fail "rig specimen add as soilrig: $(cat "$work/specimen.out")"
db_sum=$(sqlite3 -readonly "$db" "SELECT group_concat(id || ':' || label) FROM specimens")
[ "$db_sum" = "1:PKGTEST" ] || fail "the database holds '$db_sum'"
dpkg -i --force-confold "$deb2" </dev/null >"$work/upgrade.log" 2>&1 || { cat "$work/upgrade.log"; fail "dpkg -i $deb2"; }
[ "$(dpkg-query -W -f='${Status} ${Version}' soilrig)" = "install ok installed $version2" ] ||
  fail "after the upgrade dpkg says: $(dpkg-query -W -f='${Status} ${Version}' soilrig)"
[ "$(sha256sum < /etc/soilrig/rigd.toml)" = "$edited" ] || fail "the upgrade changed the edited /etc/soilrig/rigd.toml"
grep -q "shipped by $version2" /etc/soilrig/rigd.toml.dpkg-dist 2>/dev/null ||
  fail "the new rigd.toml is not beside the edited one as rigd.toml.dpkg-dist: $(ls /etc/soilrig)"
[ "$(sqlite3 -readonly "$db" "SELECT group_concat(id || ':' || label) FROM specimens")" = "$db_sum" ] ||
  fail "the upgrade changed the database"
[ "$(stat -c %U "$db")" = soilrig ] || fail "$db is not soilrig's after the upgrade"

step "remove (dpkg -r)"
dpkg -r soilrig >"$work/remove.log" 2>&1 || { cat "$work/remove.log"; fail "dpkg -r soilrig"; }
[ ! -e /usr/bin/rigd ] && [ ! -e /usr/lib/systemd/system/soilrig-rigd.service ] || fail "dpkg -r left /usr/bin/rigd or the unit"
[ -f /etc/soilrig/rigd.toml ] && [ "$(sha256sum < /etc/soilrig/rigd.toml)" = "$edited" ] || fail "dpkg -r removed or changed rigd.toml"
[ "$(sqlite3 -readonly "$db" "SELECT group_concat(id || ':' || label) FROM specimens")" = "$db_sum" ] ||
  fail "dpkg -r removed or changed the database"
[ -d /var/lib/soilrig/backups ] || fail "dpkg -r removed the backup folder"

step "purge (dpkg --purge)"
dpkg --purge soilrig >"$work/purge.log" 2>&1 || { cat "$work/purge.log"; fail "dpkg --purge soilrig"; }
dpkg-query -W -f='${Status}' soilrig 2>/dev/null | grep -qv 'not-installed' && fail "soilrig is still known to dpkg after purge"
[ ! -e /etc/soilrig/rigd.toml ] && [ ! -e /etc/soilrig/backup.env ] || fail "purge left the conffiles: $(ls /etc/soilrig)"
[ "$(sqlite3 -readonly "$db" "SELECT group_concat(id || ':' || label) FROM specimens")" = "$db_sum" ] ||
  fail "purge removed or changed the database"
grep -q "kept /var/lib/soilrig" "$work/purge.log" || fail "purge did not say it kept /var/lib/soilrig: $(cat "$work/purge.log")"

step "reinstall, purge with SOILRIG_PURGE_DATA=yes"
dpkg -i "$deb1" </dev/null >"$work/reinstall.log" 2>&1 || { cat "$work/reinstall.log"; fail "dpkg -i $deb1 again"; }
[ "$(sqlite3 -readonly "$db" "SELECT group_concat(id || ':' || label) FROM specimens")" = "$db_sum" ] ||
  fail "a reinstall over the kept data changed the database"
SOILRIG_PURGE_DATA=yes dpkg --purge soilrig >"$work/purge2.log" 2>&1 || { cat "$work/purge2.log"; fail "dpkg --purge with SOILRIG_PURGE_DATA=yes"; }
[ ! -e /var/lib/soilrig ] || fail "SOILRIG_PURGE_DATA=yes left /var/lib/soilrig: $(ls -A /var/lib/soilrig)"

step "done"
echo "package test ok"
