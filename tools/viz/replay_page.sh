#!/usr/bin/env bash
# The interactive replay page of a run (tools/viz/replay_html.py), for the
# harnesses that make runs: tools/vm/hil.sh, tools/dev/replay_local.py
# --lcm-log, tools/viz/demo_pictures.sh.
#   tools/viz/replay_page.sh SCENE PLAN DIR [OUT.html]
# reads PLAN and whichever of DIR/lcm.log and DIR/report.json exist, writes
# OUT.html (default DIR/replay.html); DIR "-": the plan alone (OUT.html
# needed). It never builds (`make viz` does) and
# never fails the run that called it: without its prerequisites it says so
# and exits 0; exit 1 only when the page maker failed on inputs that exist.
set -u
cd "$(dirname "$0")/../.." || exit 1
scene=${1:?usage: replay_page.sh SCENE PLAN DIR [OUT.html]}
plan=${2:?usage: replay_page.sh SCENE PLAN DIR [OUT.html]}
dir=${3:?usage: replay_page.sh SCENE PLAN DIR [OUT.html]}
out=${4:-$dir/replay.html}
b=${BUILD:-build}
for f in build/venv/bin/python "$b/lib/libkin_viz.so" "$b/gen/python/ur5e_msgs/__init__.py" \
         "$b/viz/npm/node_modules/three/build/three.module.min.js"; do
  [ -e "$f" ] || { echo "replay page: skipped, $f missing (make viz)"; exit 0; }
done
[ -f "$plan" ] || { echo "replay page: skipped, no plan $plan"; exit 0; }
inputs=()
[ "$dir" = - ] && [ -z "${4:-}" ] && { echo "replay page: DIR - needs OUT.html"; exit 1; }
if [ "$dir" != - ]; then for f in "$dir/lcm.log" "$dir/report.json"; do [ -s "$f" ] && inputs+=("$f"); done; fi
build/venv/bin/python tools/viz/replay_html.py "$plan" "${inputs[@]}" --scene "$scene" -o "$out" ||
  { echo "replay page: replay_html.py failed"; exit 1; }
