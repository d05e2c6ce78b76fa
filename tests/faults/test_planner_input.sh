#!/usr/bin/env bash
# Issue 6 item 5: the planner's answer to bad and to infeasible scenes
# (build/bin/planner on tests/faults/scenes/*.yaml).
#   bad scene   -> exit 2, "FILE:LINE:COL: KEY: reason" with the line and
#                  column of the offending value (found in the file by this
#                  script, not copied from the planner) and the key path;
#   infeasible  -> exit 3 within the time limit, naming the piece and stage;
#   either way no plan file is left behind.
#   out_of_reach.yaml: a goal 1.4 m from the base is a bad scene (exit 2
#   naming pieces[0].goal and "out of reach"), not an infeasible task.
set -u
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
B=${BUILD:-build}
planner=$B/bin/planner
dir=tests/faults/scenes
tmp=$B/tests/faults/planner_input
mkdir -p "$tmp"

# where FILE PATTERN CHAR: "LINE COL" of the first line matching PATTERN, COL
# = the first CHAR on it (1-based).
where() {
  awk -v pat="$2" -v ch="$3" '$0 ~ pat { print NR, index($0, ch); exit }' "$1"
}

# bad NAME KEY REASON_REGEX PATTERN CHAR
bad() {
  local name=$1 key=$2 reason=$3 f=$dir/$1.yaml
  local out=$tmp/$name.wpf lc line col msg rc
  lc=$(where "$f" "$4" "$5"); line=${lc% *}; col=${lc#* }
  rm -f "$out"
  msg=$("$planner" "$f" -o "$out" --time-limit 5 --seed 1 2>&1 >/dev/null); rc=$?
  msg=$(echo "$msg" | tail -n 1)
  [ "$rc" = 2 ] && ok "$name: exit 2 (bad scene)" || nok "$name: exit 2 (bad scene)" "exit $rc: $msg"
  local want="$f:$line:$col: $key: "
  if [[ "$msg" == *"$want"* ]] && [[ "$msg" =~ $reason ]]; then ok "$name: message names $line:$col $key ($reason)"
  else nok "$name: message names $line:$col $key ($reason)" "got: $msg"; fi
  echo "# $name: $msg"
  [ ! -e "$out" ] && ok "$name: no plan file left" || nok "$name: no plan file left" "$out exists"
}

bad overlap "pieces[1].start" "overlaps piece L" "0.43, -0.25" "{"
bad unsupported_goal "pieces[0].goal" "rests on nothing|support" "goal:" "{"
bad unstable_start "pieces[0].start" "not stable" "start:" "{"
bad unknown_piece "pieces[0].piece" "unknown piece 'X'" "piece: X" "X"
bad unknown_key "pieces[0].colour" "unknown key" "colour:" "c"
bad out_of_reach "pieces[0].goal" "out of reach" "goal:" "{"

# Infeasible: the task layer proves it (exit 4, an "impossible:" line naming
# the piece, planner/README.md), within the time limit; exit 3 (not found)
# would also be honest but this cage is in the proof's reach.
limit=5
f=$dir/caged.yaml out=$tmp/caged.wpf
rm -f "$out"
t0=$(date +%s.%N)
msg=$("$planner" "$f" -o "$out" --time-limit "$limit" --seed 1 2>&1 >/dev/null); rc=$?
el=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
msg=$(echo "$msg" | grep -E '^impossible:|no plan' | tail -n 1)
[ "$rc" = 4 ] && ok "caged: exit 4 (proved impossible)" || nok "caged: exit 4 (proved impossible)" "exit $rc: $msg"
[[ "$msg" =~ ^impossible:\ piece\ L\ .*:\ none\ of\ its\ [0-9]+\ grasps ]] && ok "caged: the proof names the piece and why" \
  || nok "caged: the proof names the piece and why" "got: $msg"
awk -v e="$el" -v l="$limit" 'BEGIN { exit !(e <= l + 2) }' && ok "caged: answered within the ${limit} s time limit (${el} s)" \
  || nok "caged: answered within the ${limit} s time limit" "${el} s"
[ ! -e "$out" ] && ok "caged: no plan file left" || nok "caged: no plan file left" "$out exists"
echo "# caged: $msg"
tap_exit
