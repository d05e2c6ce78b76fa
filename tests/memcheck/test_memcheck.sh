#!/usr/bin/env bash
# valgrind memcheck (invalid reads/writes, uninitialised values, definite and
# indirect leaks) over the executive's loop test and `executive --check` on
# every plan of tests/wpf/good and one of tests/wpf/bad. A program counts as
# clean when valgrind reports no error (its own --error-exitcode 99 is not
# returned) and the program's own exit status is the expected one.
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
build=${BUILD:-build}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

if ! command -v valgrind >/dev/null; then
  nok "valgrind installed" "not found (make deps)"; exit 1
fi

# memcheck NAME WANT_RC CMD...: runs CMD under valgrind, checks errors and rc.
memcheck() {
  local name=$1 want=$2; shift 2
  if [ ! -x "$1" ]; then nok "memcheck $name" "$1 not built"; return; fi
  if ldd "$1" 2>/dev/null | grep -q 'libasan'; then
    ok "memcheck $name # SKIP $1 is built with ASan (SAN=1); valgrind cannot run it"; return
  fi
  local log=$tmp/vg.log
  valgrind --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect \
    --track-origins=yes --log-file="$log" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  local errs inuse
  errs=$(sed -n 's/.*ERROR SUMMARY: \([0-9]*\) errors.*/\1/p' "$log" | tail -1)
  inuse=$(sed -n 's/.*in use at exit: \([0-9,]*\) bytes.*/\1/p' "$log" | tail -1)
  if [ "$rc" -eq "$want" ] && [ "${errs:-x}" = 0 ]; then
    ok "memcheck $name: 0 errors, ${inuse:-?} bytes in use at exit, exit $rc"
  else
    nok "memcheck $name" "exit $rc (want $want), valgrind errors ${errs:-?}: $(grep -m3 -E '==[0-9]+== (Invalid|Conditional|Use of|[0-9,]+ bytes in)' "$log" | tr '\n' ' ')"
    sed 's/^/# /' "$log" | head -60
    grep '^not ok' "$tmp/out" | sed 's/^/# inner: /'
  fi
}

memcheck "executive loop test (test_core)" 0 "$build/tests/executive/test_core"
for f in tests/wpf/good/*.wpf; do
  memcheck "executive --check $f" 0 "$build/bin/executive" --check "$f"
done
first_bad=$(ls tests/wpf/bad/*.wpf | head -1)
memcheck "executive --check $first_bad (rejected)" 2 "$build/bin/executive" --check "$first_bad"
tap_exit
