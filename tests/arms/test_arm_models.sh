#!/bin/bash
# Every UR e-Series arm (issue 17): for each non-UR5e model, its bundled
# formation (scenes/MODEL_formation1.yaml) is planned (seed 1), the plan's
# robot line is the scene's model, the independent checker accepts it, and
# the real sim and executive replay it natively in lockstep
# (tools/dev/replay_local.py): executive DONE (0), no unplanned contact, every
# piece within 2 mm / 2 deg. The UR5e's formations are replayed by the other
# tests. Then the executive's refusal: the UR10e plan against a sim that
# simulates the UR5e (formation1.yaml) ends in a fault naming both models,
# before start-up (no motion), exit 1.
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
OUT=${BUILD:-build}/test-logs/arm_models
rm -rf "$OUT" && mkdir -p "$OUT"

verdict() {   # REPORT: the sim report's final errors within 2 mm / 2 deg, no unplanned contact
  python3 - "$1" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
bad = []
if r.get("unplanned_robot_contacts", 1) != 0: bad.append("unplanned robot contacts %s" % r.get("unplanned_robot_contacts"))
if r.get("unplanned_piece_motions", 1) != 0: bad.append("unplanned piece motions %s" % r.get("unplanned_piece_motions"))
if not (r.get("max_position_error_m", 1) <= 0.002): bad.append("position error %s m" % r.get("max_position_error_m"))
if not (r.get("max_orientation_error_deg", 99) <= 2.0): bad.append("orientation error %s deg" % r.get("max_orientation_error_deg"))
print("; ".join(bad) if bad else "max %.3g mm / %.3g deg" % (1e3 * r["max_position_error_m"], r["max_orientation_error_deg"]))
sys.exit(1 if bad else 0)
PY
}

for m in ur3e ur10e ur16e; do
  scene=scenes/${m}_formation1.yaml plan=$OUT/$m.wpf
  if ! "$BIN/planner" "$scene" -o "$plan" --seed 1 >"$OUT/$m.plan.log" 2>&1; then
    nok "$m: planner failed on $scene: $(tail -n 1 "$OUT/$m.plan.log")"; continue
  fi
  robot=$(awk '$1 == "robot" {print $2; exit}' "$plan")
  [ "$robot" = "$m" ] && ok "$m: the plan's robot line is the scene's model" || nok "$m: plan robot '$robot'"
  if "$BIN/plan_check" "$scene" "$plan" --quiet >"$OUT/$m.check.log" 2>&1; then
    ok "$m: plan_check accepts the plan"
  else
    nok "$m: plan_check: $(grep -m1 'not ok' "$OUT/$m.check.log")"
  fi
  timeout 600 python3 tools/dev/replay_local.py "$scene" "$plan" --out "$OUT/$m" --no-html >"$OUT/$m.replay.log" 2>&1
  if [ "$(sed -n 's/^executive=//p' "$OUT/$m/status")" = 0 ] && [ -f "$OUT/$m/report.json" ]; then
    if why=$(verdict "$OUT/$m/report.json"); then ok "$m: replayed in physics, executive DONE, $why"
    else nok "$m: replayed, but $why"; fi
  else
    nok "$m: replay failed: $(tail -n 2 "$OUT/$m/executive.log" | head -n 1)"
  fi
done

# The refusal: the UR10e plan, the sim simulating the UR5e of formation1.yaml.
if [ -f "$OUT/ur10e.wpf" ]; then
  timeout 120 python3 tools/dev/replay_local.py scenes/formation1.yaml "$OUT/ur10e.wpf" --out "$OUT/mismatch" --no-html \
    >"$OUT/mismatch.replay.log" 2>&1
  rc=$(sed -n 's/^executive=//p' "$OUT/mismatch/status")
  log=$OUT/mismatch/executive.log
  if [ "$rc" = 1 ] && grep -q "arm model mismatch: the plan is for a ur10e but the arm node reports a ur5e" "$log"; then
    ok "mismatch: executive exit 1 naming both models"
  else
    nok "mismatch: executive exit '$rc', log: $(grep -m1 -i 'fault' "$log")"
  fi
  if grep -q "FAULT before start-up" "$log" && ! grep -q "NMT START\|RUNNING" "$log"; then
    ok "mismatch: refused before start-up (no motion)"
  else
    nok "mismatch: the executive started before refusing"
  fi
else
  nok "mismatch: no UR10e plan to refuse"
fi
tap_exit
