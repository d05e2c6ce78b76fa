#!/usr/bin/env bash
# The two tools make demo adds on top of the viz tools, on inputs this test
# writes itself (expected values come from those inputs, not from the tools):
#   tools/viz/demo_summary.py    the closing table (grasps per piece from the
#                                plan's pick events, errors from the report)
#   tools/viz/replay_progress.py the progress line from a growing LCM log's tail
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
B=${BUILD:-build}
py=build/venv/bin/python   # the venv is always build/venv (tools/venv.sh), also under SAN=1
[ -x "$py" ] || py=python3
tmp=$(mktemp -d /tmp/demo_tools.XXXXXX)
trap 'rm -rf "$tmp"' EXIT

# --- demo_summary.py: piece L picked twice (one re-grasp), V once.
cat >"$tmp/plan.wpf" <<'P'
wpf 1
event pick L 0
event place L 1
event pick V 0
event place V 1
event pick L 1
event place L 2
P
echo "planner: planned demo with paper in 0.321 s (task 0.010 s): 3 stages, 1 re-grasps, 9 segments" >"$tmp/planner.log"
cat >"$tmp/report.json" <<'R'
{"sim_time_s": 12.5, "wall_time_s": 40.25, "max_position_error_m": 0.001234, "max_orientation_error_deg": 0.5,
 "unplanned_contacts": 3,
 "pieces": [{"piece": "L", "position_error_m": 0.001234, "orientation_error_deg": 0.5},
            {"piece": "V", "position_error_m": 0.0004, "orientation_error_deg": 0.25}]}
R
echo "executive: final state DONE; ticks 10" >"$tmp/exec.log"
out=$(python3 tools/viz/demo_summary.py --plan "$tmp/plan.wpf" --planner-log "$tmp/planner.log" \
      --report "$tmp/report.json" --executive-log "$tmp/exec.log" 2>&1); rc=$?
[ $rc -eq 0 ] && ok "demo_summary exits 0" || nok "demo_summary exits 0" "exit $rc: $out"
row() { echo "$out" | awk -v p="$1" '$1 == p { $1 = $1; print }'; }
[ "$(row L)" = "L 2 1 1.23 0.50" ] && ok "summary row L: 2 grasps, 1 re-grasp, 1.23 mm, 0.50 deg" || nok "summary row L" "'$(row L)'"
[ "$(row V)" = "V 1 0 0.40 0.25" ] && ok "summary row V: 1 grasp, 0 re-grasps, 0.40 mm, 0.25 deg" || nok "summary row V" "'$(row V)'"
echo "$out" | grep -q "^planning: 0.321 s (paper algorithm), 3 stages, 1 re-grasps" && ok "summary planning line" || nok "summary planning line" "$out"
echo "$out" | grep -q "unplanned contacts 3" && ok "summary unplanned contacts" || nok "summary unplanned contacts" "$out"
echo "$out" | grep -q "^replay: executive DONE" && ok "summary executive state" || nok "summary executive state" "$out"
out=$(python3 tools/viz/demo_summary.py --plan "$tmp/plan.wpf" --planner-log "$tmp/planner.log" --report "$tmp/none.json" 2>&1)
echo "$out" | grep -q "^replay: no sim report" && [ "$(row L)" = "L 2 1 - -" ] && ok "missing report: said so, no numbers made up" \
  || nok "missing report: said so" "$out"
python3 tools/viz/demo_summary.py --plan "$tmp/absent.wpf" --planner-log "$tmp/planner.log" >/dev/null 2>&1
[ $? -eq 2 ] && ok "unreadable plan: exit 2" || nok "unreadable plan: exit 2" "other exit"

# --- replay_progress.py: a log with two EXEC_STATUS events, the second one
# cut short as if lcm-logger were still writing it.
if "$py" -c "import lcm" 2>/dev/null; then
  "$py" - "$tmp/lcm.log" <<'PY'
import os, sys
sys.path.insert(0, "tools/viz")
import vizlib
import lcm
from ur5e_msgs import executive_status_t
log = lcm.EventLog(sys.argv[1], "w", overwrite=True)
for seg, prog in ((2, 0.25), (6, 0.75)):
    m = executive_status_t()
    m.state = executive_status_t.STATE_RUNNING
    m.segment_index, m.segment_count = seg, 10
    m.segment_kind = executive_status_t.SEGMENT_LINE
    m.plan_progress = prog
    log.write_event(0, vizlib.CHANNELS.EXEC_STATUS, m.encode())
    log.write_event(0, "OTHER", b"\xed\xa1\xda\x01 not an event")
log.close()
# cut the last EXEC_STATUS event in half
data = open(sys.argv[1], "rb").read()
last = data.rfind(vizlib.CHANNELS.EXEC_STATUS.encode())
open(sys.argv[1] + ".cut", "wb").write(data[:last + 30])
PY
  got=$("$py" tools/viz/replay_progress.py "$tmp/lcm.log" 2>&1)
  [ "$got" = "RUNNING segment 7/10 (LINE), plan 75 %" ] && ok "progress from the last status" || nok "progress from the last status" "'$got'"
  got=$("$py" tools/viz/replay_progress.py "$tmp/lcm.log.cut" 2>&1)
  [ "$got" = "RUNNING segment 3/10 (LINE), plan 25 %" ] && ok "progress skips an event still being written" || nok "progress skips a cut event" "'$got'"
  : >"$tmp/empty.log"
  got=$("$py" tools/viz/replay_progress.py "$tmp/empty.log" 2>&1)
  [ "$got" = "no status yet" ] && ok "progress on an empty log" || nok "progress on an empty log" "'$got'"
else
  nok "replay_progress" "the lcm Python module is missing from $py (tools/venv.sh)"
fi
tap_exit
