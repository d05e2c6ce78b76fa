#!/usr/bin/env bash
# Set-down press (issue 15 item 3): formation 1 seed 1 planned with the
# planner's release height and replayed natively; no set-down may press its
# piece into the support harder than PRESS_MAX_N (sim report set_downs[]),
# each piece must drop (drop_m > 0) and the assembly must pass
# check_report.py. The same plan at --release-height-mm 0 must press above
# the bound, so the report's measure can fail.
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
build=${BUILD:-build}
out=$build/tests/regress_release
rm -rf "$out" && mkdir -p "$out"
scene=scenes/formation1.yaml
# Every piece weighs under 1 N; a press above this is the arm pushing (the
# exact-height set-down pressed 35-53 N, planner/README.md "Release height").
PRESS_MAX_N=5
fail=0
run() {  # NAME PLANNER-ARGS...: plan and replay; the report at $out/NAME/report.json
  local name=$1; shift
  if ! "$build/bin/planner" "$scene" -o "$out/$name.wpf" --seed 1 "$@" 2>"$out/$name.planner.log"; then
    echo "not ok - $name: planner $*: $(tail -n 1 "$out/$name.planner.log")"; fail=1; return 1
  fi
  if BUILD="$build" timeout 300 python3 tools/dev/replay_local.py "$scene" "$out/$name.wpf" --out "$out/$name" \
       --no-html >"$out/$name.log" 2>&1; then
    echo "ok - $name: replay DONE (executive and sim exit 0)"
  else
    echo "not ok - $name: replay DONE: $(tail -n 2 "$out/$name.log" | tr '\n' ' ')"; fail=1; return 1
  fi
}
# press NAME OP: every set-down's press_n OP the bound (OP le: all under; gt: some above)
press() {
  python3 - "$out/$1/report.json" "$1" "$2" "$PRESS_MAX_N" <<'PY'
import json, sys
rep, name, op, bound = json.load(open(sys.argv[1])), sys.argv[2], sys.argv[3], float(sys.argv[4])
sd = rep["set_downs"]
worst = max(s["press_n"] for s in sd) if sd else None
if op == "le":
    ok = len(sd) > 0 and worst <= bound
    print("%s - %s: %d set-downs, largest press %s N <= %g N" % ("ok" if ok else "not ok", name, len(sd), worst, bound))
    drops = [s["drop_m"] for s in sd]
    ok2 = len(sd) > 0 and all(d is not None and d > 0 for d in drops)
    print("%s - %s: every piece dropped after the release (drops %s mm)" % (
        "ok" if ok2 else "not ok", name, " ".join("%.3f" % (d * 1e3) if d is not None else "none" for d in drops)))
    ok = ok and ok2
else:
    ok = worst is not None and worst > bound
    print("%s - %s: the set-down press is seen (largest %s N > %g N)" % ("ok" if ok else "not ok", name, worst, bound))
sys.exit(0 if ok else 1)
PY
}
if run release; then
  press release le || fail=1
  python3 tests/hil/check_report.py "$out/release/report.json" release || fail=1
fi
if run exact_height --release-height-mm 0; then
  press exact_height gt || fail=1
fi
exit $fail
