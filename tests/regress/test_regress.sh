#!/usr/bin/env bash
# Every case under tests/regress/cases/ (README.md): its plan replayed
# natively against its scene, the sim's report checked.
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
build=${BUILD:-build}
out=$build/tests/regress
rm -rf "$out" && mkdir -p "$out"
fail=0 n=0
for d in tests/regress/cases/*/; do
  c=$(basename "$d") n=$((n + 1))
  if BUILD="$build" timeout 300 python3 tools/dev/replay_local.py "$d/scene.yaml" "$d/plan.wpf" --out "$out/$c" \
       >"$out/$c.log" 2>&1; then
    echo "ok - $c: replay DONE (executive and sim exit 0)"
  else
    echo "not ok - $c: replay DONE (executive and sim exit 0): $(tail -n 2 "$out/$c.log" | tr '\n' ' ')"; fail=1
  fi
  python3 tests/hil/check_report.py "$out/$c/report.json" "$c" || fail=1
done
[ "$n" -gt 0 ] || { echo "not ok - regression cases found under tests/regress/cases"; exit 1; }
exit $fail
