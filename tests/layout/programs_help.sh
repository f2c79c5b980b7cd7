#!/bin/sh
# Issue 12 item 5, "one way for all programs": every program in bin/ and
# every subcommand its top-level --help lists answers --help with the common
# options (-q, --force, ...) and the exit-status line, prints "<name> <version>"
# for -V and --version, and (programs with subcommands) treats a missing or
# unknown command as a usage error (exit 2). The programs are found in the
# build's bin/, not named here, so a new program is checked without an edit.
set -u
bin=${SNOWRIDE_BIN_DIR:?SNOWRIDE_BIN_DIR not set}
fail=0
ok() { echo "PASS: $1"; }
bad() { echo "FAIL: $1"; fail=1; }
has_common_help() { # $1 label, $2 help text
  for want in 'Exit status: 0 success' '--quiet' '--force' '--version' '--progress'; do
    if printf '%s\n' "$2" | grep -q -- "$want"; then :; else bad "$1 --help lacks '$want'"; return; fi
  done
  ok "$1 --help has the common options and the exit status"
}
for p in "$bin"/snowride*; do
  name=$(basename "$p")
  help=$("$p" --help 2>/dev/null); rc=$?
  [ $rc -eq 0 ] || bad "$name --help exits $rc"
  has_common_help "$name" "$help"
  for v in -V --version; do
    out=$("$p" $v 2>/dev/null)
    case "$out" in "$name "[0-9]*) ok "$name $v";; *) bad "$name $v printed '$out'";; esac
  done
  [ "$name" = snowride ] && continue   # its list names stages, each checked as a program
  # Subcommands: the lines under "commands:" up to the next blank line, and
  # the usage lines "  <name> <sub> ..." with a lower-case <sub>.
  subs=$(printf '%s\n' "$help" | awk -v n="$name" '
    /^commands:/ {on=1; next}
    on && /^$/ {on=0}
    on && /^  [a-z]/ {print $1}
    /^[Uu]sage:/ {u=1}
    u && /^$/ {u=0}
    u && $1 == n && $2 ~ /^[a-z][a-z-]*$/ {print $2}' | sort -u)
  for s in $subs; do
    h=$("$p" "$s" --help 2>/dev/null); rc=$?
    [ $rc -eq 0 ] || bad "$name $s --help exits $rc"
    has_common_help "$name $s" "$h"
  done
  # A program made only of commands ("commands:" or "COMMAND --help" in its
  # help): a missing or unknown command is a usage error.
  printf '%s\n' "$help" | grep -q -e '^commands:' -e 'COMMAND --help' || continue
  "$p" >/dev/null 2>&1; rc=$?
  [ $rc -eq 2 ] && ok "$name without a command exits 2" || bad "$name without a command exits $rc"
  "$p" no-such-command >/dev/null 2>&1; rc=$?
  [ $rc -eq 2 ] && ok "$name no-such-command exits 2" || bad "$name no-such-command exits $rc"
done
[ $fail -eq 0 ] && echo "programs_help: all passed" || echo "programs_help: failures"
exit $fail
