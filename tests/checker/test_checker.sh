#!/usr/bin/env bash
# The independent plan checker must accept a real plan and reject each of a
# set of broken variants of it (so it can fail). The plan comes from the
# planner at test time (formation3, seed 1).
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
# build dir from the Makefile (BUILD, build-san under SAN=1), default build
build=${BUILD:-build}
chk="$build/bin/plan_check --quiet"
scene=scenes/formation3.yaml
dir=$build/tests/checker
mkdir -p "$dir"

if ! "$build/bin/planner" "$scene" -o "$dir/good.wpf" --seed 1 --time-limit 60 2>"$dir/planner.log"; then
  nok "planner produced a plan for $scene (see $dir/planner.log)"; exit 1
fi
if out=$($chk "$scene" "$dir/good.wpf" 2>&1); then ok "checker accepts the planner's plan: ${out#ok - }"
else nok "checker accepts the planner's plan: $out"; fi

# mutate FILE-OUT NAME PYTHON-EXPR-ON-LINES EXPECTED-SUBSTRING
mutate() {
  local name=$1 code=$2 expect=$3 f="$dir/$1.wpf"
  python3 - "$dir/good.wpf" "$f" "$code" <<'PY'
import sys
src, dst, code = sys.argv[1], sys.argv[2], sys.argv[3]
L = open(src).read().split('\n')
exec(code)
open(dst, 'w').write('\n'.join(L))
PY
  local out rc
  out=$($chk "$scene" "$f" 2>&1); rc=$?
  if [ $rc -ne 0 ] && grep -q -- "$expect" <<<"$out"; then ok "rejects $name ($expect)"
  else nok "rejects $name: rc=$rc, wanted '$expect', got: $(head -c 300 <<<"$out")"; fi
}

# a joint waypoint that swings the upper arm down into the table
mutate into_table '
i = next(k for k, l in enumerate(L) if l == "joint")
q = L[i + 1].split(); q[1] = "3.0"; q[2] = "0.6"; q[3] = "0"; L[i + 1] = " ".join(q)' "collides with table"
# the first place event removed: the next pick finds a piece still held
mutate no_place '
i = next(k for k, l in enumerate(L) if l.startswith("event place")); del L[i]' "still held"
# the first place event and the opening after it removed
mutate no_place_no_open '
i = next(k for k, l in enumerate(L) if l.startswith("event place")); del L[i]
j = next(k for k in range(len(L)) if L[k].startswith("event pick") and k > i); del L[j]' "pick"
# the first pick closes too wide to hold the piece
mutate wide_grip '
i = next(k for k, l in enumerate(L) if l.startswith("event pick"))
L[i - 1] = "grip 0.1 0"' "does not close"
# the first pick closes exactly to the piece's width: no squeeze, no grip force
mutate no_squeeze '
i = next(k for k, l in enumerate(L) if l.startswith("event pick"))
g = L[i - 1].split(); L[i - 1] = "grip %.6f %s" % (float(g[1]) + 0.004, g[2])' "does not close"
# a declared goal moved by 1 cm: no longer the scene goal
mutate moved_goal '
i = max(k for k, l in enumerate(L) if l.startswith("part T "))
p = L[i].split(); p[3] = "%.6f" % (float(p[3]) + 0.01); L[i] = " ".join(p)' "differs from the scene"
# a pick of a piece that is not where the pick says (wrong pose index)
mutate wrong_pick '
i = next(k for k, l in enumerate(L) if l.startswith("event pick"))
p = L[i].split(); L[i] = " ".join(p[:3] + ["1"])' "not at the pose"
# the release line removed: the hand opens above each pose, which the
# checker then no longer expects (the plan must say where it releases)
mutate no_release '
i = next(k for k, l in enumerate(L) if l.startswith("release ")); del L[i]' "away from pose"
# a release line that says the hand opens 1 mm higher than it does
mutate wrong_release '
i = next(k for k, l in enumerate(L) if l.startswith("release "))
L[i] = "release %.6f" % (float(L[i].split()[1]) + 0.001)' "away from pose"
# a truncated plan
mutate truncated '
L[:] = L[: len(L) // 2]' ""
# issue 14: main's plan for vr_moved_3006 carried B in a transit with its bottom level with the
# structure's top (gap 0); in physics it dragged V, T and P 25 mm and blew up. The regression
# case's plan.wpf is the planner's plan since (kept clear), replayed by tests/regress.
wreck=tests/regress/cases/vr_moved_3006
out=$($chk "$wreck/scene.yaml" "$wreck/plan_wrecked.wpf" 2>&1); rc=$?
if [ $rc -ne 0 ] && grep -q -- "held piece B (transit gap" <<<"$out"; then ok "rejects a transit that skims a placed piece"
else nok "rejects a transit that skims a placed piece: rc=$rc, got: $(head -c 300 <<<"$out")"; fi
if out=$($chk "$wreck/scene.yaml" "$wreck/plan.wpf" 2>&1); then ok "accepts the replanned vr_moved_3006"
else nok "accepts the replanned vr_moved_3006: $out"; fi
# The opening the executive runs during a joint path (formation 2 seed 16,
# release height 0.5 mm): the plan from before the planner checked every
# width along it must be rejected; the planner's plan now waits for that
# opening (openings_waited) and is accepted.
case=tests/regress/cases/formation2_s16
out=$($chk "$case/scene.yaml" "$case/plan_wrecked.wpf" 2>&1); rc=$?
if [ $rc -ne 0 ] && grep -q -- "runs during this joint segment, and at opening" <<<"$out"; then
  ok "rejects a joint path the fingers sweep through a piece while the hand opens"
else nok "rejects a joint path the fingers sweep through a piece while the hand opens" "rc=$rc, got: $(head -c 300 <<<"$out")"; fi
if "$build/bin/planner" "$case/scene.yaml" -o "$dir/f2s16.wpf" --seed 16 --stats-json "$dir/f2s16.json" \
     2>"$dir/f2s16.log" && grep -q '"openings_waited": [1-9]' "$dir/f2s16.json" &&
   out=$($chk "$case/scene.yaml" "$dir/f2s16.wpf" 2>&1); then
  ok "the planner waits for that opening and the checker accepts its plan"
else nok "the planner waits for that opening and the checker accepts its plan" "$(tail -n 1 "$dir/f2s16.log") $(grep -o '"openings_waited": [0-9]*' "$dir/f2s16.json") $out"; fi
tap_exit
