#!/usr/bin/env bash
# The main job, from a fresh machine: set-up, build, run.
# Until the real-time daemon exists (it arrives with the LCM runtime), this
# runs the kinematics benchmark on the shipped justin model: forward
# kinematics and closed-form arm solutions, latency statistics printed.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
tools/build.sh
exec build/tools/hrik_bench_kinematics "$@"
