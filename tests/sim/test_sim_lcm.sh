#!/usr/bin/env bash
# Runs test_sim_lcm in a private network namespace whose loopback carries the
# multicast route, so no LCM datagram can leave the machine.
set -u
build=${BUILD:-build}   # the Makefile exports BUILD (build-san under SAN=1)
case "$build" in /*) ;; *) build=$(dirname "$0")/../../$build ;; esac
bin=$build/tests/sim/test_sim_lcm
uns=(unshare -n); [ "$(id -u)" -eq 0 ] || uns=(unshare -rn)
exec "${uns[@]}" sh -c 'ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec "$0"' "$bin"
