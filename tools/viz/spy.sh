#!/usr/bin/env bash
# lcm-spy with the project's LCM types on its classpath (make spy).
#
#   tools/viz/spy.sh [--url URL]                  watch a live bus
#   tools/viz/spy.sh --log FILE [--speed S] [--loop]
#                                                 replay an LCM log into lcm-spy
#
# Uses Debian's /usr/bin/lcm-spy and /usr/bin/lcm-logplayer (never the copies
# that the pip lcm wheel puts into build/venv/bin). The wrapper passes
# -Xincgc, which Java 17 rejects; JDK_JAVA_OPTIONS=-XX:+IgnoreUnrecognizedVMOptions
# makes the JVM skip it. Extra JVM options: SPY_JAVA_OPTIONS (the test adds
# its probe agent there). lcm-spy finds the types through CLASSPATH (it scans
# that variable's jars): build/java/ur5e_msgs.jar (make msgs).
#
# URL: --url, else $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0.
# With --log the replay and lcm-spy run together inside a private network
# namespace (unshare -n, lo up, multicast, route 224.0.0.0/4), so nothing
# leaves the machine; X11 still works through the /tmp/.X11-unix socket.
# Needs DISPLAY (an X server, or Xvfb).
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
die() { echo "spy: error: $*" >&2; exit 2; }

url=${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}
log=; speed=1; loop=0; inside=0
while [ $# -gt 0 ]; do
  case "$1" in
    --url) url=${2:?--url needs a value}; shift 2 ;;
    --log) log=${2:?--log needs a file}; shift 2 ;;
    --speed) speed=${2:?--speed needs a value}; shift 2 ;;
    --loop) loop=1; shift ;;
    --inside) inside=1; shift ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
b=${BUILD:-build}; case "$b" in /*) ;; *) b=$repo/$b ;; esac   # the Makefile exports BUILD
jar=$b/java/ur5e_msgs.jar
[ -f "$jar" ] || die "$jar missing: run make msgs"
[ -x /usr/bin/lcm-spy ] || die "/usr/bin/lcm-spy missing: make deps (liblcm-java)"
[ -f /usr/share/java/jchart2d.jar ] || die "/usr/share/java/jchart2d.jar missing (lcm-spy's charts): make deps (libjchart2d-java)"
[ -n "${DISPLAY:-}" ] || die "DISPLAY is not set (run under X or Xvfb)"
[ -z "$log" ] || [ -f "$log" ] || die "--log $log: no such file"

run_spy() {
  CLASSPATH=$jar${CLASSPATH:+:$CLASSPATH} \
  JDK_JAVA_OPTIONS="-XX:+IgnoreUnrecognizedVMOptions ${SPY_JAVA_OPTIONS:-}" \
    exec /usr/bin/lcm-spy --lcm-url="$url"
}

if [ -z "$log" ]; then run_spy; fi

if [ "$inside" = 0 ]; then
  uns=(unshare -n); [ "$(id -u)" -eq 0 ] || uns=(unshare -rn)
  args=(--inside --log "$log" --speed "$speed" --url "$url"); [ "$loop" = 1 ] && args+=(--loop)
  exec "${uns[@]}" bash "$0" "${args[@]}"
fi
ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo \
  || die "cannot set up multicast on lo in the private namespace"
( run_spy ) &
spy_pid=$!
sleep "${SPY_STARTUP_S:-4}"   # lcm-spy subscribes once its window is up
while kill -0 "$spy_pid" 2>/dev/null; do
  /usr/bin/lcm-logplayer --speed="$speed" --lcm-url="$url" "$log" || echo "spy: lcm-logplayer failed on $log" >&2
  [ "$loop" = 1 ] || break
done
echo "spy: replay of $log done; close the lcm-spy window to quit" >&2
wait "$spy_pid"
