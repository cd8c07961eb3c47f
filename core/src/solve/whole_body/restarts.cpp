// The restart variant: while nothing valid was found, LM again from other
// torso poses, each arm placed there by the complete arm-angle and branch
// search. The first restart starts from the best point's torso; the others
// from torso poses within the limits, drawn in joint order so a
// variable-limit table's source joint is drawn before the joint it limits
// (draws near the initial torso did worse from random guesses).
//
// Most torso poses leave a wrist out of reach, an elbow angle beyond joint
// 4's limits or the passive joint beyond its own. The default search
// (RestartSearch::kFeasibleRegions) therefore draws low-discrepancy poses
// (a shifted Halton sequence: no clusters, no gaps, fixed memory) and
// carries each into the set where those conditions hold (feasibleTorso,
// torso_feasibility.cpp) before any arm search, and rotates which elbow,
// wrist and shoulder branch each arm tries first, so successive restarts
// cover every branch combination. The older search (kUniform, kept for
// comparison) draws uniformly and rejects: each draw is tested for the
// price of the torso chain (torsoCanReach) and drawn again, up to
// restart_draws times. Deterministic: both sequences restart every solve.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hrik/solve/limit_room.h"
#include "hrik/solve/whole_body_solver.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/arm_search.h"
#include "torso_sequence.h"

namespace hrik {

namespace {

// The held configuration with every torso variable drawn uniformly within
// its limits at what is drawn so far (at most [-pi, pi]).
void drawTorsoPose(const whole_body::Structure& s, const JointVector<double>& held, whole_body::SplitMix64& rng,
                   JointVector<double>& torso) {
  torso = held;
  for (int i = 0; i < s.num_torso; ++i) {
    const int j = s.torso_joint[i];
    const JointRange lim = jointLimits(*s.model, j, torso.data());
    torso[j] = rng.uniform(std::max(lim.lower, -kPi), std::min(lim.upper, kPi));
  }
}

// q with its passive joints recoupled, if they are within their limits there.
bool coupledWithinPassiveLimits(const Model& m, JointVector<double>& q) {
  applyPassiveCouplings(m, q.data());
  for (int k = 0; k < m.num_passive; ++k) {
    const int j = m.passive[k].joint;
    const JointRange lim = jointLimits(m, j, q.data());
    if (q[j] < lim.lower || q[j] > lim.upper) return false;
  }
  return true;
}

// Restart k's branch preferences: three bits per arm flip the initial
// configuration's elbow, wrist and shoulder signs, arm 0's fastest.
ArmBranch flipped(ArmBranch b, int flips) {
  if (flips & 1) b.elbow = -b.elbow;
  if (flips & 2) b.wrist = -b.wrist;
  if (flips & 4) b.shoulder = -b.shoulder;
  return b;
}

}  // namespace

bool WholeBodyProblem::torsoCanReach(const JointVector<double>& torso_pose) {
  const whole_body::Structure& st = structure_;
  const Model& m = *st.model;
  JointVector<double> q = torso_pose;
  if (!coupledWithinPassiveLimits(m, q)) return false;
  forwardKinematicsOf(m, q.data(), st.torso_links.data(), st.num_torso_links, scratch_.frames.data());
  for (int a = 0; a < m.num_arms; ++a) {
    if (data_.target[a] == nullptr) continue;
    const Arm& arm = m.arms[a];
    const ArmTarget<double> t = prepareArmTarget(arm.geometry, scratch_.frames[arm.base_link], *data_.target[a]);
    if (t.reach_excess > 0.0) return false;
    // The shoulder-wrist distance fixes the elbow up to its sign: one of the
    // two must be within joint 4's limits.
    const JointRange lim = jointLimits(m, arm.joint[3], q.data());
    const double half = std::acos(t.elbow_cos);
    bool elbow_ok = false;
    for (const double q4 : {arm.geometry.reach_phase + half, arm.geometry.reach_phase - half})
      for (const double turn : {-2.0 * kPi, 0.0, 2.0 * kPi})
        elbow_ok = elbow_ok || (q4 + turn >= lim.lower && q4 + turn <= lim.upper);
    if (!elbow_ok) return false;
  }
  return true;
}

bool WholeBodyProblem::restartPoint(const JointVector<double>& torso_pose, int search_levels, int branch_flips,
                                    double* x, const Deadline* deadline) {
  const whole_body::Structure& st = structure_;
  const Model& m = *st.model;
  JointVector<double> q = torso_pose;
  if (!coupledWithinPassiveLimits(m, q)) return false;
  forwardKinematicsOf(m, q.data(), st.torso_links.data(), st.num_torso_links, scratch_.frames.data());
  std::fill(x, x + kMaxBodyParameters, 0.0);
  for (int i = 0; i < st.num_torso; ++i) x[i] = q[st.torso_joint[i]];
  std::array<ArmBranch, kMaxArms> branch = data_.branch;
  for (int a = 0; a < m.num_arms; ++a) {
    const Arm& arm = m.arms[a];
    double qa[kArmJoints];
    for (int k = 0; k < kArmJoints; ++k) qa[k] = q[arm.joint[k]];
    double& psi = x[st.armAngleIndex(a)];
    psi = armAngleOf(arm.geometry, qa);
    if (data_.target[a] == nullptr) continue;
    const ArmLimits limits = armLimitsAt(m, arm, q.data());
    const ArmSearchResult s = searchArmAngle(arm.geometry, scratch_.frames[arm.base_link], *data_.target[a], limits,
                                             psi, flipped(data_.branch[a], (branch_flips >> (3 * a)) & 7),
                                             search_levels, deadline);
    if (!s.found) return false;
    psi = s.psi;
    branch[a] = s.branch;
  }
  data_.branch = branch;
  for (int a = 0; a < m.num_arms; ++a)
    if (data_.target[a] != nullptr)
      x[st.armAngleIndex(a)] = armVariableFor(a, x[st.armAngleIndex(a)], scratch_.frames[m.arms[a].base_link]);
  return true;
}

void WholeBodySolver::restart(SolveResult& r) {
  WholeBodyProblem& p = problem_;
  const bool regions = options_.restart_search == RestartSearch::kFeasibleRegions;
  whole_body::SplitMix64 rng{options_.seed};
  const whole_body::TorsoSequence sequence(options_.seed);
  JointVector<double> torso = p.best().q;
  for (int k = 0; k < restarts_ && !p.best().valid() && !pastDeadline(); ++k) {
    ++r.restarts;
    if (regions) {
      if (k > 0) whole_body::sequenceTorsoPose(p.structure(), p.solveData().held, sequence, k, torso);
      if (!p.feasibleTorso(torso, options_.feasibility_iterations)) continue;
    } else if (k > 0) {
      for (int draw = 0; draw < options_.restart_draws; ++draw) {
        drawTorsoPose(p.structure(), p.solveData().held, rng, torso);
        if (p.torsoCanReach(torso)) break;
      }
    }
    Variables x;
    const int flips = regions && k > 0 ? (k - 1) : 0;
    if (p.restartPoint(torso, options_.restart_search_levels, flips, x.data(), &deadline_)) runLm(x, true, r);
  }
}

}  // namespace hrik
