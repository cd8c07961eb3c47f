#pragma once
// A per-solve budget (a target message may carry one): it can only lower
// what is configured, so no sender can stretch a real-time solve or turn on
// restarts where none are configured. The same numbers mean the same thing
// here and in tcp_targets_t (docs/lcm_messages.md).
#include <algorithm>

namespace hrik {

struct SolveBudget {
  static constexpr int kConfigured = 0;
  static constexpr int kNoRestarts = -1;
  int max_iterations = kConfigured;  // > 0: at most this many LM iterations per run; otherwise as configured
  int restarts = kConfigured;        // > 0: at most this many restarts; 0: as configured; < 0: none

  // The iterations and restarts to use, given the configured ones.
  int iterationsWithin(int configured) const {
    return max_iterations > 0 ? std::min(max_iterations, configured) : configured;
  }
  int restartsWithin(int configured) const {
    return restarts < 0 ? 0 : restarts == kConfigured ? configured : std::min(restarts, configured);
  }
};

}  // namespace hrik
