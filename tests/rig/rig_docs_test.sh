#!/bin/sh
# The man pages and bash completion generated at build time (tools/cli_docs): each page
# renders with groff's man macros, rig's mentions every command `rig --help` lists, and
# the completion script, sourced in bash, completes commands, nested commands and options.
# Usage: rig_docs_test.sh RIG_BINARY DOC_DIR   (DOC_DIR: build/doc, from target cli_docs)
set -u
rig="$1" doc="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v groff >/dev/null || { echo "SKIP: no groff (Debian: groff-base)"; [ "${RIG_REQUIRE_ALL:-0}" = 1 ] && exit 1; exit 77; }

for p in rig rigd rig-emulate; do
  [ -s "$doc/man1/$p.1" ] || fail "no man page $doc/man1/$p.1 (build target cli_docs)"
  groff -man -Tutf8 -P-cbou "$doc/man1/$p.1" > "$tmp/$p.txt" 2> "$tmp/$p.err" || fail "$p.1 does not render: $(cat "$tmp/$p.err")"
  grep -q "^NAME" "$tmp/$p.txt" || fail "$p.1 rendered without a NAME section"
  grep -qi "error" "$tmp/$p.err" && fail "$p.1: groff reported: $(cat "$tmp/$p.err")"
  [ -s "$doc/completions/$p" ] || fail "no completion script $doc/completions/$p"
done
grep -q -- "--stand-link" "$tmp/rig-emulate.txt" || fail "rig-emulate.1 lacks its options"
grep -q -- "--check-config" "$tmp/rigd.txt" || fail "rigd.1 lacks its options"

# Every command of `rig --help` (the lines between "Subcommands:" and the blank line).
RIG_SYSTEM_CONFIG= "$rig" --help | sed -n '/^Subcommands:/,/^$/p' | sed -n 's/^  \([a-z][a-z-]*\) .*/\1/p' > "$tmp/commands"
[ "$(wc -l < "$tmp/commands")" -ge 15 ] || fail "could not read the commands from rig --help: $(cat "$tmp/commands")"
while read -r c; do
  grep -q "^   rig $c\$" "$tmp/rig.txt" || fail "rig.1 has no section for 'rig $c'"
done < "$tmp/commands"
grep -q "^   rig specimen add\$" "$tmp/rig.txt" || fail "rig.1 lacks the nested 'rig specimen add'"
grep -q "RIG_SYSTEM_CONFIG" "$tmp/rig.txt" || fail "rig.1 lacks the environment of rig --help"

# complete WORDS...: what _rig offers for the last word (COMP_WORDS / COMP_CWORD as bash sets them).
complete_rig() {
  bash -c '. "$0"; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _rig; echo "${COMPREPLY[*]}"' "$doc/completions/rig" "$@"
}
[ "$(complete_rig rig stat)" = "status" ] || fail "rig stat completes to '$(complete_rig rig stat)'"
[ "$(complete_rig rig sta | tr " " "\n" | sort | xargs)" = "stand status" ] || fail "rig sta completes to '$(complete_rig rig sta)' (stand and status)"
[ "$(complete_rig rig w)" = "watch" ] || fail "rig w completes to '$(complete_rig rig w)'"
[ "$(complete_rig rig specimen a)" = "add" ] || fail "rig specimen a completes to '$(complete_rig rig specimen a)'"
[ "$(complete_rig rig run --det)" = "--detach" ] || fail "rig run --det completes to '$(complete_rig rig run --det)'"
[ "$(complete_rig rig --db x.db stat)" = "status" ] || fail "an option's value taken for a command: '$(complete_rig rig --db x.db stat)'"
bash -c '. "$0"; complete -p rig' "$doc/completions/rig" | grep -q "_rig" || fail "the script does not register _rig for rig"
echo ok
