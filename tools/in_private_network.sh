#!/usr/bin/env bash
# Runs a command inside a private network namespace whose only interface is
# loopback, with a multicast route, so LCM traffic (udpm, ttl=0) can never
# leave it. Used by the multi-process tests and the latency benchmark.
# Usage: tools/in_private_network.sh COMMAND [ARGS...]   (needs root or user namespaces)
set -euo pipefail
if [ "${HRIK_IN_PRIVATE_NETWORK:-}" != 1 ]; then
  HRIK_IN_PRIVATE_NETWORK=1 exec unshare -n -- "$0" "$@"
fi
ip link set lo up
ip link set lo multicast on
ip route add 239.0.0.0/8 dev lo
exec "$@"
