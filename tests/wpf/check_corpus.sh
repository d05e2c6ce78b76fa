#!/usr/bin/env bash
# `executive --check` over the plan corpus:
#  - every tests/wpf/good/*.wpf: exit 0 and on stdout the summary line and
#    the "predicted robot time: X s ..." line;
#  - every tests/wpf/bad/*.wpf: exit 2 and exactly one stderr line
#    "FILE:LINE:COL: why" whose LINE:COL and the start of why match the
#    file's first line "# expect: LINE:COL: why-prefix" (expected values
#    written by hand, see the corpus files);
#  - a missing file: exit 2; bad usage: exit 2.
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
# build dir from the Makefile (BUILD, build-san under SAN=1), default build
exe=${BUILD:-build}/bin/executive
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

for f in tests/wpf/good/*.wpf; do
  "$exe" --check "$f" >"$tmp/out" 2>"$tmp/err"; rc=$?
  n=$(wc -l <"$tmp/out")
  if [ $rc -eq 0 ] && [ "$n" -eq 2 ] && grep -q "^$f: valid: " "$tmp/out" &&
     grep -Eq "^predicted robot time: [0-9.]+ s " "$tmp/out" && [ ! -s "$tmp/err" ]; then
    ok "check good $f"
  else
    nok "check good $f" "rc=$rc stdout='$(head -c 300 "$tmp/out")' stderr='$(head -c 300 "$tmp/err")'"
  fi
done

nbad=0
for f in tests/wpf/bad/*.wpf; do
  nbad=$((nbad + 1))
  expect=$(head -n 1 "$f" | tr -d '\r' | sed -n 's/^# expect: //p')
  if [ -z "$expect" ]; then nok "check bad $f" "no '# expect: LINE:COL: why' first line"; continue; fi
  "$exe" --check "$f" >"$tmp/out" 2>"$tmp/err"; rc=$?
  got=$(cat "$tmp/err")
  n=$(wc -l <"$tmp/err")
  want="$f:$expect"
  if [ $rc -eq 2 ] && [ "$n" -eq 1 ] && [ "${got:0:${#want}}" = "$want" ] && [ ! -s "$tmp/out" ]; then
    ok "check bad $f"
  else
    nok "check bad $f" "rc=$rc want prefix '$want' got '$got'"
  fi
done
[ "$nbad" -ge 40 ] && ok "bad corpus has $nbad files" || nok "bad corpus size" "only $nbad files"

"$exe" --check tests/wpf/does-not-exist.wpf >/dev/null 2>"$tmp/err"; rc=$?
if [ $rc -eq 2 ] && grep -q "does-not-exist.wpf: cannot open: No such file" "$tmp/err"; then
  ok "check missing file exits 2"
else
  nok "check missing file exits 2" "rc=$rc err='$(cat "$tmp/err")'"
fi
"$exe" --bogus >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && ok "bad usage exits 2" || nok "bad usage exits 2" "rc=$rc"
tap_exit
