#pragma once
// An anytime deadline that looks one stage ahead. A solver asks between its
// stages whether to go on; answering "passed" only once the end has come
// lets the stage begun just before it run past it. This one answers passed
// as soon as one more stage as long as the longest gap between its checks
// so far (the time from start() to the first check included) would end
// past the end, so that a solve ends by the end unless a stage is longer
// than every one before it. Allocation-free; one solve at a time.
#include <algorithm>
#include <cstdint>

#include "hrik/solve/budget.h"
#include "hrik_rt/clock.h"

namespace hrik::rt {

class ForecastDeadline : public Deadline {
 public:
  // A new solve (or IK cycle) begins at now_ns and must end by end_ns.
  void start(std::int64_t now_ns, std::int64_t end_ns) {
    end_ns_ = end_ns;
    last_check_ns_ = now_ns;
    longest_gap_ns_ = 0;
  }
  bool passed() const override {
    const std::int64_t now = nowNs();
    longest_gap_ns_ = std::max(longest_gap_ns_, now - last_check_ns_);
    last_check_ns_ = now;
    return now + longest_gap_ns_ >= end_ns_;
  }

 protected:
  ~ForecastDeadline() = default;
  virtual std::int64_t nowNs() const = 0;

 private:
  std::int64_t end_ns_ = 0;
  mutable std::int64_t last_check_ns_ = 0, longest_gap_ns_ = 0;
};

// The runtime's and the benchmarks': on CLOCK_MONOTONIC.
class MonotonicForecastDeadline final : public ForecastDeadline {
 protected:
  std::int64_t nowNs() const override { return monotonicNs(); }
};

}  // namespace hrik::rt
