#pragma once
// Every latency measure and counter of the runtime, shared by its threads.
// Each histogram has one writer thread (named below); anyone may read.
#include "hrik_rt/counters.h"
#include "hrik_rt/latency_histogram.h"

namespace hrik::rt {

struct RtStats {
  RtStats(std::int64_t loop_period_ns, std::int64_t ik_period_ns)
      : loop_jitter(loop_period_ns),
        loop_compute(loop_period_ns),
        ik_jitter(ik_period_ns),
        ik_compute(ik_period_ns),
        end_to_end(ik_period_ns + 500000),
        transport(0) {}

  LatencyHistogram loop_jitter;   // loop: wake-up minus deadline
  LatencyHistogram loop_compute;  // loop: work per cycle
  LatencyHistogram ik_jitter;     // IK task: wake-up minus deadline
  LatencyHistogram ik_compute;    // IK task: one solve
  LatencyHistogram end_to_end;    // loop: target arrival to the first command answering it
  LatencyHistogram transport;     // LCM thread: sender's utime to arrival (same machine clock)
  Counters counters;
};

}  // namespace hrik::rt
