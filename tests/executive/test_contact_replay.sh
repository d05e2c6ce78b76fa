#!/usr/bin/env bash
# Contact detection in native lockstep replays (tools/dev/replay_local.py,
# the real sim and executive): formation 1 seed 1 planned here, then
#   clean     the scene as planned: DONE, no CONTACT fault;
#   box       a box over L's goal that the plan does not know (an obstacle
#             in the arm's path), at speed scale 0.25: the first fault is
#             CONTACT; at full speed the rigid block may reach the 5 mm
#             tracking bound within one 40 ms effort window first
#             (TRACKING_ERROR), either fault holds the arm;
#   pushed    an A standing beside L's start where the plan does not know
#             it (a neighbour the fingers push in the transfer): CONTACT;
#   perturbed the pieces' starts 6 mm / 5 deg off (sim --perturb-starts):
#             V is set down on a displaced L and pushes it: CONTACT;
#   dupreorder the clean replay through build/bin/canfault duplicating and
#             reordering 10 % of the frames each way (the faults test's
#             dupreorder case, natively): DONE, no fault (a copied SYNC
#             once ran an extra sim tick and tripped CONTACT);
#   no efforts build/bench/servo_peer in the sim's place (an ideal servo,
#             no EFF frames): DONE, no fault, and the executive says that
#             contact detection is off.
# (executive/README.md "Contact detection"; the rates: bench/RESULTS.md.)
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
build=${BUILD:-build}
out=$build/tests/contact_replay
rm -rf "$out" && mkdir -p "$out"
fail=0
plan=$out/f1_s1.wpf
if ! "$build/bin/planner" scenes/formation1.yaml -o "$plan" --seed 1 >"$out/planner.log" 2>&1; then
  echo "not ok - formation 1 seed 1 planned: $(tail -n 1 "$out/planner.log")"; exit 1
fi
# formation 1 with one addition in the sim's scene only
python3 - "$out" <<'PY'
import sys
out = sys.argv[1]
s = open("scenes/formation1.yaml").read()
box = s.replace("pieces:\n", "obstacles:\n  - {name: box_in_path, xyz: [0.42, 0.0, 0.20], rpy: [0, 0, 0], size: [0.06, 0.06, 0.04]}\npieces:\n", 1)
open(out + "/box.yaml", "w").write(box)
pushed = s.replace("sequence: [L, V, T, P]", """  - piece: A
    start: {xyz: [0.36, 0.24, 0.015], rpy: [0, 0, 0]}
    goal:  {xyz: [0.75, -0.45, 0.015], rpy: [0, 0, 0]}
sequence: [L, V, T, P, A]""")
open(out + "/pushed.yaml", "w").write(pushed)
PY
replay() {  # NAME SCENE [SIM ARGS...]: exit status of the replay; logs in $out/NAME ($exec_args: executive args)
  local name=$1 scene=$2; shift 2
  local extra=()
  for a in "$@"; do extra+=("--sim-arg=$a"); done
  for a in ${exec_args:-}; do extra+=("--exec-arg=$a"); done
  BUILD="$build" timeout 600 python3 tools/dev/replay_local.py "$scene" "$plan" --out "$out/$name" --no-html \
    "${extra[@]}" >"$out/$name.log" 2>&1
}
first_fault() { grep -m1 'executive: FAULT' "$out/$1/executive.log" || true; }

replay clean scenes/formation1.yaml; rc=$?
if [ $rc -eq 0 ] && grep -q 'executive: DONE' "$out/clean/executive.log" && [ -z "$(first_fault clean)" ]; then
  echo "ok - clean replay: DONE, no contact fault ($(grep -o 'one sample and sustained.*' "$out/clean/executive.log"))"
else
  echo "not ok - clean replay: DONE, no contact fault: rc $rc; $(first_fault clean) $(tail -n 1 "$out/clean.log")"; fail=1
fi
replay box_full "$out/box.yaml"; rc=$?
f=$(first_fault box_full)
if [ $rc -ne 0 ] && [[ "$f" == *"FAULT: contact: joint"* || "$f" == *"tracking error"* ]]; then
  echo "ok - box at full speed: the first fault is CONTACT or TRACKING_ERROR: ${f#executive: FAULT: }"
else
  echo "not ok - box at full speed: the first fault is CONTACT or TRACKING_ERROR: rc $rc; first fault: ${f:-none}"; fail=1
fi
for c in "box $out/box.yaml" "pushed $out/pushed.yaml" "perturbed scenes/formation1.yaml --perturb-starts 6 5 --seed 1"; do
  set -- $c
  name=$1; shift
  exec_args=""; [ "$name" = box ] && exec_args="--speed-scale 0.25"
  replay "$name" "$@"; rc=$?
  f=$(first_fault "$name")
  if [ $rc -ne 0 ] && [[ "$f" == *"FAULT: contact: joint"* ]]; then
    echo "ok - $name: the first fault is CONTACT: ${f#executive: FAULT: }"
  else
    echo "not ok - $name: the first fault is CONTACT: rc $rc; first fault: ${f:-none}"; fail=1
  fi
done
BUILD="$build" timeout 600 python3 tools/dev/replay_local.py scenes/formation1.yaml "$plan" --out "$out/dupreorder" \
  --no-html --canfault "--dup 10 --reorder 10 --seed 13" >"$out/dupreorder.log" 2>&1; rc=$?
dups=$(grep -o '"duplicate_syncs": [0-9]*' "$out/dupreorder/report.json" 2>/dev/null || true)
if [ $rc -eq 0 ] && grep -q 'executive: DONE' "$out/dupreorder/executive.log" && [ -z "$(first_fault dupreorder)" ] &&
   [ -n "$dups" ] && [ "${dups##* }" -gt 0 ]; then
  echo "ok - dupreorder (canfault --dup 10 --reorder 10): DONE, no fault; sim $dups ($(grep -o 'one sample and sustained.*' "$out/dupreorder/executive.log"))"
else
  echo "not ok - dupreorder: DONE, no fault, copied SYNCs seen: rc $rc; ${dups:-no duplicate_syncs}; $(first_fault dupreorder) $(tail -n 1 "$out/dupreorder.log")"; fail=1
fi
BUILD="$build" timeout 600 python3 tools/dev/replay_local.py scenes/formation1.yaml "$plan" --out "$out/peer" --no-html \
  --no-verify --peer "$build/bench/servo_peer" >"$out/peer.log" 2>&1; rc=$?
said=$(grep -m1 'contact detection OFF: the arm node sent no joint efforts' "$out/peer/executive.log" || true)
if [ $rc -eq 0 ] && grep -q 'executive: DONE' "$out/peer/executive.log" && [ -z "$(first_fault peer)" ] && [ -n "$said" ]; then
  echo "ok - no efforts (servo_peer): DONE, no fault, said: ${said#executive: }"
else
  echo "not ok - no efforts (servo_peer): DONE, no fault, detection said off: rc $rc; $(first_fault peer); said: ${said:-nothing}"
  fail=1
fi
exit $fail
