// Names of statuses and counters, as published and printed.
#include "hrik_rt/counters.h"
#include "hrik_rt/messages.h"

namespace hrik::rt {

const char* toString(TargetStatus s) {
  switch (s) {
    case TargetStatus::kNoTarget: return "no-target";
    case TargetStatus::kSolved: return "solved";
    case TargetStatus::kUnreachable: return "unreachable";
    case TargetStatus::kInvalidNumber: return "invalid-number";
    case TargetStatus::kInvalidQuaternion: return "invalid-quaternion";
    case TargetStatus::kUnknownArm: return "unknown-arm";
    case TargetStatus::kStale: return "stale";
    case TargetStatus::kOutOfOrder: return "out-of-order";
    case TargetStatus::kMalformed: return "malformed";
    case TargetStatus::kForeign: return "foreign";
    case TargetStatus::kReconfiguration: return "reconfiguration";
    case TargetStatus::kUnplayablePath: return "unplayable-path";
  }
  return "?";
}

const char* counterName(Counter c) {
  switch (c) {
    case Counter::kTargetsReceived: return "targets_received";
    case Counter::kTargetsAccepted: return "targets_accepted";
    case Counter::kSolved: return "solved";
    case Counter::kUnreachable: return "unreachable";
    case Counter::kReconfigurations: return "reconfigurations";
    case Counter::kHoldReacquisitions: return "hold_reacquisitions";
    case Counter::kNearMissesFollowed: return "near_misses_followed";
    case Counter::kSearchesCutShort: return "searches_cut_short";
    case Counter::kInvalidNumber: return "invalid_number";
    case Counter::kInvalidQuaternion: return "invalid_quaternion";
    case Counter::kUnknownArm: return "unknown_arm";
    case Counter::kStale: return "stale";
    case Counter::kOutOfOrder: return "out_of_order";
    case Counter::kTargetSeqGaps: return "target_seq_gaps";
    case Counter::kSocketDrops: return "socket_drops";
    case Counter::kMalformed: return "malformed";
    case Counter::kForeign: return "foreign";
    case Counter::kJointStatesReceived: return "joint_states_received";
    case Counter::kJointStatesAccepted: return "joint_states_accepted";
    case Counter::kJointStatesRejected: return "joint_states_rejected";
    case Counter::kJointStatesOutOfLimits: return "joint_states_out_of_limits";
    case Counter::kJointStatesStale: return "joint_states_stale";
    case Counter::kWatchdogTrips: return "watchdog_trips";
    case Counter::kCommandsPublished: return "commands_published";
    case Counter::kCommandsDropped: return "commands_dropped";
    case Counter::kPathsReceived: return "paths_received";
    case Counter::kPathsAccepted: return "paths_accepted";
    case Counter::kPathsUnplayable: return "paths_unplayable";
    case Counter::kPathsPlanned: return "paths_planned";
    case Counter::kPathsSuperseded: return "paths_superseded";
    case Counter::kPathsPlayed: return "paths_played";
    case Counter::kPathsPreempted: return "paths_preempted";
    case Counter::kPathRowsFlagged: return "path_rows_flagged";
    case Counter::kPathRowsHeld: return "path_rows_held";
    case Counter::kIkOverruns: return "ik_overruns";
    case Counter::kLoopOverruns: return "loop_overruns";
    case Counter::kCount: break;
  }
  return "?";
}

}  // namespace hrik::rt
