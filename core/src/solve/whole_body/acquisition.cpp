// Where the whole body starts to track. Each arm with a target moves to its
// solution with the most room to its joint limits (hrik/srs/arm_acquisition.h)
// at the torso the acquisition found; the torso fixes each arm's base, so
// every arm's solution set is its own and an arm moved there still reaches
// its target. That torso is where LM stopped from the initial configuration,
// often one that leaves an arm at full stretch: the elbow then turns fast
// for any target motion away from the shoulder, and the torso, slower than
// the arms, cannot make up for it. So where that start has little room, other
// torso poses (the restarts' sequence, carried into the set where every
// wrist is in reach) are tried too, each with its arms at their roomiest, and
// the start with the most room is taken. Called with a valid q, it leaves q
// valid.

#include <algorithm>
#include <cmath>

#include "hrik/solve/limit_room.h"
#include "hrik/solve/whole_body_solver.h"
#include "hrik/srs/arm_acquisition.h"
#include "torso_sequence.h"

namespace hrik {

namespace {

// A start with at least this much room (startRoom) keeps its torso.
constexpr double kRoomyEnough = 0.1;

}  // namespace

bool WholeBodySolver::roomiestArms(const Pose<double>* const* targets, bool reached, JointVector<double>& q) {
  LinkFrames<double> frames;
  forwardKinematics(model_, q.data(), frames.data());
  bool all = true;
  for (int a = 0; a < model_.num_arms; ++a) {
    if (targets[a] == nullptr) continue;
    const Arm& arm = model_.arms[a];
    const ArmLimits limits = armLimitsAt(model_, arm, q.data());
    ArmSolution<double> now;
    for (int k = 0; k < kArmJoints; ++k) now.q[k] = q[arm.joint[k]];
    const ArmRoomiest r = roomiestArmSolution(arm.geometry, frames[arm.base_link], *targets[a], limits,
                                              options_.acquisition_levels, &deadline_);
    all = all && r.result.found;
    if (!r.result.found || (reached && r.room <= armLimitRoom(now, limits))) continue;
    for (int k = 0; k < kArmJoints; ++k) q[arm.joint[k]] = r.result.solution.q[k];
  }
  applyPassiveCouplings(model_, q.data());
  return all;
}

void WholeBodySolver::acquisitionStart(const Pose<double>* const* targets, JointVector<double>& q) {
  // Kept only if still valid: a limit that depends on a joint an arm moved
  // has changed with it.
  JointVector<double> moved = q;
  roomiestArms(targets, true, moved);
  if (checkValidity(model_, moved.data(), targets, options_.tolerances).valid) q = moved;
  double best = startRoom(model_, q.data(), targets);
  if (best >= kRoomyEnough) return;
  // The torso's room and the elbows' bends, which the arms' solutions do not
  // change, bound a start's room: the torsos are given arms best bound first
  // (what the deadline leaves time for is the most promising), and those
  // that cannot beat the best so far not at all.
  WholeBodyProblem& p = problem_;
  const whole_body::TorsoSequence sequence(options_.seed);
  const int n = std::clamp(options_.acquisition_torsos, 0, kMaxAcquisitionTorsos);
  int found = 0;
  for (int k = 1; k <= n && !pastDeadline(); ++k) {
    TorsoCandidate& c = torso_candidates_[found];
    whole_body::sequenceTorsoPose(p.structure(), p.solveData().held, sequence, static_cast<std::uint64_t>(k), c.q);
    if (!p.feasibleTorso(c.q, options_.feasibility_iterations)) continue;
    applyPassiveCouplings(model_, c.q.data());
    c.bound = torsoAndElbowRoom(model_, c.q.data(), targets);
    if (c.bound > best) ++found;
  }
  std::sort(torso_candidates_.begin(), torso_candidates_.begin() + found,
            [](const TorsoCandidate& a, const TorsoCandidate& b) { return a.bound > b.bound; });
  for (int i = 0; i < found && torso_candidates_[i].bound > best && !pastDeadline(); ++i) {
    JointVector<double>& candidate = torso_candidates_[i].q;
    if (!roomiestArms(targets, false, candidate)) continue;
    const double room = startRoom(model_, candidate.data(), targets);
    if (room > best && checkValidity(model_, candidate.data(), targets, options_.tolerances).valid)
      best = room, q = candidate;
  }
}

}  // namespace hrik
