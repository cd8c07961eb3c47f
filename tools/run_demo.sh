#!/usr/bin/env bash
# The main job, from a fresh machine: set-up, build, then the real-time
# daemon hrikd on the shipped justin model with its built-in demo target
# stream (the tray held while the base drives a circle), printing a status
# line every second and the latency table at the end.
# Usage: tools/run_demo.sh [hrikd options...]   (default: 30 s; --duration 0 runs until Ctrl-C)
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
tools/build.sh
args=(--demo --duration 30 "$@")
# LCM's UDP multicast (ttl=0: nothing leaves this machine) needs a route for
# 239.0.0.0/8. Without one (no network at all), run in a private network
# namespace whose loopback carries it.
if ip route get 239.255.76.67 >/dev/null 2>&1; then
  exec build/rt/hrikd "${args[@]}"
else
  echo "run_demo: no multicast route here; running inside a private network namespace"
  exec tools/in_private_network.sh build/rt/hrikd "${args[@]}"
fi
