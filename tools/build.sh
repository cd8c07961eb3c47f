#!/usr/bin/env bash
# Configures and builds into build/ (or build-sanitize/ with --sanitize).
# Usage: tools/build.sh [--sanitize] [ninja targets...]
set -euo pipefail
cd "$(dirname "$0")/.."
dir=build
flags=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  dir=build-sanitize
  # Debug-level optimisation keeps sanitizer reports readable; benchmarks are not needed there.
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DHRIK_SANITIZE=ON -DHRIK_BUILD_BENCHMARKS=OFF)
fi
cmake -S . -B "$dir" -G Ninja "${flags[@]}" >/dev/null
ninja -C "$dir" "$@"
