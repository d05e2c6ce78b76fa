# tests/lib.sh: what the shell tests share (tests/taplib.py is the Python
# side). Source it right after `set -u`:
#     . "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
# It moves to the repository root and sets BUILD (the Makefile exports it:
# build-san under SAN=1) and BIN. The TAP helpers tests/run.sh counts:
#     ok DESC             a passing check
#     nok DESC [WHY]      a failing one, "not ok - DESC: WHY"
#     tap_fail            count a failure whose "not ok" line a tool printed
#     tap_exit            exit 1 when anything failed, else 0
cd "$(dirname "${BASH_SOURCE[0]}")/.." || exit 1
BUILD=${BUILD:-build}
BIN=${BIN:-$BUILD/bin}
tap_fails=0
ok() { echo "ok - $1"; }
nok() {
  if [ $# -ge 2 ]; then echo "not ok - $1: $2"; else echo "not ok - $1"; fi
  tap_fails=$((tap_fails + 1))
}
tap_fail() { tap_fails=$((tap_fails + 1)); }
tap_exit() { exit $((tap_fails > 0)); }
