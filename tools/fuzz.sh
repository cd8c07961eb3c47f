#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/) with clang, ASan and UBSan into
# build-fuzz/, and runs each for a bounded time on a copy of its seed corpus
# (tests/fuzz/corpus/<target>/; what the fuzzer adds stays in
# build-fuzz/corpus/). Any crash, leak, sanitizer report or hang (one input
# over 10 s) fails: the input is kept in build-fuzz/crashes/<target>/ and
# belongs in tests/fuzz/regressions/<target>/ once fixed (the replay test
# runs that directory in every build).
# Usage: tools/fuzz.sh [--seconds S] [TARGET...]   (default 20 s each, all targets)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=20
if [ "${1:-}" = "--seconds" ]; then
  seconds=$2
  shift 2
fi
all=(tcp_targets tcp_path joint_state batch_line urdf sidecar solver_config)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")

CXX=clang++-14 CC=clang-14 cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHRIK_FUZZ=ON \
  -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
ninja -C build-fuzz "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan_suppressions.txt
failed=()
summary=()
for t in "${targets[@]}"; do
  work=build-fuzz/corpus/$t crashes=build-fuzz/crashes/$t
  mkdir -p "$work" "$crashes"
  log=build-fuzz/fuzz_$t.log
  echo "fuzz: $t for ${seconds} s"
  if build-fuzz/tests/fuzz/fuzz_$t -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$crashes/" "$work" "tests/fuzz/corpus/$t" >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    summary+=("$t: ${runs:-?} executions in ${seconds} s, corpus $(ls "$work" | wc -l) inputs")
  else
    failed+=("$t")
    tail -n 60 "$log"
    echo "fuzz: $t FAILED; the input is in $crashes/ (log: $log)"
  fi
done
printf 'fuzz: %s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: failed: ${failed[*]}"
  exit 1
fi
