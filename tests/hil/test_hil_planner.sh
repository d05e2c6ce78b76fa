#!/usr/bin/env bash
# The whole chain on a real bus: build/bin/planner plans SCENE (seed 1), the
# independent checker accepts the plan, and the executive replays it against
# the sim in lockstep over vcan (tools/vm/hil.sh: the VM where the host kernel
# has no CAN). Asserts: executive DONE, the sim's report (every piece within
# 2 mm / 2 deg, zero unplanned contacts, no frame lost), line tracking within
# 1 mm from the executive's telemetry.
#   test_hil_planner.sh [SCENE]    default tests/hil/one_piece.yaml
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
scene=${1:-tests/hil/one_piece.yaml}
name=$(basename "${scene%.*}")
build=${BUILD:-build}   # the Makefile exports BUILD (build-san under SAN=1)
out=$build/tests/hil/planner_$name
rm -rf "$out" && mkdir -p "$out"
fail=0
if ! "$build/bin/planner" "$scene" -o "$out/plan.wpf" --seed 1 2>"$out/planner.log"; then
  echo "not ok - planner plans $scene: $(tail -n 1 "$out/planner.log")"; exit 1
fi
echo "ok - planner plans $scene"
if r=$("$build/bin/plan_check" --quiet "$scene" "$out/plan.wpf" 2>&1); then echo "ok - independent checker accepts the plan"
else echo "not ok - independent checker accepts the plan: ${r#not ok - }"; exit 1; fi
VM_TIMEOUT=${HIL_TIMEOUT:-1200} SCENE="$scene" PLAN="$out/plan.wpf" HIL_OUT="$out/hil" HIL_LCM_LOG=0 \
  bash tools/vm/hil.sh >"$out/hil.log" 2>&1
rc=$?
if [ $rc -eq 0 ]; then echo "ok - lockstep replay over vcan reached DONE"
else echo "not ok - lockstep replay over vcan reached DONE: exit $rc: $(grep -m1 -E 'FAULT|error' "$out/hil/executive.log" "$out/hil.log" 2>/dev/null)"; exit 1; fi
python3 tests/hil/check_report.py "$out/hil/report.json" "$name planner plan replay" || fail=1
track=$(sed -n 's/.*line tracking max \([0-9.e+-]*\) m.*/\1/p' "$out/hil/executive.log" | tail -n 1)
if [ -n "$track" ] && awk -v t="$track" 'BEGIN{exit !(t <= 1e-3)}'; then echo "ok - line tracking within 1 mm (max $track m)"
else echo "not ok - line tracking within 1 mm: max '${track:-none}' m"; fail=1; fi
exit $fail
