// The core's solve statuses as LCM status constants.
#include "hrik_lcm/joint_command_t.hpp"
#include "hrik_rt/messages.h"

namespace hrik::rt {

namespace {

using Command = hrik_lcm::joint_command_t;
constexpr bool mirrors(TargetStatus s, std::int8_t constant) { return static_cast<std::int8_t>(s) == constant; }
static_assert(mirrors(TargetStatus::kNoTarget, Command::STATUS_NO_TARGET));
static_assert(mirrors(TargetStatus::kSolved, Command::STATUS_SOLVED));
static_assert(mirrors(TargetStatus::kUnreachable, Command::STATUS_UNREACHABLE));
static_assert(mirrors(TargetStatus::kInvalidNumber, Command::STATUS_INVALID_NUMBER));
static_assert(mirrors(TargetStatus::kInvalidQuaternion, Command::STATUS_INVALID_QUATERNION));
static_assert(mirrors(TargetStatus::kUnknownArm, Command::STATUS_UNKNOWN_ARM));
static_assert(mirrors(TargetStatus::kStale, Command::STATUS_STALE));
static_assert(mirrors(TargetStatus::kOutOfOrder, Command::STATUS_OUT_OF_ORDER));
static_assert(mirrors(TargetStatus::kMalformed, Command::STATUS_MALFORMED));
static_assert(mirrors(TargetStatus::kForeign, Command::STATUS_FOREIGN));
static_assert(mirrors(TargetStatus::kReconfiguration, Command::STATUS_RECONFIGURATION));
static_assert(mirrors(TargetStatus::kUnplayablePath, Command::STATUS_UNPLAYABLE_PATH));

}  // namespace

TargetStatus targetStatusOf(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSolved: return TargetStatus::kSolved;
    // Valid, but a jump: the policy decides whether it is commanded.
    case SolveStatus::kReconfiguration: return TargetStatus::kReconfiguration;
    // Checked messages carry finite, unit-quaternion targets, so invalid
    // input here means a non-finite number reached the solver.
    case SolveStatus::kInvalidInput: return TargetStatus::kInvalidNumber;
    // The last valid command is held either way.
    case SolveStatus::kNoValidSolution:
    case SolveStatus::kOutOfReach: return TargetStatus::kUnreachable;
  }
  return TargetStatus::kUnreachable;
}

}  // namespace hrik::rt
