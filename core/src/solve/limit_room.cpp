#include "hrik/solve/limit_room.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "hrik/model/kinematics.h"
#include "hrik/srs/arm_acquisition.h"

namespace hrik {

ArmLimits armLimitsAt(const Model& m, const Arm& arm, const double* q) {
  ArmLimits limits;
  for (int k = 0; k < kArmJoints; ++k) {
    const JointRange r = jointLimits(m, arm.joint[k], q);
    limits.lower[k] = r.lower;
    limits.upper[k] = r.upper;
  }
  return limits;
}

double limitRoom(const Model& m, const double* q, const Pose<double>* const* targets) {
  double room = INFINITY;
  for (int a = 0; a < m.num_arms; ++a) {
    if (targets[a] == nullptr) continue;
    const Arm& arm = m.arms[a];
    ArmSolution<double> s;
    for (int k = 0; k < kArmJoints; ++k) s.q[k] = q[arm.joint[k]];
    room = std::min(room, armLimitRoom(s, armLimitsAt(m, arm, q)));
  }
  return room;
}

double torsoAndElbowRoom(const Model& m, const double* q, const Pose<double>* const* targets) {
  std::array<bool, kMaxJoints> in_arm{};
  for (int a = 0; a < m.num_arms; ++a)
    for (int k = 0; k < kArmJoints; ++k) in_arm[m.arms[a].joint[k]] = true;
  double room = INFINITY;
  for (int j = 0; j < m.num_joints; ++j) {
    if (in_arm[j] || m.joints[j].passive) continue;
    const JointRange r = jointLimits(m, j, q);
    const double range = r.upper - r.lower;
    if (std::isfinite(range) && range > 0.0) room = std::min(room, std::min(q[j] - r.lower, r.upper - q[j]) / range);
  }
  LinkFrames<double> frames;
  forwardKinematics(m, q, frames.data());
  for (int a = 0; a < m.num_arms; ++a) {
    if (targets[a] == nullptr) continue;
    const Arm& arm = m.arms[a];
    const ArmTarget<double> t = prepareArmTarget(arm.geometry, frames[arm.base_link], *targets[a]);
    const double bend = t.reach_excess > ArmSolveOptions().reach_tolerance ? 0.0 : t.elbow_sin;
    room = std::min(room, kElbowBendShare * bend);
  }
  return room;
}

double startRoom(const Model& m, const double* q, const Pose<double>* const* targets) {
  return std::min(limitRoom(m, q, targets), torsoAndElbowRoom(m, q, targets));
}

}  // namespace hrik
