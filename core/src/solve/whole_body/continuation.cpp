// The whole body's local search while tracking: when LM's result leaves the
// step bound (or is not valid), move the torso toward LM's torso by at most
// its step bound (or hold it where the last command had it) and give each
// arm the closed form nearest its last joints, on the branch q_init (the
// motion continued) crosses to. Every joint then moves within its bound, or
// the search says no. Past the deadline (checked before each attempt but
// the first, before each arm's search and within it) the search ends with
// what it has: a continuation only if every arm found one by then.
#include "hrik/solve/limit_room.h"
#include "hrik/solve/whole_body_solver.h"
#include <algorithm>

#include "hrik/srs/analysis.h"

namespace hrik {

bool WholeBodySolver::continueLocally(const Pose<double>* const* targets, const double* q_init,
                                      const double* q_previous, const double* q_lm, JointVector<double>& q) const {
  // The torso toward LM's first (it follows the targets' motion), then held.
  for (int held = 0; held < 2 && !(held > 0 && pastDeadline()); ++held) {
    for (int j = 0; j < model_.num_joints; ++j) {
      const double b = stepBound(model_, j, continuity_);
      q[j] = held ? q_previous[j] : std::clamp(q_lm[j], q_previous[j] - b, q_previous[j] + b);
    }
    if (armsWithinBound(targets, q_init, q_previous, q)) return true;
  }
  return false;
}

bool WholeBodySolver::armsWithinBound(const Pose<double>* const* targets, const double* q_init,
                                      const double* q_previous, JointVector<double>& q) const {
  applyPassiveCouplings(model_, q.data());
  // The joints the arms' closed forms do not write (torso, passive, held
  // arms) first: the others still hold LM's values, which the closed forms
  // replace, so a limit LM overstepped there says nothing yet.
  std::array<bool, kMaxJoints> by_arm{};
  for (int a = 0; a < model_.num_arms; ++a)
    if (targets[a] != nullptr)
      for (int k = 0; k < kArmJoints; ++k) by_arm[model_.arms[a].joint[k]] = true;
  if (limitViolation(model_, q.data(), by_arm.data()) > 0.0) return false;
  LinkFrames<double> frames;
  forwardKinematics(model_, q.data(), frames.data());
  for (int a = 0; a < model_.num_arms; ++a) {
    if (targets[a] == nullptr) continue;
    const Arm& arm = model_.arms[a];
    const SrsGeometry& g = arm.geometry;
    ArmContinuation c;
    const ArmLimits limits = armLimitsAt(model_, arm, q.data());
    double predicted[kArmJoints];
    for (int k = 0; k < kArmJoints; ++k) {
      const int j = arm.joint[k];
      c.reference[k] = q_previous[j];
      predicted[k] = q_init[j];
      c.inv_step_bound[k] = 1.0 / stepBound(model_, j, continuity_);
    }
    double psi = armAngleNearestShoulder(g, frames[arm.base_link], *targets[a], predicted);
    ArmBranch branch = branchOf(g, ArmAlgorithm::kArmAngle, predicted);
    // The predicted arm angle and branch (continued through a crossing) first:
    // one closed form, and enough while the targets move slowly; else the scan.
    seedNearReference(g, frames[arm.base_link], *targets[a], c, psi, branch, predicted);
    ArmSolution<double> s = solveArm(g, frames[arm.base_link], *targets[a], ArmAlgorithm::kArmAngle, psi, branch);
    const bool seed_ok = reachesTarget(s.status) && fitArmToLimits(s, limits) && withinStepBound(armStep(s, c));
    if (!seed_ok && (pastDeadline() || nearestArmSolution(g, frames[arm.base_link], *targets[a], limits, c,
                                                          options_.local_search, psi, branch, s, &deadline_) > 1.0 + 1e-9))
      return false;
    for (int k = 0; k < kArmJoints; ++k) q[arm.joint[k]] = s.q[k];
  }
  applyPassiveCouplings(model_, q.data());
  return checkValidity(model_, q.data(), targets, options_.tolerances).valid;
}

}  // namespace hrik
