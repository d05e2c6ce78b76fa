#!/bin/bash
# Pieces of the user's own (issue 17): scenes/own_parts.yaml defines U, I
# and O in `parts` beside the Soma V. It is planned (seed 1); every piece
# the scene lists has its part lines in the plan; the independent checker
# accepts the plan (collisions against the parts' cells) and rejects it
# when the scene gives O a fifth cell; the real sim and
# executive replay it natively in lockstep (tools/dev/replay_local.py) and
# the sim report passes the assembly verdict (tools/pylib/assembly_verdict.py:
# every piece within 2 mm / 2 deg of its goal, no blow-up), with no
# unplanned contact. Then the same seed gives the same plan, byte for byte.
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
OUT=${BUILD:-build}/test-logs/own_parts
rm -rf "$OUT" && mkdir -p "$OUT"
scene=scenes/own_parts.yaml plan=$OUT/own_parts.wpf

if ! "$BIN/planner" "$scene" -o "$plan" --seed 1 >"$OUT/plan.log" 2>&1; then
  nok "planner failed on $scene: $(tail -n 1 "$OUT/plan.log")"
  exit 1
fi
ok "planned $scene: $(grep -o '[0-9]* stages, [0-9]* re-grasps' "$OUT/plan.log" | tail -n 1)"

# The pieces the scene file lists (read from the file, not from the plan).
want=$(sed -n 's/^  - piece: \([A-Z]\)$/\1/p' "$scene" | sort | tr -d '\n')
got=$(awk '$1 == "part" {print $2}' "$plan" | sort -u | tr -d '\n')
[ -n "$want" ] && [ "$want" = "$got" ] && ok "the plan declares poses of the scene's pieces $want" ||
  nok "plan pieces '$got', scene pieces '$want'"

if "$BIN/plan_check" "$scene" "$plan" --quiet >"$OUT/check.log" 2>&1; then
  ok "plan_check accepts the plan"
else
  nok "plan_check: $(grep -m1 'not ok' "$OUT/check.log")"
fi

# The checker takes the cells from the scene: against a scene whose O has
# one cell more on top, the same plan must fail (and name piece O).
sed 's/{name: O, cells: \[\[0, 0, 0\], \[1, 0, 0\], \[0, 1, 0\], \[1, 1, 0\]\]}/{name: O, cells: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [1, 1, 1]]}/' \
  "$scene" >"$OUT/o5.yaml"
if cmp -s "$scene" "$OUT/o5.yaml"; then
  nok "could not make the five-cell O scene (the O line of $scene changed?)"
elif "$BIN/plan_check" "$OUT/o5.yaml" "$plan" --quiet >"$OUT/o5.check.log" 2>&1; then
  nok "plan_check accepted the plan against a five-cell O"
elif grep -q '^not ok .*piece O' "$OUT/o5.check.log"; then
  ok "plan_check rejects the plan against a five-cell O: $(grep -m1 -o 'segment.*' "$OUT/o5.check.log")"
else
  nok "plan_check rejected the five-cell O for another reason: $(grep -m1 'not ok' "$OUT/o5.check.log")"
fi

timeout 600 python3 tools/dev/replay_local.py "$scene" "$plan" --out "$OUT/replay" --no-html >"$OUT/replay.log" 2>&1
if [ "$(sed -n 's/^executive=//p' "$OUT/replay/status" 2>/dev/null)" = 0 ] && [ -f "$OUT/replay/report.json" ]; then
  if why=$(python3 - "$OUT/replay/report.json" "$want" <<'PY'
import json, os, sys
sys.path.insert(0, os.path.join(os.getcwd(), "tools", "pylib"))
import assembly_verdict as V
r = json.load(open(sys.argv[1]))
bad = []
v = V.report_verdict(r)
if v: bad.append(v)
names = "".join(sorted(p.get("piece", "?") for p in r.get("pieces", [])))
if names != sys.argv[2]: bad.append("report pieces %s, scene pieces %s" % (names, sys.argv[2]))
for k in ("unplanned_contacts", "unplanned_robot_contacts", "unplanned_piece_motions"):
    if r.get(k, 1) != 0: bad.append("%s %s" % (k, r.get(k)))
if bad:
    print("; ".join(bad)); sys.exit(1)
print("every piece within %s: max %.3g mm / %.3g deg" % (V.bound_text(), 1e3 * r["max_position_error_m"],
                                                         r["max_orientation_error_deg"]))
PY
  ); then ok "replayed in physics, executive DONE, $why"
  else nok "replayed, but $why"; fi
else
  nok "replay failed: $(tail -n 2 "$OUT/replay/executive.log" 2>/dev/null | head -n 1)"
fi

if "$BIN/planner" "$scene" -o "$OUT/again.wpf" --seed 1 >"$OUT/again.log" 2>&1 && cmp -s "$plan" "$OUT/again.wpf"; then
  ok "seed 1 again: the same plan, byte for byte"
else
  nok "seed 1 again: a different plan (or the planner failed)"
fi
tap_exit
