#include "hrik/srs/arm_acquisition.h"

#include <algorithm>
#include <cmath>

namespace hrik {

double armLimitRoom(const ArmSolution<double>& s, const ArmLimits& limits) {
  double room = INFINITY;
  for (int k = 0; k < kArmJoints; ++k) {
    const double range = limits.upper[k] - limits.lower[k];
    if (!std::isfinite(range) || !(range > 0.0)) continue;
    room = std::min(room, std::min(s.q[k] - limits.lower[k], limits.upper[k] - s.q[k]) / range);
  }
  return room;
}

ArmRoomiest roomiestArmSolution(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                                const ArmLimits& limits, int levels, const Deadline* deadline) {
  ArmRoomiest best;
  levels = std::clamp(levels, 0, 16);
  const ArmAngleTarget<double> at = prepareArmAngleTarget(g, base, target);
  if (at.target.reach_excess > ArmSolveOptions().reach_tolerance) return best;
  const auto consider = [&](double psi, ArmBranch b, ArmSolution<double>& s) {
    if (!fitArmToLimits(s, limits)) return;
    const double room = armLimitRoom(s, limits);
    if (room <= best.room) return;
    best.room = room;
    best.result.found = true;
    best.result.psi = psi;
    best.result.branch = b;
    best.result.solution = s;
  };
  const int n = 1 << levels;
  const double spacing = 2.0 * kPi / n;
  std::array<ArmSolution<double>, kNumArmBranches> all;
  for (int j = 0; j < n; ++j) {
    if (deadline && deadline->passed()) break;
    const double psi = wrapAngle(-kPi + spacing * bitReversed(j, levels));
    ++best.result.samples;
    solveArmAtAngleAllBranches(g, at, psi, all);
    for (int i = 0; i < kNumArmBranches; ++i) consider(psi, ArmBranch::fromIndex(i), all[i]);
  }
  if (!best.result.found) return best;
  // Between the best sample's neighbours, on its branch.
  const double centre = best.result.psi;
  const ArmBranch b = best.result.branch;
  for (int j = 0; j < ArmRoomiest::kRefineSamples; ++j) {
    if (deadline && deadline->passed()) break;
    const double psi = wrapAngle(centre + spacing * (2.0 * (j + 1) / (ArmRoomiest::kRefineSamples + 1) - 1.0));
    ++best.result.samples;
    ArmSolution<double> s = solveArmAtAngle(g, at, psi, b);
    consider(psi, b, s);
  }
  return best;
}

}  // namespace hrik
