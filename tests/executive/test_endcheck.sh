#!/usr/bin/env bash
# The executive's end-of-run check (executive/endcheck.c, --verify) in real
# replays: the real sim and executive natively (tools/dev/replay_local.py
# --lcm-netns: LCM inside a private network namespace, ttl=0), the one-piece
# plan. The sim publishes its truth on PIECE_OBSERVATIONS; a piece knocked
# 4 mm before the pick (the sim's start pose moved along x, which the
# parallel grip does not centre) must end the run with exit 4 naming it.
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
build=${BUILD:-build}
out=$build/tests/executive/endcheck
rm -rf "$out" && mkdir -p "$out"
plan=$out/one_piece.wpf
"$build/tests/hil/make_one_piece_plan" tests/hil/one_piece.yaml "$plan" 2>"$out/plangen.log" ||
  { nok "one-piece plan made" "$(cat "$out/plangen.log")"; exit 1; }
sed 's/start: {xyz: \[0.40, -0.25, 0.015\]/start: {xyz: [0.404, -0.25, 0.015]/' tests/hil/one_piece.yaml >"$out/knocked.yaml"
grep -q '0.404, -0.25' "$out/knocked.yaml" || { nok "knocked scene made" "the start line was not found"; exit 1; }

replay() {   # NAME SCENE [replay_local args...]: exit status in $rc, executive log in $log
  local name=$1 scene=$2; shift 2
  BUILD="$build" timeout 300 python3 tools/dev/replay_local.py "$scene" "$plan" --out "$out/$name" "$@" \
    >"$out/$name.log" 2>&1
  rc=$? log=$out/$name/executive.log
}

replay nominal tests/hil/one_piece.yaml --lcm-netns
if [ "$rc" = 0 ] && grep -q "executive: assembly verified: all 1 pieces within 2 mm / 2 deg" "$log"; then
  ok "as planned: exit 0, the assembly verified on PIECE_OBSERVATIONS"
else nok "as planned: exit 0, the assembly verified on PIECE_OBSERVATIONS" "exit $rc: $(tail -n 2 "$log" | tr '\n' ' ')"; fi

replay knocked "$out/knocked.yaml" --lcm-netns
mm=$(sed -n 's/.*FAILED: assembly NOT as planned: piece L \([0-9.]*\) mm .*/\1/p' "$log")
if [ "$rc" = 4 ] && grep -q "final state DONE" "$log" && [ -n "$mm" ] &&
   python3 -c "import sys; sys.exit(0 if 3.5 <= float(sys.argv[1]) <= 4.5 else 1)" "$mm"; then
  ok "a piece knocked 4 mm: exit 4, piece L named ${mm} mm off its goal"
else nok "a piece knocked 4 mm: exit 4, piece L named about 4 mm off its goal" "exit $rc: $(tail -n 3 "$log" | tr '\n' ' ')"; fi
python3 tests/hil/check_report.py "$out/knocked/report.json" "knocked (the sim's own report agrees)" >"$out/knocked.check"
if grep -q "^not ok - knocked (the sim's own report agrees): every piece within" "$out/knocked.check"; then
  ok "the sim's report shows the same piece off its goal"
else nok "the sim's report shows the same piece off its goal" "$(head -n 3 "$out/knocked.check" | tr '\n' ' ')"; fi

# Without LCM the executive cannot see the pieces: the development replay
# judges the sim's report the same way.
replay knocked_nolcm "$out/knocked.yaml"
if [ "$rc" = 4 ] && grep -Eq "FAILED: the executive ended DONE, but the sim.s report says: piece L (3\.9|4\.0)[0-9]* mm" \
     "$out/knocked_nolcm.log"; then
  ok "a piece knocked 4 mm, no LCM: replay_local exits 4 from the sim's report, naming it"
else nok "a piece knocked 4 mm, no LCM: replay_local exits 4 from the sim's report" \
  "exit $rc: $(tail -n 2 "$out/knocked_nolcm.log" | tr '\n' ' ')"; fi

# No observation: servo_peer in the sim's place publishes nothing.
replay unobserved_auto tests/hil/one_piece.yaml --lcm-netns --peer "$build/bench/servo_peer"
if [ "$rc" = 0 ] && grep -q "no observation on PIECE_OBSERVATIONS within 3 s of the end: assembly not verified" "$log"; then
  ok "no observation, --verify auto: exit 0, said so"
else nok "no observation, --verify auto: exit 0, said so" "exit $rc: $(tail -n 2 "$log" | tr '\n' ' ')"; fi
replay unobserved_require tests/hil/one_piece.yaml --lcm-netns --peer "$build/bench/servo_peer" \
  --exec-arg=--verify --exec-arg=require
if [ "$rc" = 4 ] && grep -q "FAILED: no observation on PIECE_OBSERVATIONS" "$log"; then
  ok "no observation, --verify require: exit 4"
else nok "no observation, --verify require: exit 4" "exit $rc: $(tail -n 2 "$log" | tr '\n' ' ')"; fi
replay nolcm_require tests/hil/one_piece.yaml --exec-arg=--verify --exec-arg=require
if [ "$rc" = 4 ] && grep -q "needs LCM" "$log"; then ok "--verify require with --no-lcm: exit 4, said why"
else nok "--verify require with --no-lcm: exit 4, said why" "exit $rc: $(tail -n 2 "$log" | tr '\n' ' ')"; fi
"$build/bin/executive" --can fd:99 "$plan" --verify maybe >"$out/badopt.log" 2>&1
if [ $? = 2 ] && grep -q -- "--verify: expected off, auto or require, got 'maybe'" "$out/badopt.log"; then
  ok "--verify with a bad mode: exit 2, named"
else nok "--verify with a bad mode: exit 2, named" "$(cat "$out/badopt.log")"; fi
tap_exit
