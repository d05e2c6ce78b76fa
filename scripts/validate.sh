#!/usr/bin/env bash
# make validate: every bundled formation planned (seed 1), checked by the
# independent checker, then replayed over vcan (tools/vm/hil.sh: the host's
# vcan, or the VM) in lockstep, and with MODES="lockstep realtime" also in
# real time; the sim's report must show every piece within 2 mm / 2 deg of
# its goal and zero unplanned contacts. In the VM, real time runs on the
# guest's instruction-counted clock (VM_ICOUNT=0: a steady 1 GIPS machine
# whatever the host's load; lockstep keeps the host's clock, under which TCG
# runs it faster). Long: each replay runs the whole assembly through the
# physics (lockstep all five ~15 min, real time all five 16 min here).
# Real time in the VM (2026-12-15): formations 2, 3, 5 DONE within 0.035 mm;
# 1 and 4 FAULT (no feedback for 51 ticks) while a piece is set down among
# placed neighbours: an island of the hand and four pieces with ~24 contacts
# costs ~230 us per step natively, ~3.5 ms on the 1 GIPS guest, for ~0.1 s.
#   FORMATIONS="1 3"            a subset (default: all five, soma_cube_4, a whole
#                               Soma cube whose first choice of order fails, and
#                               own_parts, the scene with parts of its own; a
#                               name other than a number is scenes/NAME.yaml)
#   MODES="lockstep realtime"   the modes (default: lockstep)
set -u
cd "$(dirname "$0")/.."
out=build/validate
mkdir -p "$out"
fail=0
for n in ${FORMATIONS:-1 2 3 4 5 soma_cube_4 own_parts}; do
  case "$n" in
    [0-9]*) n=formation$n ;;
  esac
  scene=scenes/$n.yaml d=$out/$n
  [ -f "$scene" ] || { echo "not ok - FORMATIONS: no $scene"; fail=1; continue; }
  rm -rf "$d"; mkdir -p "$d"
  if ! build/bin/planner "$scene" -o "$d/plan.wpf" --seed 1 2>"$d/planner.log"; then
    echo "not ok - $n: planned: $(tail -n 1 "$d/planner.log")"; fail=1; continue
  fi
  echo "ok - $n: planned ($(grep -o 'in [0-9.]* s' "$d/planner.log" | head -1))"
  if ! r=$(build/bin/plan_check --quiet "$scene" "$d/plan.wpf" 2>&1); then
    echo "not ok - $n: checker: ${r#not ok - }"; fail=1; continue
  fi
  echo "ok - $n: independent checker"
  for mode in ${MODES:-lockstep}; do
    # hil.sh picks the guest clock: instruction-counted for real time.
    case "$mode" in
      lockstep|realtime) ;;
      *) echo "not ok - MODES: '$mode' is neither lockstep nor realtime"; exit 2 ;;
    esac
    VM_TIMEOUT=${VM_TIMEOUT:-3600} VM_SMP=${VM_SMP:-1} SCENE="$scene" PLAN="$d/plan.wpf" \
      HIL_OUT="$d/$mode" HIL_MODE=$mode HIL_LCM_LOG=0 bash tools/vm/hil.sh >"$d/$mode.log" 2>&1
    rc=$?
    if [ $rc -eq 0 ]; then echo "ok - $n: $mode replay over vcan reached DONE"
    else echo "not ok - $n: $mode replay over vcan: exit $rc: $(grep -m1 -E 'FAULT|fault|error' "$d/$mode/executive.log" 2>/dev/null)"; fail=1; fi
    python3 tests/hil/check_report.py "$d/$mode/report.json" "$n $mode" || fail=1
  done
done
exit $fail
