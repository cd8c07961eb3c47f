#pragma once
// A per-solve budget (a target message may carry one): it can only lower
// what is configured, so no sender can stretch a real-time solve or turn on
// restarts where none are configured. The same numbers mean the same thing
// here and in tcp_targets_t (docs/lcm_messages.md).
#include <algorithm>

namespace hrik {

// An anytime budget: the solver asks between its stages (warm start, local
// search, each restart) whether to go on, and returns the best result found
// when told to stop. The core reads no clock: the real-time task passes one
// that reads its own (a fixed point inside the IK period), tests may pass
// one that counts. passed() must be cheap and allocation-free.
class Deadline {
 public:
  virtual bool passed() const = 0;

 protected:
  ~Deadline() = default;
};

// A solver's view of its budget's deadline: it remembers whether it ever
// answered passed during a solve. Every check is asked only where more search
// would follow, so a passed answer means a stage was skipped or ended early:
// the result is the best found by then (SolveResult::cut_short).
class DeadlineWatch final : public Deadline {
 public:
  void watch(const Deadline* deadline) { deadline_ = deadline; }
  void startSolve() { tripped_ = false; }
  bool passed() const override {
    const bool p = deadline_ != nullptr && deadline_->passed();
    tripped_ = tripped_ || p;
    return p;
  }
  bool tripped() const { return tripped_; }

 private:
  const Deadline* deadline_ = nullptr;  // not owned: the budget's
  mutable bool tripped_ = false;
};

struct SolveBudget {
  static constexpr int kConfigured = 0;
  static constexpr int kNoRestarts = -1;
  int max_iterations = kConfigured;  // > 0: at most this many LM iterations per run; otherwise as configured
  int restarts = kConfigured;        // > 0: at most this many restarts; 0: as configured; < 0: none
  // Optional, not owned, must outlive the solves: stop searching once passed.
  // The first stage (the warm start) always runs.
  const Deadline* deadline = nullptr;
  // Acquisition (the first target, or one after a hold or an unreachable
  // stretch): search with the configured restarts whatever the variant, so
  // the real-time variant, which never restarts while tracking, can start
  // from anywhere, and (a cold solve) move each arm to its solution with the
  // most room to the joint limits (acquisition_levels). Meant with a deadline.
  bool acquire = false;

  // The iterations and restarts to use, given the configured ones.
  int iterationsWithin(int configured) const {
    return max_iterations > 0 ? std::min(max_iterations, configured) : configured;
  }
  int restartsWithin(int configured) const {
    return restarts < 0 ? 0 : restarts == kConfigured ? configured : std::min(restarts, configured);
  }
};

}  // namespace hrik
