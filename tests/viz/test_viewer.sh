#!/usr/bin/env bash
# tests/viz: the replay page in headless Chromium (see test_viewer.py), run
# inside a private network namespace with only a loopback: nothing it does
# can reach a network, and the test fails on any request it sees anyway.
set -u
cd "$(dirname "$0")/../.."
b=${BUILD:-build}
for f in build/venv/bin/python "$b/gen/python/ur5e_msgs/__init__.py" "$b/lib/libkin_viz.so" \
         "$b/viz/npm/node_modules/three/build/three.module.min.js" /usr/bin/chromium; do
  [ -e "$f" ] || { echo "not ok - prerequisites: $f missing (make viz, make deps)"; exit 1; }
done
exec unshare -n -- bash -c 'ip link set lo up && exec build/venv/bin/python tests/viz/test_viewer.py'
