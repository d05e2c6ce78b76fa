#!/usr/bin/env bash
# tools/vm/hil.sh (make hil) with stand-ins for the sim and the executive
# (tests/vm/hil_standin.sh): a scene and plan from outside the repository are
# copied in and replayed, an output folder outside it gets the results, no
# SCENE and PLAN replays formation 1 (said so), and bad inputs exit 2 with
# the reason. The real programs over vcan: tests/hil.
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
build=${BUILD:-build}
failed=0
pass() { echo "ok - $1"; }
fail() { echo "not ok - $1: $2"; failed=$((failed + 1)); }
ext=$(mktemp -d /tmp/hil-inputs.XXXXXX) || exit 1
trap 'rm -rf "$ext"' EXIT
standin="bash tests/vm/hil_standin.sh"
export HIL_SIM_CMD="$standin sim" HIL_EXEC_CMD="$standin executive" HIL_LCM_LOG=0 HIL_SIM_STARTUP_S=1 BUILD="$build"

# 1. scene and plan outside the repository, output outside it too
cp scenes/formation1.yaml "$ext/cell.yaml"
printf 'stand-in plan %s\n' "$$" >"$ext/cell.wpf"
SCENE="$ext/cell.yaml" PLAN="$ext/cell.wpf" HIL_OUT="$ext/out" bash tools/vm/hil.sh >"$ext/run1.log" 2>&1
rc=$?
if [ "$rc" -eq 0 ]; then pass "outside inputs: hil.sh exit 0"; else fail "outside inputs: hil.sh exit 0" "exit $rc: $(tail -n 3 "$ext/run1.log" | tr '\n' ' ')"; fi
f=$ext/out/standin-executive.txt
if [ -f "$f" ] && grep -qx 'scene_readable=1' "$f" && grep -qx 'plan_readable=1' "$f"; then
  pass "outside inputs: the executive read both inside the harness"
else fail "outside inputs: the executive read both inside the harness" "$(cat "$f" 2>/dev/null | tr '\n' ' ')"; fi
want=$(sha256sum <"$ext/cell.wpf" | cut -d' ' -f1)
if [ -f "$f" ] && grep -qx "plan_sha=$want" "$f"; then pass "outside inputs: the plan replayed is the user's file"
else fail "outside inputs: the plan replayed is the user's file" "want $want, $(grep plan_sha "$f" 2>/dev/null)"; fi
if [ -f "$f" ] && grep -q "^plan=$PWD/" "$f"; then pass "outside inputs: the replayed copy lies inside the repository"
else fail "outside inputs: the replayed copy lies inside the repository" "$(grep '^plan=' "$f" 2>/dev/null)"; fi
if grep -q "outside $PWD" "$ext/run1.log"; then pass "outside inputs: the copy is announced"
else fail "outside inputs: the copy is announced" "$(head -n 3 "$ext/run1.log" | tr '\n' ' ')"; fi
if [ -f "$ext/out/status" ] && [ -f "$ext/out/inputs/plan-cell.wpf" ] && ! ls -d build/hil/staged-* >/dev/null 2>&1; then
  pass "outside output: results copied out, staging removed"
else fail "outside output: results copied out, staging removed" "$(ls "$ext/out" 2>/dev/null | tr '\n' ' ')"; fi

# 2. neither SCENE nor PLAN: formation 1, planned with seed 1
(unset SCENE PLAN; HIL_OUT="$ext/default" bash tools/vm/hil.sh) >"$ext/run2.log" 2>&1
rc=$?
f=$ext/default/standin-executive.txt
if [ "$rc" -eq 0 ] && grep -q "no SCENE and PLAN given: replaying scenes/formation1.yaml" "$ext/run2.log"; then
  pass "defaults: says what it replays"
else fail "defaults: says what it replays" "exit $rc: $(head -n 2 "$ext/run2.log" | tr '\n' ' ')"; fi
"$build/bin/planner" scenes/formation1.yaml -o "$ext/f1.wpf" --seed 1 2>/dev/null
want=$(sha256sum <"$ext/f1.wpf" | cut -d' ' -f1)
if [ -f "$f" ] && grep -qx "plan_sha=$want" "$f" && grep -q "^scene=$PWD/scenes/formation1.yaml$" "$f"; then
  pass "defaults: formation 1 with its seed-1 plan"
else fail "defaults: formation 1 with its seed-1 plan" "$(cat "$f" 2>/dev/null | tr '\n' ' ')"; fi

# 3. bad inputs: exit 2 and the reason, the harness never started
check_bad() {   # NAME EXPECTED-TEXT ENV...
  local name=$1 want=$2; shift 2
  env "$@" bash tools/vm/hil.sh >"$ext/bad.log" 2>&1
  local rc=$?
  if [ "$rc" -eq 2 ] && grep -q "$want" "$ext/bad.log"; then pass "bad input: $name"
  else fail "bad input: $name" "exit $rc: $(tr '\n' ' ' <"$ext/bad.log")"; fi
}
check_bad "plan without scene" "SCENE is not set" -u SCENE PLAN="$ext/cell.wpf"
check_bad "missing plan file" "no such file" SCENE="$ext/cell.yaml" PLAN="$ext/nope.wpf"
check_bad "bad mode" "expected lockstep or realtime" SCENE="$ext/cell.yaml" PLAN="$ext/cell.wpf" HIL_MODE=fast

[ "$failed" -eq 0 ]
