#pragma once
// Event counters of the daemon, published by name in rt_stats_t. Each
// counter is bumped by one thread with a relaxed atomic add: lock-free.
#include <array>
#include <atomic>
#include <cstdint>

namespace hrik::rt {

enum class Counter : int {
  kTargetsReceived,      // packets on the targets channel
  kTargetsAccepted,      // passed every check, handed to the IK task
  kSolved,               // IK found a valid solution
  kUnreachable,          // IK found none: last valid command held
  kReconfigurations,     // IK found a valid solution only beyond one period's step: followed (a near
                         // miss), held or moved to, flagged
  kHoldReacquisitions,   // a hold ran its time (at once with a hold time of 0): the nearest solution moved to, flagged
  kNearMissesFollowed,   // a reconfiguration within the follow limit: followed, flagged, not held
  kSearchesCutShort,     // the IK deadline stopped a search: the answer is the best found by then
  kInvalidNumber,        // NaN or infinite values
  kInvalidQuaternion,    // quaternion norm off by more than the tolerance
  kUnknownArm,           // arm name not in the model, listed twice, or too many arms
  kStale,                // older than the staleness limit
  kOutOfOrder,           // seq not above the last accepted one
  kTargetSeqGaps,        // seq numbers skipped between accepted targets of one stream (lost or rejected)
  kSocketDrops,          // packets the kernel dropped on the LCM receive socket (buffer full), any channel
  kMalformed,            // truncated or undecodable packet
  kForeign,              // another message type on our channel
  kJointStatesReceived,
  kJointStatesAccepted,     // passed every check, handed to the IK task
  kJointStatesRejected,     // malformed, foreign, unknown joint names or non-finite
  kJointStatesOutOfLimits,  // a joint beyond its limits by more than the tolerance
  kJointStatesStale,        // stamped further from now than the staleness limit
  kWatchdogTrips,        // targets went stale: the last command is held
  kCommandsPublished,
  kCommandsDropped,      // the LCM thread fell behind the loop
  kPathsReceived,        // packets on the path channel
  kPathsAccepted,        // passed every check, handed to the planning thread (rejections: the counters above)
  kPathsUnplayable,      // no target, more than the capacity, another period, or an arm not listed (or a plan not finite)
  kPathsPlanned,         // planned and handed to the IK task
  kPathsSuperseded,      // a newer path replaced this one before it was played to its end (waiting, planned or playing)
  kPathsPlayed,          // played to its last row
  kPathsPreempted,       // a streamed target arrived after the path: its playing ended there (or never began)
  kPathRowsFlagged,      // rows played whose step from the last goal is beyond the bound: moved to, flagged
  kPathRowsHeld,         // rows played where the plan holds an arm (its target not reached)
  kIkOverruns,           // IK task over its period
  kLoopOverruns,         // loop cycle over its period
  kCount
};
const char* counterName(Counter c);

class Counters {
 public:
  void bump(Counter c) { add(c, 1); }
  void add(Counter c, std::int64_t n) { v_[static_cast<int>(c)].fetch_add(n, std::memory_order_relaxed); }
  // For counts kept elsewhere (the kernel's), copied in.
  void set(Counter c, std::int64_t n) { v_[static_cast<int>(c)].store(n, std::memory_order_relaxed); }
  std::int64_t get(Counter c) const { return v_[static_cast<int>(c)].load(std::memory_order_relaxed); }

 private:
  static_assert(std::atomic<std::int64_t>::is_always_lock_free);
  std::array<std::atomic<std::int64_t>, static_cast<int>(Counter::kCount)> v_{};
};

}  // namespace hrik::rt
