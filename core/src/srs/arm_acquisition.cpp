#include "hrik/srs/arm_acquisition.h"

#include <algorithm>
#include <cmath>

namespace hrik {

double armLimitRoom(const ArmSolution<double>& s, const ArmLimits& limits) {
  double room = INFINITY;
  for (int k = 0; k < kArmJoints; ++k) {
    const double range = limits.upper[k] - limits.lower[k];
    if (!std::isfinite(range) || !(range > 0.0)) continue;
    const double share = std::min(s.q[k] - limits.lower[k], limits.upper[k] - s.q[k]) / range;
    if (std::isnan(share)) return -INFINITY;
    room = std::min(room, share);
  }
  return room;
}

namespace {

// One joint's share of room at q, after a whole turn where that brings it
// inside (as fitArmToLimits); -infinity outside, +infinity without limits.
double jointRoom(double q, double lower, double upper) {
  const double range = upper - lower;
  if (!std::isfinite(range) || !(range > 0.0)) return INFINITY;
  if (q < lower && q + 2.0 * kPi <= upper) q += 2.0 * kPi;
  if (q > upper && q - 2.0 * kPi >= lower) q -= 2.0 * kPi;
  if (!(q >= lower && q <= upper)) return -INFINITY;
  return std::min(q - lower, upper - q) / range;
}

}  // namespace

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
  // The room is a least share over the joints, so the elbow's alone, then
  // with the shoulder's, bounds what a branch can have: a branch that cannot
  // beat the best so far is not assembled.
  double elbow_room[2];
  for (int e = 0; e < 2; ++e) elbow_room[e] = jointRoom(at.elbow[e].q4, limits.lower[3], limits.upper[3]);
  ArmSolution<double> s;
  for (int j = 0; j < n; ++j) {
    if (deadline && deadline->passed()) break;
    const double psi = wrapAngle(-kPi + spacing * bitReversed(j, levels));
    ++best.result.samples;
    for (const int elbow : {1, -1}) {
      const int e = armAngleElbowIndex(elbow);
      if (!(elbow_room[e] > best.room)) continue;
      const Mat3<double> rotation = shoulderRotation(at.frame, at.elbow_frame[e], psi);
      for (const int shoulder : {1, -1}) {
        const ShoulderStage<double> sh =
            shoulderAtRotation(g, rotation, at.frame.distance, at.elbow_frame[e].stretched, shoulder);
        double room = elbow_room[e];
        for (int k = 0; k < 3; ++k) room = std::min(room, jointRoom(sh.q[k], limits.lower[k], limits.upper[k]));
        if (!(room > best.room)) continue;
        for (const int wrist : {1, -1}) {
          assembleArmSolution(g, at.target, at.elbow[e], sh, wrist, ArmSolveOptions(), s);
          consider(psi, ArmBranch{shoulder, elbow, wrist}, s);
        }
      }
    }
  }
  if (!best.result.found) return best;
  // Between the best sample's neighbours, on its branch.
  const double centre = best.result.psi;
  const ArmBranch b = best.result.branch;
  for (int j = 0; j < ArmRoomiest::kRefineSamples; ++j) {
    if (deadline && deadline->passed()) break;
    const double psi = wrapAngle(centre + spacing * (2.0 * (j + 1) / (ArmRoomiest::kRefineSamples + 1) - 1.0));
    ++best.result.samples;
    s = solveArmAtAngle(g, at, psi, b);
    consider(psi, b, s);
  }
  return best;
}

}  // namespace hrik
