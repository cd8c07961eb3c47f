#!/usr/bin/env bash
# Tracks paths through hrikd over LCM inside a private network namespace (no
# traffic leaves loopback): starts the daemon, runs hrik_tracking_client for
# each path, stops the daemon. Rows are appended to the markdown file.
# Usage: tools/tracking/run_tracking_over_lcm.sh BUILD_DIR MARKDOWN "DAEMON ARGS" "CLIENT ARGS" [SEEDS...]
set -euo pipefail
if [ "${HRIK_IN_PRIVATE_NETWORK:-}" != 1 ]; then
  exec "$(dirname "$0")/../in_private_network.sh" "$0" "$@"
fi
build=$1 markdown=$2 daemon_args=$3 client_args=$4
shift 4
seeds=("${@:-1}")
for seed in "${seeds[@]}"; do
  # shellcheck disable=SC2086
  "$build/rt/hrikd" --duration 0 $daemon_args >"$markdown.hrikd.log" 2>&1 &
  daemon=$!
  # shellcheck disable=SC2086
  "$build/tools/hrik_tracking_client" --seed "$seed" --markdown "$markdown" $client_args || true
  kill -TERM "$daemon"
  wait "$daemon" || true
done
