#!/usr/bin/env bash
# Integration test of build/bin/planner on the bundled formations:
#   - every scenes/formation*.yaml plans with 20 seeds (100 % success), each
#     plan validated by the independent checker (build/bin/plan_check) and by
#     the executive's own validation (build/bin/executive --check);
#   - determinism: the same seed twice gives a byte-identical plan, two
#     different seeds give different plans;
#   - bad input exits 2 with the scene error, a goal out of the arm's reach
#     among it (exit 2 naming pieces[0].goal; infeasible scenes, exit 4 when proved, are
#     tests/faults/test_planner_input.sh's caged scene);
#   - the baseline (--algorithm baseline) plans one formation, checked alike.
# Runs two planners at a time. Usage: run_formations.sh [SEEDS] (default 20).
# With a planner built with ASan (SAN=1), where a plan costs 10-50x as much
# (measured: formation5 up to 24 s on a loaded machine), 5 seeds per formation
# and a 90 s time limit (a bound, not a speed target), said in the output.
# Env: BIN (default $BUILD/bin, BUILD default build), PLANNER_TIME_LIMIT
# (default 20 s per plan, 90 s under ASan).
set -u
BIN=${BIN:-${BUILD:-build}/bin}
PLANNER=$BIN/planner
CHECK=$BIN/plan_check
EXEC=$BIN/executive
if ldd "$PLANNER" 2>/dev/null | grep -q libasan; then
  SEEDS=${1:-5}
  LIMIT=${PLANNER_TIME_LIMIT:-90}
  echo "# $PLANNER is built with ASan (SAN=1): $SEEDS seeds per formation (not 20) and a $LIMIT s time limit per plan; every plan still checked"
else
  SEEDS=${1:-20}
  LIMIT=${PLANNER_TIME_LIMIT:-20}
fi
tmp=$(mktemp -d /tmp/planner_test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail=0
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; fail=1; }

for exe in "$PLANNER" "$CHECK" "$EXEC"; do
  [ -x "$exe" ] || { nok "missing $exe (build it first)"; exit 1; }
done
scenes=(scenes/formation*.yaml)
[ -e "${scenes[0]}" ] || { nok "no scenes/formation*.yaml"; exit 1; }

# One job: plan, then both validations. Prints "name rc seconds verdict".
job() {
  local scene=$1 seed=$2 algo=$3 name out t0 t1 rc
  name=$(basename "$scene" .yaml)
  out="$tmp/$name.$algo.$seed.wpf"
  t0=$(date +%s.%N)
  "$PLANNER" "$scene" -o "$out" --seed "$seed" --time-limit "$LIMIT" --algorithm "$algo" \
    >"$out.log" 2>&1
  rc=$?
  t1=$(date +%s.%N)
  local secs verdict=ok
  secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.3f", b-a}')
  if [ $rc -ne 0 ]; then
    verdict="planner exit $rc: $(tail -1 "$out.log")"
  elif ! "$CHECK" "$scene" "$out" --quiet >"$out.check" 2>&1; then
    verdict="plan_check: $(grep -m1 '^not ok' "$out.check")"
  elif ! "$EXEC" --check "$out" >"$out.exec" 2>&1; then
    verdict="executive --check: $(tail -1 "$out.exec")"
  fi
  echo "$name $algo $seed $secs $verdict"
}
export -f job
export PLANNER CHECK EXEC LIMIT tmp

for s in "${scenes[@]}"; do
  for seed in $(seq 1 "$SEEDS"); do echo "$s $seed paper"; done
done | xargs -P 2 -n 3 bash -c 'job "$0" "$1" "$2"' >"$tmp/results.txt"

for s in "${scenes[@]}"; do
  name=$(basename "$s" .yaml)
  n=$(grep -c "^$name paper .* ok$" "$tmp/results.txt")
  times=$(grep "^$name paper " "$tmp/results.txt" | awk '{print $4}' | sort -n | tr '\n' ' ')
  med=$(grep "^$name paper " "$tmp/results.txt" | awk '{print $4}' | sort -n |
        awk '{a[NR]=$1} END{if (NR) print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}')
  echo "# $name: $n/$SEEDS planned and valid; median ${med} s; times: $times"
  if [ "$n" -eq "$SEEDS" ]; then
    ok "$name: $SEEDS seeds planned, every plan passes plan_check and executive --check"
  else
    nok "$name: $n/$SEEDS seeds; first failure: $(grep "^$name paper " "$tmp/results.txt" | grep -v ' ok$' | head -1)"
  fi
done

# Determinism: seed 1 again must reproduce the file byte for byte; seed 2 must differ.
first=$(basename "${scenes[0]}" .yaml)
"$PLANNER" "${scenes[0]}" -o "$tmp/again.wpf" --seed 1 --time-limit "$LIMIT" >/dev/null 2>&1
if cmp -s "$tmp/again.wpf" "$tmp/$first.paper.1.wpf"; then
  ok "determinism: $first seed 1 twice gives a byte-identical plan"
else
  nok "determinism: $first seed 1 twice gives different plans"
fi
if [ -f "$tmp/$first.paper.2.wpf" ] && ! cmp -s "$tmp/$first.paper.1.wpf" "$tmp/$first.paper.2.wpf"; then
  ok "determinism: $first seeds 1 and 2 give different plans"
else
  nok "determinism: $first seeds 1 and 2 give the same plan (or seed 2 missing)"
fi

# Baseline on one formation, validated alike.
r=$(job "${scenes[0]}" 1 baseline)
case "$r" in
  *" ok") ok "baseline: $first planned by RRTConnect per stage, plan valid ($(echo "$r" | awk '{print $4}') s)";;
  *) nok "baseline: $r";;
esac

# Bad input: exit 2 with the scene loader's message (file:line:col).
printf 'scene: 1\nname: broken\ncube: 0.030\nrobot: {model: ur5e, home: [0, 0, 0]}\n' >"$tmp/bad.yaml"
"$PLANNER" "$tmp/bad.yaml" -o "$tmp/bad.wpf" >"$tmp/bad.log" 2>&1
rc=$?
if [ $rc -eq 2 ] && grep -q "bad.yaml:[0-9]*:[0-9]*" "$tmp/bad.log" && [ ! -e "$tmp/bad.wpf" ]; then
  ok "bad scene: exit 2 with file:line:col ($(head -1 "$tmp/bad.log" | cut -c1-100)), no plan written"
else
  nok "bad scene: exit $rc, message: $(head -1 "$tmp/bad.log")"
fi
"$PLANNER" "${scenes[0]}" -o "$tmp/x.wpf" --seed banana >"$tmp/arg.log" 2>&1
rc=$?
if [ $rc -eq 2 ] && grep -q -- "--seed" "$tmp/arg.log"; then ok "bad option value: exit 2 naming --seed"; else nok "bad option value: exit $rc"; fi

# Bad input: formation1 with its first piece's goal moved out of the arm's
# reach (1.4 m from the base, still on a table made large enough to hold it).
python3 - "${scenes[0]}" "$tmp/far.yaml" <<'PY'
import re, sys
src = open(sys.argv[1]).read()
src = re.sub(r"table: \{xyz: \[[^]]*\], size: \[[^]]*\]\}", "table: {xyz: [0.7, 0, -0.01], size: [2.0, 1.2, 0.02]}", src, count=1)
# first goal line in the pieces list
lines = src.split("\n")
for i, l in enumerate(lines):
    if l.strip().startswith("goal:"):
        lines[i] = re.sub(r"xyz: \[[^,]*,", "xyz: [1.4,", l, count=1)
        break
open(sys.argv[2], "w").write("\n".join(lines))
PY
t0=$(date +%s.%N)
"$PLANNER" "$tmp/far.yaml" -o "$tmp/far.wpf" --time-limit 10 >"$tmp/far.log" 2>&1
rc=$?
secs=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}')
msg=$(tail -1 "$tmp/far.log")
if [ $rc -eq 2 ] && echo "$msg" | grep -q "far.yaml:[0-9]*:[0-9]*: pieces\[0\].goal: out of reach" && \
   [ ! -e "$tmp/far.wpf" ]; then
  ok "goal out of reach: exit 2 in ${secs} s: $msg"
else
  nok "goal out of reach: exit 2 naming pieces[0].goal: exit $rc after ${secs} s: $msg"
fi

exit $fail
