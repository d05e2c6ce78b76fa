#!/usr/bin/env bash
# The pictures and log tables of `make demo` (hook in scripts/demo.sh, after
# the replay). Makes what its inputs allow and says what it skipped:
#   tools/viz/demo_pictures.sh [--plan-only|--logs-only] SCENE PLAN OUTDIR [HIL_DIR]
# (scripts/demo.sh calls --plan-only right after planning, so the plan's
# pictures exist even when a later step fails, and --logs-only after the replay)
#   OUTDIR/storyboard.png          SCENE + PLAN                  (storyboard.py)
#   OUTDIR/orientation_graph.png   SCENE (+ PLAN for the path)   (orientation_graph.py)
#   OUTDIR/replay.gif, OUTDIR/csv/ HIL_DIR/lcm.log               (replay_gif.py, lcmlog2csv.py)
#   OUTDIR/can_decoded.txt         HIL_DIR/candump.log           (canlog_decode.py)
# HIL_DIR: the `make hil` output directory; default: OUTDIR if it has an
# lcm.log, else build/hil/<scene>-<plan>-lockstep (tools/vm/hil.sh's default).
# Exit status: non-zero when a tool failed on inputs that exist.
set -u
cd "$(dirname "$0")/../.." || exit 2
do_plan=1; do_logs=1
case "${1:-}" in
  --plan-only) do_logs=0; shift ;;
  --logs-only) do_plan=0; shift ;;
esac
scene=${1:?usage: demo_pictures.sh SCENE PLAN OUTDIR [HIL_DIR]}
plan=${2:?usage: demo_pictures.sh SCENE PLAN OUTDIR [HIL_DIR]}
out=${3:?usage: demo_pictures.sh SCENE PLAN OUTDIR [HIL_DIR]}
hil=${4:-}
if [ -z "$hil" ]; then
  if [ -f "$out/lcm.log" ]; then hil=$out; else hil=build/hil/$(basename "${scene%.*}")-$(basename "${plan%.*}")-lockstep; fi
fi
mkdir -p "$out"
say() { echo "pictures: $*"; }
rc=0
echo "pictures: make viz (venv, Python types, libkin_viz.so, planner)"
make --no-print-directory -s viz >"$out/make-viz.log" 2>&1 || { say "make viz failed: see $out/make-viz.log"; exit 1; }
py=build/venv/bin/python
export MPLBACKEND=Agg

if [ $do_plan = 1 ]; then
if [ -f "$plan" ]; then
  $py tools/viz/storyboard.py "$scene" "$plan" -o "$out/storyboard.png" || rc=1
else
  say "no plan $plan: no storyboard"
fi
gargs=(); [ -f "$plan" ] && gargs=(--plan "$plan")
$py tools/viz/orientation_graph.py "$scene" "${gargs[@]}" -o "$out/orientation_graph.png" || rc=1
fi
[ $do_logs = 1 ] || exit $rc
if [ -f "$hil/lcm.log" ]; then
  say "LCM log $hil/lcm.log"
  $py tools/viz/lcmlog2csv.py "$hil/lcm.log" -o "$out/csv" || rc=1
  if $py - "$hil/lcm.log" <<'PYEOF'
import sys, lcm
sys.exit(0 if any(ev.channel == "SIM_JOINT_STATE" for ev in lcm.EventLog(sys.argv[1], "r")) else 1)
PYEOF
  then
    echo "pictures: replay GIF (about a minute)"
    $py tools/viz/replay_gif.py "$scene" "$hil/lcm.log" -o "$out/replay.gif" --max-frames 120 || rc=1
  else
    say "the LCM log has no SIM_JOINT_STATE (sim without --lcm?): no replay GIF"
  fi
else
  say "no LCM log at $hil/lcm.log (no replay yet): no replay GIF, no CSV"
fi
if [ -f "$hil/candump.log" ]; then
  $py tools/viz/canlog_decode.py "$hil/candump.log" --summary >"$out/can_decoded.txt" || rc=1
  say "CAN log decoded: $out/can_decoded.txt ($(wc -l <"$out/can_decoded.txt") lines)"
else
  say "no CAN log (record one with HIL_CANDUMP=1)"
fi
for f in storyboard.png orientation_graph.png replay.gif csv can_decoded.txt; do
  [ -e "$out/$f" ] && say "  $out/$f"
done
exit $rc
