#!/usr/bin/env bash
# The e-stop snippet of tools/viz/README.md against the real sim on vcan0 in
# the VM (tools/vm/run.sh): the `cansend vcan0 081#...` line is taken from the
# README itself, the bus is recorded with candump -l and decoded with
# tools/viz/canlog_decode.py; the arm's and the gripper's heartbeats must be
# READY before the frame and ESTOP after it (msgs/CAN_PROTOCOL.md section 5).
set -u
cd "$(dirname "$0")/../.."
# Programs from $BUILD (the Makefile exports it; build-san under SAN=1); the
# venv and the VM assets are always build/venv and build/vm (tools/venv.sh,
# tools/vm/setup.sh).
build=${BUILD:-build}
fail() { echo "not ok - $1"; exit 1; }
readme=tools/viz/README.md
cmd=$(grep -m1 -E '^cansend vcan0 081#[0-9A-Fa-f]{16}$' "$readme") || fail "no 'cansend vcan0 081#...' line in $readme"
frame=${cmd#cansend vcan0 }
# The bytes, derived from the spec by hand: error_code 0xFF02 little-endian, node_state 5, then zeros.
[ "$frame" = "081#02FF050000000000" ] || fail "README's e-stop frame is $frame, the spec gives 081#02FF050000000000"
echo "ok - README's e-stop frame is EMCY_EXECUTIVE with error code ESTOP"
for f in "$build/bin/sim" build/venv/bin/python build/vm/vmlinux; do
  [ -e "$f" ] || fail "prerequisites: $f missing (make, make viz, make vm-setup)"
done
art=$build/tests/viz/estop
rm -rf "$art" && mkdir -p "$art" || fail "cannot create $art"
# The sim in real time (no executive: the nodes stay READY and heartbeat at
# 10 Hz). Each step waits for its event on the bus, never for a fixed time (a
# sanitized sim under TCG needs many seconds to start): two READY heartbeats
# of both nodes, then the frame, then three ESTOP heartbeats of both (state
# byte 05). A wait gives up after ESTOP_WAIT_S (default 90 s) and says which.
tools/vm/run.sh --timeout "${ESTOP_VM_TIMEOUT:-400}" --env ESTOP_WAIT_S="${ESTOP_WAIT_S:-90}" -- bash -c '
  art=$1 build=$2
  case "$build" in /*) ;; *) build=$PWD/$build ;; esac
  # wait_hb ID STATE N: until the log has N heartbeats of node ID in STATE.
  wait_hb() {
    local t0=$SECONDS
    until [ "$(cat "$art"/candump-*.log 2>/dev/null | grep -c " $1#$2")" -ge "$3" ]; do
      kill -0 $s 2>/dev/null || { echo "estop-test: the sim exited before $3 heartbeats $1#$2"; return 1; }
      [ $((SECONDS - t0)) -lt "$ESTOP_WAIT_S" ] || { echo "estop-test: no $3 heartbeats $1#$2 within $ESTOP_WAIT_S s"; return 1; }
      sleep 0.1
    done
  }
  (cd "$art" && exec candump -l -r 8388608 vcan0) & c=$!
  "$build/bin/sim" --can vcan0 --scene tests/viz/two_pieces.yaml --quiet >"$art/sim.log" 2>&1 & s=$!
  rc=0
  if wait_hb 702 01 2 && wait_hb 703 01 2; then
    '"$cmd"' || { echo "estop-test: cansend failed"; rc=1; }
    wait_hb 702 05 3 && wait_hb 703 05 3 || rc=1
  else
    rc=1
  fi
  kill -INT $s; wait $s; echo "sim exit $?"
  kill -TERM $c; wait $c
  mv "$art"/candump-*.log "$art/candump.log"
  exit $rc' _ "$art" "$build" >"$art/vm.log" 2>&1
rc=$?
[ $rc -eq 0 ] || fail "VM run failed ($rc): $(grep -m1 "^estop-test:" "$art/vm.log" || tail -3 "$art/vm.log")"
[ -s "$art/candump.log" ] || fail "no candump log ($art/vm.log)"
build/venv/bin/python tools/viz/canlog_decode.py "$art/candump.log" --ids 081,702,703 --csv "$art/decoded.csv" >"$art/decoded.txt" \
  || fail "canlog_decode failed"
exec build/venv/bin/python - "$art/decoded.csv" <<'PYEOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
fails = 0
def check(c, name, why=""):
    global fails
    print(f"ok - {name}" if c else f"not ok - {name}: {why}")
    fails += not c
estop = [i for i, r in enumerate(rows) if r["frame"] == "EMCY_EXECUTIVE"]
check(len(estop) == 1 and rows[estop[0]]["error_code"] == "ESTOP" and rows[estop[0]]["node_state"] == "ESTOP",
      "the e-stop frame is on the bus and decodes as error_code=ESTOP node_state=ESTOP", str(estop))
if estop:
    i = estop[0]
    for hb in ("HB_ARM", "HB_GRIPPER"):
        before = [r["state"] for r in rows[:i] if r["frame"] == hb]
        after = [(float(r["time_s"]), r["state"]) for r in rows[i + 1:] if r["frame"] == hb]
        check(before and all(s == "READY" for s in before), f"{hb} is READY before the e-stop", str(before))
        states = [s for _, s in after]
        first = states.index("ESTOP") if "ESTOP" in states else None
        # ESTOP is left only by restarting the node: once there, it stays
        check(first is not None and all(s == "ESTOP" for s in states[first:]),
              f"{hb} turns ESTOP after it and stays there", str(states))
        if first is not None:
            print(f"# {hb}: first ESTOP heartbeat {after[first][0] - float(rows[i]['time_s']):.3f} s after the frame "
                  f"({first} heartbeats still READY; wall clock in the VM, not asserted)")
sys.exit(1 if fails else 0)
PYEOF
