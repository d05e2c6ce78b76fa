#!/usr/bin/env bash
# Runs test_lcm_pubsub in a private network namespace with multicast on its
# own loopback only, so no datagram can leave the machine (TTL 0 as well).
set -u
cd "$(dirname "$0")/../.."
# build dir from the Makefile (BUILD, build-san under SAN=1), default build
bin=${BUILD:-build}/bin/tests/msgs/test_lcm_pubsub
if ! unshare -n true 2>/dev/null; then
  echo "not ok - lcm pub/sub: cannot create a network namespace (unshare -n needs root or user namespaces)"
  exit 1
fi
exec unshare -n bash -c '
  ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo \
    || { echo "not ok - lcm pub/sub: cannot set up multicast on the namespace loopback"; exit 1; }
  exec "$0"' "$bin"
