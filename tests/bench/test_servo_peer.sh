#!/usr/bin/env bash
# TAP: build/bench/servo_peer (tests/bench/test_servo_peer.py, with the venv's cantools).
set -u
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
py=$repo/build/venv/bin/python
[ -x "$py" ] || { echo "not ok - servo_peer: $py missing (tools/venv.sh)"; exit 1; }
exec "$py" "$repo/tests/bench/test_servo_peer.py"
