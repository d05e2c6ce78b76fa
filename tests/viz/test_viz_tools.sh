#!/usr/bin/env bash
# tests/viz: the Python tools on small real inputs (see test_viz_tools.py).
set -u
cd "$(dirname "$0")/../.."
b=${BUILD:-build}
for f in build/venv/bin/python "$b/gen/python/ur5e_msgs/__init__.py" "$b/lib/libkin_viz.so" "$b/bin/planner"; do
  [ -e "$f" ] || { echo "not ok - prerequisites: $f missing (make viz)"; exit 1; }
done
MPLBACKEND=Agg exec build/venv/bin/python tests/viz/test_viz_tools.py
