#!/usr/bin/env bash
# LCM types: lcm-gen output for C, C++ and Java exists for every msgs/*.lcm,
# the jar holds every class, and one message of each type round-trips through
# C (encode/decode), C++ (decodes the C bytes) and Java (decodes the C bytes,
# as lcm-spy would). No network is used.
set -u
cd "$(dirname "$0")/../.."
# build dir from the Makefile (BUILD, build-san under SAN=1), default build
build=${BUILD:-build}
BIN=$build/bin/tests/msgs
GEN=$build/gen
JAR=$build/java/ur5e_msgs.jar
LCMJAR=/usr/share/java/lcm.jar
fail=0
tmp=$(mktemp -d "${TMPDIR:-/tmp}/lcm_types.XXXXXX") || { echo "not ok - mktemp failed"; exit 1; }
trap 'rm -rf "$tmp"' EXIT

types=()
for f in msgs/*.lcm; do types+=("$(basename "$f" .lcm)"); done

missing=()
[ -f "$JAR" ] || missing+=("$JAR")
jar_list=$(unzip -Z1 "$JAR" 2>/dev/null)
for t in "${types[@]}"; do
  for f in "$GEN/lcmtypes/ur5e_msgs_$t.c" "$GEN/lcmtypes/ur5e_msgs_$t.h" "$GEN/cpp/ur5e_msgs/$t.hpp" "$GEN/java/ur5e_msgs/$t.java"; do
    [ -f "$f" ] || missing+=("$f")
  done
  grep -qx "ur5e_msgs/$t.class" <<<"$jar_list" || missing+=("$JAR:ur5e_msgs/$t.class")
done
if [ ${#types[@]} -ge 5 ] && [ ${#missing[@]} -eq 0 ]; then
  echo "ok - lcm-gen output (C, C++, Java) and jar classes for ${#types[@]} types: ${types[*]}"
else
  echo "not ok - lcm-gen output: ${#types[@]} types, missing: ${missing[*]:-none}"; fail=1
fi

"$BIN/test_lcm_types" --dump "$tmp" || fail=1
"$BIN/test_lcm_types_cpp" || fail=1

if javac -nowarn -cp "$LCMJAR:$JAR" -d "$tmp" tests/msgs/LcmJarCheck.java 2>"$tmp/javac.err"; then
  java -cp "$LCMJAR:$JAR:$tmp" LcmJarCheck "$tmp" "${types[@]}" || fail=1
else
  echo "not ok - javac LcmJarCheck: $(head -3 "$tmp/javac.err" | tr '\n' ' ')"; fail=1
fi
exit $fail
