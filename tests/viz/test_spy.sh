#!/usr/bin/env bash
# lcm-spy test: the real lcm-spy (tools/viz/spy.sh -> Debian's wrapper, the
# project's jar on CLASSPATH) under Xvfb, inside a private network namespace,
# while an LCM log with every channel of msgs/LCM_CHANNELS.md is replayed into
# it with Debian's lcm-logplayer. A java agent (tests/viz/SpyProbe.java) inside
# lcm-spy reads its channel table and opens its viewer of every channel;
# tests/viz/check_spy.py compares what lcm-spy shows with the log decoded
# independently (Python lcm + lcm-gen --python types). The screenshot is taken
# with ImageMagick's /usr/bin/import and kept: build/tests/viz/spy/spy.png.
#
# The log: VIZ_SPY_LOG=FILE (e.g. OUT/lcm.log of a `make hil` run: then the
# channels it has are checked, and must all be documented), else a stand-in
# made by tests/viz/make_test_log.py from a plan (kinematic, no physics),
# 3 s of every documented channel (all must show). VIZ_SPY_SPEED: replay
# speed (lcm-logplayer -s; a lockstep log spans the wall time of its run).
set -u
cd "$(dirname "$0")/../.."
# The probe jar and the artefacts under $BUILD (the Makefile exports it;
# build-san under SAN=1); the venv, the python types and the type jar that
# tools/viz reads are build/'s.
build=${BUILD:-build}
case "$build" in /*) abs_build=$build ;; *) abs_build=$(pwd)/$build ;; esac
art=$build/tests/viz/spy
py=build/venv/bin/python
fail() { echo "not ok - $1"; exit 1; }

if [ "${1:-}" != --inside ]; then
  for f in /usr/bin/Xvfb /usr/bin/import /usr/bin/lcm-spy /usr/bin/lcm-logplayer /usr/share/java/jchart2d.jar; do
    [ -e "$f" ] || fail "prerequisites: $f missing (make deps: xvfb imagemagick liblcm-java libjchart2d-java)"
  done
  for f in "$build/java/ur5e_msgs.jar" "$build/tests/viz/spyprobe.jar" "$py" "$build/gen/python/ur5e_msgs/__init__.py"; do
    [ -e "$f" ] || fail "prerequisites: $f missing (make viz $f)"
  done
  rm -rf "$art" && mkdir -p "$art" || fail "cannot create $art"
  if [ -n "${VIZ_SPY_LOG:-}" ]; then
    cp "$VIZ_SPY_LOG" "$art/replay.lcmlog" || fail "VIZ_SPY_LOG=$VIZ_SPY_LOG: cannot copy"
    echo "# log: $VIZ_SPY_LOG"
    export VIZ_SPY_REQUIRE_ALL=0
  else
    "$py" tests/viz/make_test_log.py tests/viz/two_pieces.yaml tests/viz/two_pieces.wpf -o "$art/replay.lcmlog" \
      --max-seconds 3 >"$art/make_test_log.out" 2>&1 || { cat "$art/make_test_log.out"; fail "make_test_log.py failed"; }
    echo "# log: stand-in from tests/viz/make_test_log.py ($(cat "$art/make_test_log.out"))"
    export VIZ_SPY_REQUIRE_ALL=1
  fi
  uns=(unshare -n); [ "$(id -u)" -eq 0 ] || uns=(unshare -rn)
  exec "${uns[@]}" bash "$0" --inside
fi

# ---- inside the private network namespace ------------------------------------
ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo || fail "multicast route on lo"
url='udpm://239.255.76.67:7667?ttl=0'
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done; }
trap cleanup EXIT
# Xvfb picks a free display and writes its number to fd 3.
/usr/bin/Xvfb -displayfd 3 -screen 0 1920x1200x24 -nolisten tcp 3>"$art/display" >"$art/xvfb.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -s "$art/display" ] && break; sleep 0.1; done
[ -s "$art/display" ] || fail "Xvfb did not start (see $art/xvfb.log)"
export DISPLAY=":$(head -n1 "$art/display")"
echo "# Xvfb on $DISPLAY"

SPY_JAVA_OPTIONS="-javaagent:$abs_build/tests/viz/spyprobe.jar=$abs_build/tests/viz/spy" \
  bash tools/viz/spy.sh --url "$url" >"$art/spy.log" 2>&1 &
pids+=($!)
for _ in $(seq 1200); do [ -e "$art/ready" ] || [ -e "$art/error" ] && break; sleep 0.1; done
[ -e "$art/error" ] && fail "lcm-spy probe: $(cat "$art/error") (log: $art/spy.log)"
[ -e "$art/ready" ] || fail "lcm-spy window did not appear within 120 s (log: $art/spy.log)"
echo "ok - lcm-spy started under Xvfb with the project's jar ($(cat "$art/ready"))"

/usr/bin/lcm-logplayer --speed="${VIZ_SPY_SPEED:-1}" --lcm-url="$url" "$art/replay.lcmlog" >"$art/logplayer.log" 2>&1 \
  || fail "lcm-logplayer failed (see $art/logplayer.log)"
sleep 1.5   # lcm-spy's rate thread refreshes the table once a second
touch "$art/go"
for _ in $(seq 600); do [ -e "$art/dumped" ] || [ -e "$art/error" ] && break; sleep 0.1; done
[ -e "$art/error" ] && fail "lcm-spy probe: $(cat "$art/error")"
[ -e "$art/dumped" ] || fail "lcm-spy probe did not dump its table within 60 s"
/usr/bin/import -window root "$art/spy.png" 2>"$art/import.log" || fail "import -window root failed: $(cat "$art/import.log")"
cleanup
trap - EXIT
echo "# screenshot: $art/spy.png"
exec build/venv/bin/python tests/viz/check_spy.py "$art" msgs/LCM_CHANNELS.md "$art/replay.lcmlog"
