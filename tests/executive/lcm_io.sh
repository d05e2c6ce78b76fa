#!/usr/bin/env bash
# Runs test_lcm_io in a private network namespace whose loopback carries the
# LCM multicast (nothing leaves the machine; TTL 0).
set -u
cd "$(dirname "$0")/../.."
bin=${BUILD:-build}/tests/executive/test_lcm_io   # BUILD: e.g. a separate SAN=1 build
exec unshare -n bash -c '
  ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo || {
    echo "not ok - lcm_io: cannot set up the namespace loopback for multicast"; exit 1; }
  LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0" exec '"$bin"
