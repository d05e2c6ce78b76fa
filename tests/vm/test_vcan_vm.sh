#!/usr/bin/env bash
# The vcan harness (tools/vm/run.sh): one run of tests/vm/guest_checks.sh
# (in the VM where the host kernel lacks CAN, else in a private namespace on
# the host), plus harness checks that need their own short VM boots: the exit
# status comes back, a hung guest is cut off by the timeout, missing assets
# give a clear error. Guest TAP lines pass straight through.
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
run=tools/vm/run.sh
failed=0
pass() { echo "ok - $1"; }
fail() { echo "not ok - $1: $2"; failed=$((failed + 1)); }

# build dir from the Makefile (BUILD, build-san under SAN=1), default build
build=${BUILD:-build}
res=$build/tests/vm/result.$$
rm -rf "$res"; mkdir -p "$res"
token="vmtest-$$-$RANDOM"
for b in "$build/tests/vm/can_stream" "$build/tests/vm/lcm_roundtrip"; do
  [ -x "$b" ] || { fail "test programs built" "$b missing (make $b)"; exit 1; }
done

# 1. the guest checks, many per boot
start=$(date +%s.%N)
"$run" --env TEST_VM_TOKEN="$token" --env BUILD="$build" -- bash tests/vm/guest_checks.sh "$res"
rc=$?
echo "# guest checks: exit $rc after $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}') s"
if [ "$rc" -eq 0 ]; then pass "guest checks exit 0"; else fail "guest checks" "run.sh exited $rc"; fi
if [ "$(cat "$res/guest_token" 2>/dev/null)" = "$token" ]; then
  pass "file written in the guest reached the host tree"
else
  fail "file written in the guest reached the host tree" "$res/guest_token: '$(cat "$res/guest_token" 2>&1)', want '$token'"
fi

# 2.-4. VM specifics (forced VM mode, so also where the host has vcan)
if [ -f build/vm/vmlinux ]; then
  out=$("$run" --vm -- bash -c 'echo "in:$PWD:$VM_RUN_MODE"; exit 42' 2>&1); rc=$?
  if [ "$rc" -eq 42 ] && [ "$out" = "in:$PWD:vm" ]; then
    pass "VM: command's exit status (42) and output come back, same working directory"
  else
    fail "VM exit status" "rc=$rc (want 42), output '$out' (want 'in:$PWD:vm')"
  fi
  # A guest that never finishes: the timeout must end qemu and say so.
  t0=$(date +%s)
  out=$("$run" --vm --timeout 3 -- sleep 1000 2>&1); rc=$?
  dt=$(( $(date +%s) - t0 ))
  if [ "$rc" -eq 124 ] && [ "$dt" -lt 15 ] && echo "$out" | grep -q 'timed out after 3s'; then
    pass "VM: a hung command is cut off by --timeout (exit 124 after ${dt}s)"
  else
    fail "VM timeout" "rc=$rc after ${dt}s, output '$out'"
  fi
  # The instruction-counted guest clock (VM_ICOUNT): the guest says so, and an
  # idle guest's clock jumps to its next timer, so 30 s of guest sleep take
  # far less host time than 30 s (boot ~3 s).
  t0=$(date +%s)
  out=$(VM_ICOUNT=0 "$run" --vm --timeout 60 -- bash -c 'echo "clock:$VM_GUEST_CLOCK"; sleep 30' 2>&1); rc=$?
  dt=$(( $(date +%s) - t0 ))
  if [ "$rc" -eq 0 ] && [ "$out" = "clock:icount:0" ] && [ "$dt" -lt 20 ]; then
    pass "VM_ICOUNT=0: guest clock icount:0, 30 s of guest sleep in ${dt} s of host time"
  else
    fail "VM_ICOUNT guest clock" "rc=$rc after ${dt}s, output '$out'"
  fi
  out=$("$run" --vm -- bash -c 'echo "clock:$VM_GUEST_CLOCK"' 2>&1)
  [ "$out" = "clock:host" ] && pass "without VM_ICOUNT the guest clock is the host's" || fail "host guest clock" "output '$out'"
  for bad in "VM_ICOUNT=x" "VM_ICOUNT=0 VM_SMP=2"; do
    out=$(env $bad "$run" --vm -- true 2>&1); rc=$?
    if [ "$rc" -eq 125 ] && echo "$out" | grep -q 'VM_ICOUNT'; then pass "$bad: exit 125 naming VM_ICOUNT"
    else fail "$bad refused" "rc=$rc output '$out'"; fi
  done
else
  fail "VM assets" "build/vm/vmlinux missing (make vm-setup)"
fi
out=$(VM_DIR=/nonexistent "$run" --vm -- true 2>&1); rc=$?
if [ "$rc" -eq 125 ] && echo "$out" | grep -q 'make vm-setup'; then
  pass "missing VM assets: exit 125 and a message naming 'make vm-setup'"
else
  fail "missing VM assets message" "rc=$rc output '$out'"
fi

rm -rf "$res"
[ "$failed" -eq 0 ]
