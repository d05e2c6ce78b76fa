#!/usr/bin/env bash
# Observations in the loop (executive/observe.h) in real replays: the real
# sim and executive natively with LCM in a private network namespace
# (tools/dev/replay_local.py --lcm-netns, ttl=0), the one-piece plan with a
# `tolerance 0.005 0.0873` line (5 mm / 5 deg: the hand meets nothing but the
# piece and the table there). The piece's start is moved along x, the pads'
# axis, which the parallel grip does not centre:
#  - 4 mm, observations on: the pick and the place are corrected, DONE, the
#    assembly verified within 2 mm (and the sim's report agrees);
#  - 4 mm, --observe off: the plan runs as planned, the piece ends about 4 mm
#    off its goal, exit 4;
#  - 7 mm: beyond the bound, fault OBSERVATION before the grasp, naming the
#    piece and its offset, and nothing touched;
#  - the camera noise (sim --obs-noise 0.5 0.5): in the report, and the 4 mm
#    run still assembles;
#  - the plan without its tolerance line: corrections off, said so.
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
build=${BUILD:-build}
out=$build/tests/executive/observe
rm -rf "$out" && mkdir -p "$out"
plain=$out/one_piece.wpf plan=$out/one_piece_tol.wpf
"$build/tests/hil/make_one_piece_plan" tests/hil/one_piece.yaml "$plain" 2>"$out/plangen.log" ||
  { nok "one-piece plan made" "$(cat "$out/plangen.log")"; exit 1; }
sed 's/^home .*/&\ntolerance 0.005 0.0872664626/' "$plain" >"$plan"
"$build/bin/executive" --check "$plan" >"$out/check.log" 2>&1 ||
  { nok "the plan with a tolerance line is valid" "$(cat "$out/check.log")"; exit 1; }
for mm in 4 7; do
  sed "s/start: {xyz: \[0.40, -0.25, 0.015\]/start: {xyz: [0.40$mm, -0.25, 0.015]/" tests/hil/one_piece.yaml \
    >"$out/moved$mm.yaml"
  grep -q "0.40$mm, -0.25" "$out/moved$mm.yaml" || { nok "moved scene made" "the start line was not found"; exit 1; }
done

replay() {   # NAME SCENE PLAN [replay_local args...]: exit status in $rc, executive log in $log
  local name=$1 scene=$2 p=$3; shift 3
  BUILD="$build" timeout 300 python3 tools/dev/replay_local.py "$scene" "$p" --out "$out/$name" --lcm-netns "$@" \
    >"$out/$name.log" 2>&1
  rc=$? log=$out/$name/executive.log
}
err_mm() {   # the sim report's position error of L [mm]
  python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print('%.3f' % (r['pieces'][0]['position_error_m']*1e3))" \
    "$out/$1/report.json" 2>/dev/null
}
within() { python3 -c "import sys; sys.exit(0 if float(sys.argv[2]) <= float(sys.argv[1]) <= float(sys.argv[3]) else 1)" "$@"; }

replay on "$out/moved4.yaml" "$plan"
e=$(err_mm on)
if [ "$rc" = 0 ] && grep -q "assembly verified: all 1 pieces within 2 mm" "$log" &&
   grep -q "picks corrected 1, places corrected 1" "$log" && [ -n "$e" ] && within "$e" 0 0.5; then
  ok "moved 4 mm, observations on: corrected, assembled (the sim: $e mm off the goal)"
else nok "moved 4 mm, observations on: corrected, assembled" "exit $rc, sim $e mm: $(tail -n 3 "$log" | tr '\n' ' ')"; fi
largest=$(sed -n 's/.*largest correction \([0-9.]*\) mm.*/\1/p' "$log")
if [ -n "$largest" ] && within "$largest" 3.8 4.2; then ok "the largest correction is the 4 mm move ($largest mm)"
else nok "the largest correction is the 4 mm move" "'$largest'"; fi

replay off "$out/moved4.yaml" "$plan" --exec-arg=--observe --exec-arg=off
e=$(err_mm off)
if [ "$rc" = 4 ] && grep -q "assembly NOT as planned: piece L" "$log" && [ -n "$e" ] && within "$e" 3.5 4.5; then
  ok "moved 4 mm, observations off: as planned, the piece $e mm off its goal, exit 4"
else nok "moved 4 mm, observations off: exit 4, about 4 mm off" "exit $rc, sim $e mm: $(tail -n 3 "$log" | tr '\n' ' ')"; fi

replay beyond "$out/moved7.yaml" "$plan"
if [ "$rc" = 1 ] && grep -Eq "FAULT: segment 2 \(plan line 16\): piece L observed at its pose 0 (6\.9|7\.0)[0-9]* mm" "$log" &&
   grep -q "beyond the plan's tolerance 5.00 mm / 5.00 deg" "$log"; then
  ok "moved 7 mm: fault before the grasp, naming L and its offset"
else nok "moved 7 mm: fault OBSERVATION naming L" "exit $rc: $(grep FAULT "$log" | head -n 1)"; fi
if python3 -c "import json,sys; r=json.load(open(sys.argv[1])); sys.exit(0 if r['unplanned_contacts']==0 and r['pieces'][0]['position_error_m'] > 6e-3 else 1)" \
     "$out/beyond/report.json" 2>/dev/null; then
  ok "moved 7 mm: nothing touched (the piece still at its moved start)"
else nok "moved 7 mm: nothing touched" "$(head -c 300 "$out/beyond/report.json" 2>&1)"; fi
code=$(sed -n 's/.*EXEC_FAULT_OBSERVATION = \([0-9]*\).*/\1/p' executive/exec_core.h)
if [ "$code" = 14 ] && grep -q "14 OBSERVATION" msgs/executive_status_t.lcm; then ok "fault code 14, in the message's list"
else nok "fault code 14, in the message's list" "exec_core.h says '$code'"; fi

replay noisy "$out/moved4.yaml" "$plan" --sim-arg=--obs-noise --sim-arg=0.5 --sim-arg=0.5 --sim-arg=--seed --sim-arg=2
e=$(err_mm noisy)
sig=$(python3 -c "import json,sys; n=json.load(open(sys.argv[1]))['observation_noise']; print(n['sigma_mm'], n['sigma_deg'], n['seed'])" \
        "$out/noisy/report.json" 2>/dev/null)
if [ "$sig" = "0.5 0.5 2" ]; then ok "sim --obs-noise 0.5 0.5 --seed 2: in the report"
else nok "sim --obs-noise: in the report" "'$sig'"; fi
if [ "$rc" = 0 ] && [ -n "$e" ] && within "$e" 0 1.0 && grep -q "picks corrected 1" "$log"; then
  ok "moved 4 mm, sigma 0.5 mm / 0.5 deg: corrected, assembled (the sim: $e mm)"
else nok "moved 4 mm with noise: corrected, assembled" "exit $rc, sim $e mm: $(tail -n 3 "$log" | tr '\n' ' ')"; fi

replay untoleranced "$out/moved4.yaml" "$plain"
if [ "$rc" = 4 ] && grep -q "observations not used: the plan has no tolerance line" "$log"; then
  ok "no tolerance line: the plan runs as planned, said so"
else nok "no tolerance line: as planned" "exit $rc: $(tail -n 3 "$log" | tr '\n' ' ')"; fi
tap_exit
