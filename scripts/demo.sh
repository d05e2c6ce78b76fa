#!/usr/bin/env bash
# make demo: the main job, end to end, on whatever this tree already has.
# Steps that are not built yet are reported as such, never faked.
set -euo pipefail
cd "$(dirname "$0")/.."
out=build/demo
mkdir -p "$out"
# The summary lists the pictures it finds here: none of an earlier run.
rm -f "$out"/*.png "$out"/*.gif "$out"/*.mp4
scene=${SCENE:-scenes/formation1.yaml}
step() { printf '\n== %s\n' "$*"; }

step "scene: $scene"
if [ ! -f "$scene" ]; then echo "no such scene: $scene" >&2; exit 2; fi

if [ -x build/bin/planner ]; then
  step "plan: build/bin/planner $scene -o $out/plan.wpf --seed 1"
  build/bin/planner "$scene" -o "$out/plan.wpf" --seed 1 2> >(tee "$out/planner.log" >&2)
else
  step "plan: the planner is not built yet (issue 4); stopping here"
  exit 0
fi

# Pictures of the plan (tools/viz/README.md), before anything can stop the demo.
if [ -f tools/viz/demo_pictures.sh ]; then
  step "pictures of the plan: tools/viz/demo_pictures.sh --plan-only"
  bash tools/viz/demo_pictures.sh --plan-only "$scene" "$out/plan.wpf" "$out" || echo "pictures: a tool failed (see above)"
fi

if [ -x build/bin/executive ]; then
  step "check: build/bin/executive --check $out/plan.wpf"
  build/bin/executive --check "$out/plan.wpf"
fi

if [ -x build/bin/sim ] && [ -x tools/vm/hil.sh ]; then
  step "replay over vcan (lockstep): tools/vm/hil.sh"
  # a failed replay still gets its pictures below; the demo's status stays non-zero
  # Several minutes in the VM: say where the replay is every 20 s (from the
  # tail of the LCM log the harness writes into the shared folder).
  rm -rf "$out/hil"
  ( t0=$SECONDS; py=build/venv/bin/python; [ -x "$py" ] || py=python3
    while sleep 20; do
      where=$([ -f "$out/hil/lcm.log" ] && "$py" tools/viz/replay_progress.py "$out/hil/lcm.log" 2>/dev/null || echo "starting")
      echo "replay: $((SECONDS - t0)) s: $where"
    done ) &
  progress_pid=$!
  SCENE="$scene" PLAN="$out/plan.wpf" HIL_OUT="$out/hil" bash tools/vm/hil.sh || replay_rc=$?
  kill "$progress_pid" 2>/dev/null; wait "$progress_pid" 2>/dev/null || true
else
  step "replay: the sim or the vcan harness is not built yet (issue 3)"
fi

# Pictures and tables of the replay's logs (tools/viz/README.md).
if [ -f tools/viz/demo_pictures.sh ]; then
  step "pictures and logs of the replay: tools/viz/demo_pictures.sh --logs-only"
  bash tools/viz/demo_pictures.sh --logs-only "$scene" "$out/plan.wpf" "$out" "$out/hil" || echo "pictures: a tool failed (see above)"
fi
step "summary"
python3 tools/viz/demo_summary.py --plan "$out/plan.wpf" --planner-log "$out/planner.log" \
  --report "$out/hil/report.json" --executive-log "$out/hil/executive.log" --outputs "$out" || true
if [ -n "${replay_rc:-}" ]; then echo "replay failed (exit $replay_rc)" >&2; exit "$replay_rc"; fi
if [ -f "$out/hil/report.json" ] && ! python3 tests/hil/check_report.py "$out/hil/report.json" "demo replay" >"$out/check.log"; then
  grep '^not ok' "$out/check.log" >&2; exit 1
fi
