#!/usr/bin/env bash
# Checks run inside the vcan harness (tools/vm/run.sh), many per VM boot.
# Prints TAP lines; exits 1 if any check failed.
#   guest_checks.sh RESULT_DIR
# Uses $VCAN_IFACE (set by run.sh), $TEST_VM_TOKEN (written to
# RESULT_DIR/guest_token so the host can see the share is writable),
# $TEST_VM_FRAMES (frames in the stream check, default 20000).
set -u
result_dir=${1:?usage: guest_checks.sh RESULT_DIR}
iface=${VCAN_IFACE:-}
bin=${BUILD:-build}/tests/vm   # BUILD passed in by test_vcan_vm.sh
frames=${TEST_VM_FRAMES:-20000}
failed=0
pass() { echo "ok - $1"; }
fail() { echo "not ok - $1: $2"; failed=$((failed + 1)); }
tmp=$(mktemp -d /tmp/guest_checks.XXXXXX) || { echo "not ok - mktemp in /tmp"; exit 1; }
# Generous bounds: TCG on a loaded 2-core host can be slow to start programs.
wait_ready() { for _ in $(seq 600); do [ -e "$tmp/ready" ] && return 0; sleep 0.05; done; return 1; }

echo "# guest: kernel $(uname -r), mode ${VM_RUN_MODE:-?}, iface '${iface}', $(nproc) cpu"

# 1. the interface: present, up, a CAN link
if [ -z "$iface" ]; then
  fail "vcan interface exists and is up" "VCAN_IFACE is not set"
else
  link=$(ip -d link show dev "$iface" 2>&1)
  if ! echo "$link" | grep -q 'link/can'; then
    fail "vcan interface exists and is up" "'ip -d link show dev $iface': $link"
  elif ! echo "$link" | head -n1 | grep -q '[<,]UP[,>]'; then
    fail "vcan interface exists and is up" "$iface is not UP: $(echo "$link" | head -n1)"
  else
    pass "vcan interface $iface exists and is up ($(echo "$link" | head -n1 | grep -o 'mtu [0-9]*'))"
  fi
fi

# 2. two processes, N frames, big receive buffer: every frame, in order,
#    exact CAN_MTU sizes, zero drops by SO_RXQ_OVFL.
rm -f "$tmp/ready"
"$bin/can_stream" recv "$iface" "$frames" --rcvbuf $((16 * 1024 * 1024)) \
    --ready-file "$tmp/ready" --expect complete >"$tmp/recv.out" 2>"$tmp/recv.err" &
rpid=$!
wait_ready
if [ ! -e "$tmp/ready" ]; then
  kill "$rpid" 2>/dev/null; wait "$rpid" 2>/dev/null
  fail "stream $frames frames between two processes" "receiver never became ready: $(cat "$tmp/recv.err")"
else
  "$bin/can_stream" send "$iface" "$frames" >"$tmp/send.out" 2>"$tmp/send.err"; src=$?
  wait "$rpid"; rrc=$?
  echo "# sender:   $(cat "$tmp/send.out" "$tmp/send.err")"
  echo "# receiver: $(cat "$tmp/recv.out" "$tmp/recv.err")"
  if [ "$src" -eq 0 ] && [ "$rrc" -eq 0 ]; then
    pass "stream $frames frames between two processes: all received, CAN_MTU sizes, 0 drops"
  else
    fail "stream $frames frames between two processes" "sender rc=$src receiver rc=$rrc: $(cat "$tmp/recv.out")"
  fi
  rate=$(grep -o 'recv_fps=[0-9]*' "$tmp/recv.out" | cut -d= -f2)
  [ -n "$rate" ] && echo "# frames/s between two processes: $rate"
  [ -n "$rate" ] && [ -d "$result_dir" ] && echo "$rate" >"$result_dir/frames_per_s"
fi

# 3. overrun a small buffer on purpose (the reader starts only after the
#    burst): drops must be seen by SO_RXQ_OVFL and agree, frame by frame, with
#    the gaps in the sequence; the final frame is sent after the reader
#    drained, so received + dropped must equal sent. File handshakes, no sleeps.
rm -f "$tmp/ready" "$tmp/burst" "$tmp/drained"
"$bin/can_stream" recv "$iface" 3000 --rcvbuf 4096 --idle-ms 10000 --ready-file "$tmp/ready" \
    --start-file "$tmp/burst" --drained-file "$tmp/drained" --expect drops \
    >"$tmp/recv2.out" 2>"$tmp/recv2.err" &
rpid=$!
wait_ready || echo "# overrun receiver not ready after 30 s: $(cat "$tmp/recv2.err")"
"$bin/can_stream" send "$iface" 3000 --burst-done-file "$tmp/burst" --last-wait-file "$tmp/drained" \
    >"$tmp/send2.out" 2>"$tmp/send2.err"; src=$?
wait "$rpid"; rrc=$?
echo "# overrun receiver: $(cat "$tmp/recv2.out" "$tmp/recv2.err")"
if [ "$src" -eq 0 ] && [ "$rrc" -eq 0 ]; then
  pass "overrun of a small receive buffer is counted by SO_RXQ_OVFL and matches the sequence gaps"
else
  fail "overrun accounting" "sender rc=$src receiver rc=$rrc: $(cat "$tmp/recv2.out" "$tmp/recv2.err")"
fi

# 4. can-utils on the same bus: cansend -> candump, exact frame text.
timeout 30 candump -L -n 1 "$iface,321:7FF" >"$tmp/candump.out" 2>"$tmp/candump.err" &
dpid=$!
sent=0
for _ in $(seq 200); do
  kill -0 "$dpid" 2>/dev/null || break
  cansend "$iface" 321#DEADBEEF0102 2>"$tmp/cansend.err" && sent=$((sent + 1))
  sleep 0.1
done
wait "$dpid"; drc=$?
got=$(awk '{print $2, $3}' "$tmp/candump.out")
if [ "$drc" -eq 0 ] && [ "$got" = "$iface 321#DEADBEEF0102" ]; then
  pass "can-utils: cansend frame received by candump ($got)"
else
  fail "can-utils cansend -> candump" "candump rc=$drc got '$got' after $sent sends $(cat "$tmp/candump.err" "$tmp/cansend.err")"
fi

# 5. LCM publish/subscribe round trip over the local multicast route.
"$bin/lcm_roundtrip" echo 20 15000 >"$tmp/echo.out" 2>&1 &
epid=$!
"$bin/lcm_roundtrip" ping 20 15000 >"$tmp/ping.out" 2>&1; prc=$?
wait "$epid"; erc=$?
echo "# lcm: ping: $(cat "$tmp/ping.out") echo: $(cat "$tmp/echo.out")"
if [ "$prc" -eq 0 ] && [ "$erc" -eq 0 ]; then
  pass "LCM round trip of 20 messages between two processes (${LCM_DEFAULT_URL:-default URL})"
else
  fail "LCM round trip" "ping rc=$prc echo rc=$erc"
fi

# 6. the host root is read-only (chroot over 9p) while the project tree is writable.
if [ "${VM_RUN_MODE:-}" = vm ]; then
  if touch /usr/.vm_write_probe 2>/dev/null; then
    rm -f /usr/.vm_write_probe
    fail "host root is read-only inside the VM" "could create /usr/.vm_write_probe"
  else
    pass "host root is read-only inside the VM"
  fi
fi
if [ -d "$result_dir" ] && printf '%s\n' "${TEST_VM_TOKEN:-none}" >"$result_dir/guest_token.tmp" \
   && mv "$result_dir/guest_token.tmp" "$result_dir/guest_token"; then
  pass "project tree is writable ($result_dir)"
else
  fail "project tree is writable" "cannot write $result_dir/guest_token"
fi

# 7. run.sh's host mode (used where the host kernel has vcan) can only be
#    exercised where a kernel has vcan: here, inside the guest.
if [ "${VM_RUN_MODE:-}" = vm ]; then
  out=$(tools/vm/run.sh --host -- bash -c \
        'ip -d link show dev "$VCAN_IFACE" | grep -q link/can && ip route show table all | grep -q "^multicast 224.0.0.0/4 dev lo\|224.0.0.0/4 dev lo" && echo "inner:$VM_RUN_MODE:$VCAN_IFACE" && exit 42' 2>&1)
  rc=$?
  if [ "$rc" -eq 42 ] && [ "$out" = "inner:host:vcan0" ]; then
    pass "run.sh --host: private netns with vcan0 and the lo multicast route, exit status passed"
  else
    fail "run.sh --host" "rc=$rc (want 42) output '$out'"
  fi
  # auto mode picks host mode where the kernel has vcan
  out=$(tools/vm/run.sh -- bash -c 'echo "$VM_RUN_MODE"' 2>&1)
  if [ "$out" = host ]; then
    pass "run.sh auto mode chooses the host where the kernel has vcan"
  else
    fail "run.sh auto mode" "printed '$out', want 'host'"
  fi
fi

rm -rf "$tmp"
[ "$failed" -eq 0 ]
