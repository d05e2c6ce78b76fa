#!/usr/bin/env bash
# Inside the vcan harness: the one-piece plan in lockstep, then in real time
# (when the sim's physics runs fast enough here for the wall clock).
# usage: hil_one_piece_inside.sh SCENE PLAN OUT
set -u
scene=$1 plan=$2 out=$3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bash "$here/hil_run_pair.sh" "$scene" "$plan" "$out/lockstep" lockstep 500
# Real time needs the physics comfortably above 1x real time on this clock,
# with CPU to spare for the executive and the sim's node on the guest's one
# CPU: the lockstep run's physics factor decides. Under an instruction-
# counted guest clock (tools/vm/run.sh VM_ICOUNT, a steady 1 GIPS machine)
# that factor does not depend on the host's load but on the build: the
# optimized build runs its physics at ~2.9x and real time passes; the ASan
# build (SAN=1) at ~1.7x, where the executive saw no feedback for up to 36
# ticks and faulted on its 5 mm tracking bound: such a build cannot run this
# plan in real time here, so its real-time pass is a skip that says why.
# On the host's clock under TCG the speed depends on the load (about
# 0.3-0.7x), hence the higher bar.
# (awk, not python3: each python3 start-up costs ~16 s under TCG, a third of
# the test's wall time; the host side parses the report with python.)
rtf=$(sed -n 's/^ *"physics_real_time_factor": *\([0-9.eE+-]*\).*/\1/p' "$out/lockstep/report.json" 2>/dev/null)
rtf=${rtf:-0}
echo "physics_real_time_factor=$rtf guest_clock=${VM_GUEST_CLOCK:-host}" >"$out/speed"
case "${VM_GUEST_CLOCK:-host}" in icount:*) need=2.2 ;; *) need=3.0 ;; esac
if awk -v r="$rtf" -v n="$need" 'BEGIN { exit !(r + 0 >= n) }'; then
  bash "$here/hil_run_pair.sh" "$scene" "$plan" "$out/realtime" realtime 500
else
  mkdir -p "$out/realtime" && echo "skipped: physics at ${rtf}x real time here, below the ${need}x real time needs ($VM_RUN_MODE, guest clock ${VM_GUEST_CLOCK:-host})" >"$out/realtime/skipped"
fi
exit 0
