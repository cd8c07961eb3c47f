#pragma once
// What the threads of the runtime hand each other: plain fixed-size values
// (no strings, no vectors), so copying them never allocates. The LCM bridge
// converts them to and from the generated message types.
#include <array>
#include <cstdint>

#include "hrik/model/kinematics.h"
#include "hrik/solve/status.h"

namespace hrik::rt {

// Mirrors the STATUS_ constants of joint_command_t.lcm (checked at compile
// time in target_status.cpp).
enum class TargetStatus : std::int8_t {
  kNoTarget = 0,
  kSolved = 1,
  kUnreachable = 2,
  kInvalidNumber = 3,
  kInvalidQuaternion = 4,
  kUnknownArm = 5,
  kStale = 6,
  kOutOfOrder = 7,
  kMalformed = 8,
  kForeign = 9,
  kReconfiguration = 10,
  kUnplayablePath = 11,
};
const char* toString(TargetStatus s);
// What the robot program is told of a solve's outcome: the one place the
// core's statuses meet the LCM constants.
TargetStatus targetStatusOf(SolveStatus s);

// A decoded, checked target (LCM thread -> IK task).
struct TargetFrame {
  std::int64_t seq = -1;
  std::int64_t utime_us = 0;    // sender's stamp
  std::int64_t arrival_ns = 0;  // monotonic, when the bridge received it
  std::array<bool, kMaxArms> active{};
  std::array<Pose<double>, kMaxArms> pose{};
  int max_iterations = 0;       // 0: configured
  int restarts = 0;             // -1: none, 0: configured
};

// Measured joints (LCM thread -> IK task).
struct JointStateFrame {
  std::int64_t arrival_ns = 0;
  JointVector<double> q{};
};

// How the loop takes an IK result's q.
enum class GoalChange : std::int8_t {
  kNone,    // q is the goal already commanded (unreachable, or a reconfiguration held)
  kFollow,  // q continues the last goal within one period's step: followed in step along the path
  kFollowFlagged,  // a near miss: q continues the last goal a little beyond one period's step
                   // (a reconfiguration within the follow limit): followed along the path, the
                   // segment slowed to the velocity limits, flagged until the command is in step
  kMove,    // q is off the path (an acquisition, or a reconfiguration moved to): a flagged move
};

// One IK result (IK task -> loop).
struct IkOutput {
  std::int64_t seq = -1;
  std::int64_t utime_us = 0;
  std::int64_t arrival_ns = 0;
  TargetStatus status = TargetStatus::kNoTarget;
  bool valid = false;           // the solve found a valid solution (solved or a reconfiguration)
  bool acquired = false;        // a cold solve (no previous command to continue) that found one
  bool reacquired_after_hold = false;  // a hold ran out: the nearest solution found is moved to
  bool near_miss_followed = false;     // a reconfiguration within the follow limit: followed, flagged
  bool cut_short = false;       // the deadline stopped a search: a better answer may have been found
  GoalChange goal = GoalChange::kNone;
  JointVector<double> q{};      // the goal to command: the last one commanded unless goal says otherwise
  int iterations = 0, restarts = 0;
  double solve_time_us = 0;
  double position_error = 0, rotation_error = 0;
  int path_row = -1;            // playing a path (seq its seq): the row played; -1: a streamed target's answer
};

// One command of the loop (loop -> LCM thread).
struct CommandFrame {
  std::int64_t tick = 0;
  std::int64_t utime_us = 0;
  JointVector<double> q{}, v{};
  std::int64_t target_seq = -1, target_utime_us = 0;
  int path_row = -1;
  TargetStatus status = TargetStatus::kNoTarget;
  bool holding = false;
  bool reconfiguring = false;   // moving off the path to an acquired or reconfigured goal
  int iterations = 0, restarts = 0;
  float solve_time_us = 0, position_error = 0, rotation_error = 0;
};

}  // namespace hrik::rt
