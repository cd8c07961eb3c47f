#include "hrik/solve/limit_room.h"

#include <algorithm>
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

}  // namespace hrik
