#pragma once
// Where one arm starts to track: of the solutions for a target, the one with
// the most room to its joint limits. Starting next to a limit (as the
// solution nearest wherever the arm stood often is), the redundancy soon runs
// into it while the path moves on and the arm must stop or reconfigure; a
// path in the middle of the joint ranges is followed longest from the middle.
#include "hrik/solve/budget.h"
#include "hrik/srs/arm_search.h"

namespace hrik {

// The least room any joint of s has to its nearer limit, as a share of the
// joint's range (0.5: every joint in the middle; negative: beyond a limit;
// -infinity for a NaN joint). Joints without finite limits do not count;
// with none, +infinity.
double armLimitRoom(const ArmSolution<double>& s, const ArmLimits& limits);

// 2^levels arm angles over the whole circle (coarse to fine, as the
// complete search), every branch at each, then a finer pass around the best
// sample on its branch: into result the reachable solution within the
// limits with the most armLimitRoom (a joint moved by at most one whole turn
// into its limits, as fitArmToLimits does). A branch whose elbow, or elbow and
// shoulder joints, leave no more room than the best so far is not assembled
// (the room is a least share, so they bound it). Bounded: 8 * 2^levels +
// kRefineSamples closed forms, fewer if the deadline passes (asked before
// each arm angle; the best so far is kept, none if it had passed before the
// first). Of equally roomy solutions, the first in the scan: where the
// elbow, which the target fixes, is the tightest joint, the first arm angle
// the scan reaches at which every other joint has more room.
struct ArmRoomiest {
  static constexpr int kRefineSamples = 16;
  ArmSearchResult result;
  double room = -1e300;
};
ArmRoomiest roomiestArmSolution(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                                const ArmLimits& limits, int levels, const Deadline* deadline = nullptr);

}  // namespace hrik
