#!/usr/bin/env bash
# The whole test suite from a fresh machine: set-up, build, CTest.
# Usage: tools/run_tests.sh [--sanitize]   (ASan + UBSan build in build-sanitize/, then the fuzzers)
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
if [ "${1:-}" = "--sanitize" ]; then
  tools/build.sh --sanitize
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  ctest --test-dir build-sanitize --output-on-failure -j2
  # Every fuzz target for 15 s (clang, ASan + UBSan; tools/fuzz.sh): a crash fails.
  tools/fuzz.sh --seconds 10
else
  tools/build.sh
  ctest --test-dir build --output-on-failure -j2
fi
