#!/usr/bin/env bash
# lcm-spy test: the real lcm-spy (tools/viz/spy.sh -> Debian's wrapper, the
# project's jar on CLASSPATH) under Xvfb, inside a private network namespace
# (unshare -n, lo multicast, ttl=0: only LCM there), watching a LIVE lockstep
# replay of the real build/bin/sim and build/bin/executive on the one-piece
# scene (tests/hil/one_piece.yaml, planned here with build/bin/planner
# --seed 1), both publishing LCM on the namespace's loopback.
#
# The CAN link of this replay is the socketpair dev link of
# tools/dev/replay_local.py (--can fd:N), not a bus: the feature under test
# is lcm-spy listing and decoding the programs' LCM channels. The replays over
# a real vcan interface are the tests in tests/hil.
#
# Steps: lcm-spy starts and a java agent inside it (tests/viz/SpyProbe.java)
# says when its window is up; Debian's /usr/bin/lcm-logger records the same
# URL; the replay runs at the executive's --speed-scale VIZ_SPY_SPEED_SCALE
# (default 0.05: the plan lasts 20x longer in sim time, so a lockstep replay
# that would end in ~1 s keeps publishing for several seconds); the agent
# waits until lcm-spy lists every channel the sim and the executive publish
# (msgs/LCM_CHANNELS.md, Publisher column) with a nonzero rate, opens every
# channel's viewer and notes the table; the screenshot is taken then, while
# the replay still runs (ImageMagick /usr/bin/import, kept as
# $BUILD/tests/viz/spy/spy.png). After the replay the test itself sends one
# EXEC_COMMAND (the executive has exited; nobody acts on it), so lcm-spy's
# decoding of every documented type is seen. Then the agent dumps lcm-spy's
# table and the object of every viewer, and tests/viz/check_spy.py compares
# them with lcm-logger's log decoded independently (Python lcm + lcm-gen
# --python types): every channel listed with its type, no decoding error, the
# fields of the messages the viewers showed (live and at the end) equal to
# the same messages in the log. UDP multicast has no flow control, so a
# receiver can lose datagrams at these rates (lcm-logger does: liblcm queues
# at most 30 messages per subscription): every datagram sent in the namespace
# (the kernel's UDP OutDatagrams) must be counted in lcm-spy's table or in
# the kernel's drop count of lcm-spy's socket (/proc/net/udp), and lcm-spy
# must have every message lcm-logger recorded but for those drops.
#
# VIZ_SPY_LOG=FILE replays a given log instead (e.g. OUT/lcm.log of a
# `make hil` run) with lcm-logplayer at VIZ_SPY_SPEED (default 1): its
# documented channels are checked, and every channel it has must be
# documented; the screenshot is taken during the log's replay.
set -u
cd "$(dirname "$0")/../.."
# The probe jar, the programs and the artefacts under $BUILD (the Makefile
# exports it; build-san under SAN=1); the venv, the python types and the
# type jar that tools/viz reads are build/'s.
build=${BUILD:-build}
case "$build" in /*) abs_build=$build ;; *) abs_build=$(pwd)/$build ;; esac
art=$build/tests/viz/spy
py=build/venv/bin/python
scene=tests/hil/one_piece.yaml
fail() { echo "not ok - $1"; exit 1; }

if [ "${1:-}" != --inside ]; then
  for f in /usr/bin/Xvfb /usr/bin/import /usr/bin/lcm-spy /usr/bin/lcm-logplayer /usr/bin/lcm-logger /usr/share/java/jchart2d.jar; do
    [ -e "$f" ] || fail "prerequisites: $f missing (make deps: xvfb imagemagick liblcm-bin liblcm-java libjchart2d-java)"
  done
  for f in "$build/java/ur5e_msgs.jar" "$build/tests/viz/spyprobe.jar" "$py" "$build/gen/python/ur5e_msgs/__init__.py"; do
    [ -e "$f" ] || fail "prerequisites: $f missing (make viz $f)"
  done
  rm -rf "$art" && mkdir -p "$art" || fail "cannot create $art"
  if [ -n "${VIZ_SPY_LOG:-}" ]; then
    cp "$VIZ_SPY_LOG" "$art/replay.lcmlog" || fail "VIZ_SPY_LOG=$VIZ_SPY_LOG: cannot copy"
    echo "# log: $VIZ_SPY_LOG, replayed with lcm-logplayer at speed ${VIZ_SPY_SPEED:-1}"
    export VIZ_SPY_MODE=log
    "$py" tests/viz/check_spy.py --steady "$art/replay.lcmlog" msgs/LCM_CHANNELS.md >"$art/awaited" \
      || fail "check_spy.py --steady failed on $VIZ_SPY_LOG"
  else
    for f in "$build/bin/planner" "$build/bin/sim" "$build/bin/executive"; do
      [ -x "$f" ] || fail "prerequisites: $f missing (make)"
    done
    "$build/bin/planner" "$scene" -o "$art/one_piece.wpf" --seed 1 >"$art/planner.log" 2>&1 \
      || fail "planner failed on $scene (see $art/planner.log)"
    echo "ok - planned $scene (seed 1): $(grep -c '^' "$art/one_piece.wpf") plan lines"
    export VIZ_SPY_MODE=live
    "$py" tests/viz/check_spy.py --published msgs/LCM_CHANNELS.md >"$art/awaited" \
      || fail "check_spy.py --published failed"
  fi
  [ -s "$art/awaited" ] || fail "no channels to await ($art/awaited is empty)"
  echo "# awaited live in lcm-spy: $(tr '\n' ' ' <"$art/awaited")"
  uns=(unshare -n); [ "$(id -u)" -eq 0 ] || uns=(unshare -rn)
  exec "${uns[@]}" bash "$0" --inside
fi

# ---- inside the private network namespace ------------------------------------
ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo || fail "multicast route on lo"
url='udpm://239.255.76.67:7667?ttl=0'
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done; }
trap cleanup EXIT
# wait_for FILE SECONDS: until the probe writes FILE (0) or DIR/error (1) or the time is up (2).
wait_for() {
  local i
  for ((i = 0; i < $2 * 10; i++)); do
    [ -e "$art/error" ] && return 1
    [ -e "$art/$1" ] && return 0
    sleep 0.1
  done
  return 2
}
probe_error() { echo "lcm-spy probe: $(cat "$art/error" 2>/dev/null || echo "no $1 within its time") (log: $art/spy.log)"; }

# Xvfb picks a free display and writes its number to fd 3.
/usr/bin/Xvfb -displayfd 3 -screen 0 1920x1200x24 -nolisten tcp 3>"$art/display" >"$art/xvfb.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -s "$art/display" ] && break; sleep 0.1; done
[ -s "$art/display" ] || fail "Xvfb did not start (see $art/xvfb.log)"
export DISPLAY=":$(head -n1 "$art/display")"
echo "# Xvfb on $DISPLAY"

SPY_JAVA_OPTIONS="-javaagent:$abs_build/tests/viz/spyprobe.jar=$abs_build/tests/viz/spy" \
  bash tools/viz/spy.sh --url "$url" >"$art/spy.log" 2>&1 &
spy_pid=$!   # spy.sh and Debian's wrapper exec java: this is lcm-spy's JVM
pids+=($spy_pid)
wait_for ready 120 || fail "$(probe_error ready)"
echo "ok - lcm-spy started under Xvfb with the project's jar ($(cat "$art/ready"))"

# ---- the traffic: a live replay (with lcm-logger), or the given log -----------
if [ "$VIZ_SPY_MODE" = live ]; then
  # recv_buf_size: lcm-logger's socket gets 4 MiB (net.core.rmem_max here);
  # lcm-spy's stays the kernel default, as for a person running it.
  /usr/bin/lcm-logger -q -f --lcm-url="$url&recv_buf_size=4194304" "$art/replay.lcmlog" >"$art/lcm-logger.log" 2>&1 &
  logger_pid=$!
  pids+=($logger_pid)
  # lcm-logger opens its file, then subscribes: wait for the file, then a little.
  for _ in $(seq 100); do [ -e "$art/replay.lcmlog" ] && break; sleep 0.1; done
  [ -e "$art/replay.lcmlog" ] || fail "lcm-logger did not start (see $art/lcm-logger.log)"
  sleep 0.5
  scale=${VIZ_SPY_SPEED_SCALE:-0.05}
  # nice: the lockstep pair runs as fast as the CPU lets it and UDP multicast
  # has no flow control; the receivers (lcm-spy, lcm-logger) get the CPU
  # first, so fewer datagrams are dropped at their sockets.
  nice -n 10 python3 tools/dev/replay_local.py "$scene" "$art/one_piece.wpf" --out "$art/replay" --lcm-url "$url" \
    --exec-arg=--speed-scale --exec-arg="$scale" >"$art/replay.out" 2>&1 &
  traffic_pid=$!
  traffic="the replay (speed scale $scale)"
else
  /usr/bin/lcm-logplayer --speed="${VIZ_SPY_SPEED:-1}" --lcm-url="$url" "$art/replay.lcmlog" >"$art/logplayer.log" 2>&1 &
  traffic_pid=$!
  traffic="lcm-logplayer"
fi
pids+=($traffic_pid)
cp "$art/awaited" "$art/open"

# Until the probe has lcm-spy's viewers open with every awaited channel live;
# if the traffic ends first, the probe's wait cannot succeed any more.
for ((i = 0; ; i++)); do
  [ -e "$art/error" ] && fail "$(probe_error opened)"
  [ -e "$art/opened" ] && break
  if ! kill -0 "$traffic_pid" 2>/dev/null; then
    sleep 3
    [ -e "$art/opened" ] && break
    fail "$traffic ended before lcm-spy showed every awaited channel live ($(probe_error opened); VIZ_SPY_SPEED_SCALE smaller lengthens the replay)"
  fi
  [ "$i" -lt 900 ] || fail "$(probe_error opened)"
  sleep 0.1
done
/usr/bin/import -window root "$art/spy.png" 2>"$art/import.log" || fail "import -window root failed: $(cat "$art/import.log")"
if kill -0 "$traffic_pid" 2>/dev/null; then echo during >"$art/shot"; else echo after >"$art/shot"; fi
echo "# screenshot $(cat "$art/shot") $traffic: $art/spy.png ($(cat "$art/opened"))"

wait "$traffic_pid"
traffic_rc=$?
if [ "$VIZ_SPY_MODE" = live ]; then
  [ "$traffic_rc" -eq 0 ] || fail "replay_local.py exit $traffic_rc: $(tail -n 3 "$art/replay.out") (see $art/replay/)"
  echo "ok - the live replay ran to its end: $(tail -n 1 "$art/replay.out")"
  "$py" - "$url" >"$art/command.out" 2>&1 <<'PYEOF' || fail "sending EXEC_COMMAND failed: $(cat "$art/command.out")"
import sys, time
sys.path.insert(0, "build/gen/python")
sys.path.insert(0, "msgs")
import lcm
from lcm_channels import EXEC_COMMAND
from ur5e_msgs import executive_command_t
m = executive_command_t()
m.utime = int(time.time() * 1e6)
m.command = executive_command_t.CMD_PAUSE
m.seq = 1
m.sender = "test_spy"
lcm.LCM(sys.argv[1]).publish(EXEC_COMMAND, m.encode())
PYEOF
  sleep 1.5   # lcm-spy and lcm-logger receive it
  "$py" tests/viz/check_spy.py --udp-stats "$art/udp.tsv" "$spy_pid" "$logger_pid" || fail "UDP counters"
  kill -INT "$logger_pid" && wait "$logger_pid"
  logger_rc=$?
  [ "$logger_rc" -eq 0 ] || fail "lcm-logger exit $logger_rc (see $art/lcm-logger.log)"
else
  [ "$traffic_rc" -eq 0 ] || fail "lcm-logplayer exit $traffic_rc (see $art/logplayer.log)"
  sleep 1.5   # lcm-spy's rate thread refreshes the table once a second
  "$py" tests/viz/check_spy.py --udp-stats "$art/udp.tsv" "$spy_pid" || fail "UDP counters"
fi
touch "$art/go"
wait_for dumped 60 || fail "$(probe_error dumped)"
cleanup
trap - EXIT
exec "$py" tests/viz/check_spy.py "$art" msgs/LCM_CHANNELS.md "$art/replay.lcmlog"
