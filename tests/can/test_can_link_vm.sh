#!/usr/bin/env bash
# tests/can/test_can_link on a real vcan interface (tools/vm/run.sh: in the VM
# where the host kernel has no CAN): the CAN_RAW path of msgs/can/can_link
# (socket, SIOCGIFINDEX, SO_RCVBUFFORCE, SO_RXQ_OVFL, bind) and its drop
# counter under an overrun. One short VM boot; the guest's TAP lines pass
# straight through, and the real-interface case must be among them.
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
build=${BUILD:-build}
bin=$build/bin/tests/can/test_can_link
[ -x "$bin" ] || { echo "not ok - test_can_link built: $bin missing"; exit 1; }
out=$(tools/vm/run.sh --timeout 240 --env BUILD="$build" -- \
  bash -c 'CAN_LINK_TEST_IFACE="$VCAN_IFACE" "$1"' _ "$bin" 2>&1)
rc=$?
printf '%s\n' "$out" | grep -E '^(ok|not ok|#) '
if ! printf '%s\n' "$out" | grep -q '^ok - can_link: CAN_RAW on a real interface'; then
  echo "not ok - the real-interface case ran and passed in the guest: rc $rc; output tail:"
  printf '%s\n' "$out" | tail -5 | sed 's/^/#   /'
  exit 1
fi
[ "$rc" -eq 0 ] || { echo "not ok - test_can_link in the guest exited $rc"; exit 1; }
