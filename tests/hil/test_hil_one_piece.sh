#!/usr/bin/env bash
# Issue 3 item 5, the slice that must work: a one-piece plan (direct grasp,
# hand-made by tests/hil/make_one_piece_plan from the kinematics) replayed by
# build/bin/executive against build/bin/sim over a real SocketCAN vcan bus
# (tools/vm/run.sh: the qemu VM where the host kernel has no CAN).
# Asserts from the sim's report: the piece within 2 mm and 2 deg of its goal,
# zero unplanned contacts, a normal end (end of plan or SIGINT); from the
# executive: DONE (exit 0) and line tracking within 1 mm. The same plan in
# real time must complete too, with the same checks: in the VM on its
# instruction-counted clock, on a host with vcan on the host's clock (a
# host-clock VM too slow for the wall clock is reported as a skip).
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
build=${BUILD:-build}   # the Makefile exports BUILD (build-san under SAN=1)
out=$build/tests/hil/one_piece
scene=tests/hil/one_piece.yaml
plan=$out/one_piece.wpf
rm -rf "$out" && mkdir -p "$out"

if ! "$build/tests/hil/make_one_piece_plan" "$scene" "$plan" 2>"$out/plangen.log"; then
  nok "one-piece plan generated" "$(cat "$out/plangen.log")"; exit 1
fi
if "$build/bin/executive" --check "$plan" >"$out/check.log" 2>&1; then ok "one-piece plan passes executive --check"
else nok "one-piece plan passes executive --check" "$(tail -n 3 "$out/check.log")"; exit 1; fi

# The VM's guest clock counts instructions (VM_ICOUNT=0: a steady 1 GIPS
# single-core machine), so real time inside it does not depend on the host's
# load; VM_ICOUNT= (empty) uses the host's clock instead.
VM_ICOUNT=${VM_ICOUNT-0} VM_SMP=${VM_SMP:-1} tools/vm/run.sh --timeout "${HIL_TIMEOUT:-1200}" --env BUILD="$build" -- bash tests/hil/hil_one_piece_inside.sh \
  "$scene" "$plan" "$out" >"$out/vm.log" 2>&1
vm_rc=$?
[ "$vm_rc" -eq 0 ] || { nok "vcan harness ran" "exit $vm_rc; $(tail -n 5 "$out/vm.log")"; exit 1; }

# check MODE: the report and the executive's log of one run.
check() {
  local mode=$1 d=$out/$1
  if [ ! -f "$d/status" ]; then nok "$mode: sim and executive ran" "no status in $d"; return; fi
  local exec_rc sim_rc
  exec_rc=$(sed -n 's/^executive=//p' "$d/status"); sim_rc=$(sed -n 's/^sim=//p' "$d/status")
  if [ "$exec_rc" = 0 ]; then ok "$mode: executive DONE (exit 0)"
  else nok "$mode: executive DONE (exit 0)" "exit $exec_rc: $(grep -m2 -E 'FAULT|ESTOP|error' "$d/executive.log" | tr '\n' ' ')"; fi
  if [ "$sim_rc" = 0 ] && [ -f "$d/report.json" ]; then ok "$mode: sim exited 0 with a report"
  else nok "$mode: sim exited 0 with a report" "exit $sim_rc; $(tail -n 2 "$d/sim.log" | tr '\n' ' ')"; return; fi
  python3 - "$d/report.json" "$mode" <<'PY' || tap_fail
import json, sys
r = json.load(open(sys.argv[1])); mode = sys.argv[2]
def res(ok, name, why):
    print(("ok - " if ok else "not ok - ") + mode + ": " + name + ("" if ok else ": " + why))
    return ok
good = True
# The sim ends by itself when it sees the executive's heartbeat in READY after
# RUNNING (DONE); an executive that exits right after DONE without that
# heartbeat leaves the sim to the harness's SIGINT. Both are a normal end.
good &= res(r["end_reason"] in ("end_of_plan", "signal SIGINT"), "sim ended normally", r["end_reason"])
print("# %s: sim end: %s" % (mode, r["end_reason"]))
for p in r["pieces"]:
    good &= res(p["position_error_m"] <= 0.002 and p["orientation_error_deg"] <= 2.0,
                "piece %s within 2 mm and 2 deg of its goal" % p["piece"],
                "%.4f m, %.3f deg" % (p["position_error_m"], p["orientation_error_deg"]))
    print("# %s: piece %s error %.6f m %.4f deg (cells %.6f m)" % (mode, p["piece"], p["position_error_m"],
          p["orientation_error_deg"], p["cells_error_m"]))
eps = ", ".join("%s %s" % (e["kind"], "/".join(e["bodies"])) for e in r["episodes"][:5])
good &= res(r["unplanned_contacts"] == 0, "zero unplanned contacts", "%d: %s" % (r["unplanned_contacts"], eps))
c = r["counters"]
good &= res(c.get("can_rx_dropped_kernel", 1) == 0 and c.get("can_rx_rejected", 1) == 0,
            "no frame lost or rejected at the sim", "dropped %s rejected %s" % (c.get("can_rx_dropped_kernel"), c.get("can_rx_rejected")))
print("# %s: sim %.2f s in %.1f s wall (x%.2f), physics x%.2f; %d SYNC, stale %d, missing %d" % (mode, r["sim_time_s"],
      r["wall_time_s"], r["real_time_factor"], r["physics_real_time_factor"], c.get("sync_frames", 0),
      c.get("stale_setpoints", 0), c.get("missing_setpoints", 0)))
sys.exit(0 if good else 1)
PY
  local track
  track=$(sed -n 's/.*line tracking max \([0-9.e+-]*\) m.*/\1/p' "$d/executive.log" | tail -n 1)
  if [ -n "$track" ] && python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) <= 1e-3 else 1)" "$track"; then
    ok "$mode: line tracking within 1 mm (max $track m, executive telemetry)"
  else
    nok "$mode: line tracking within 1 mm" "max '${track:-none}' m"
  fi
}

echo "# VM: $(cat "$out/speed" 2>/dev/null)"
check lockstep
if [ -f "$out/realtime/skipped" ]; then
  echo "# SKIP realtime: $(cat "$out/realtime/skipped")"
else
  check realtime
fi
tap_exit
