// Where the whole body starts to track: the torso as the acquisition found
// it, each arm with a target at its solution with the most room to its
// joint limits (hrik/srs/arm_acquisition.h). The torso fixes each arm's base,
// so every arm's solution set is its own and an arm moved there still
// reaches its target; the torso's joints keep their limits and couplings.
// Called with a valid q, it leaves q valid.

#include "hrik/solve/whole_body_solver.h"
#include "hrik/solve/limit_room.h"
#include "hrik/srs/arm_acquisition.h"

namespace hrik {

void WholeBodySolver::roomiestArms(const Pose<double>* const* targets, JointVector<double>& q) {
  LinkFrames<double> frames;
  forwardKinematics(model_, q.data(), frames.data());
  for (int a = 0; a < model_.num_arms; ++a) {
    if (targets[a] == nullptr) continue;
    const Arm& arm = model_.arms[a];
    const ArmLimits limits = armLimitsAt(model_, arm, q.data());
    ArmSolution<double> now;
    for (int k = 0; k < kArmJoints; ++k) now.q[k] = q[arm.joint[k]];
    const ArmRoomiest r = roomiestArmSolution(arm.geometry, frames[arm.base_link], *targets[a], limits,
                                              options_.acquisition_levels, &deadline_);
    if (!r.result.found || r.room <= armLimitRoom(now, limits)) continue;
    // Kept only if still valid: a limit that depends on a joint the arm
    // moved has changed with it.
    JointVector<double> moved = q;
    for (int k = 0; k < kArmJoints; ++k) moved[arm.joint[k]] = r.result.solution.q[k];
    applyPassiveCouplings(model_, moved.data());
    if (checkValidity(model_, moved.data(), targets, options_.tolerances).valid) q = moved;
  }
}

}  // namespace hrik
