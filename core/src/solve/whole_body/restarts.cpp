// The restart variant: while nothing valid was found, LM again from other
// torso poses, each arm placed there by the complete arm-angle and branch
// search. The first restart starts from the best point's torso; the others
// from uniformly random torso poses within the limits, drawn in joint order
// so a variable-limit table's source joint is drawn before the joint it
// limits (draws near the initial torso did worse from random guesses). Most
// random poses leave a wrist out of reach, an elbow angle beyond joint 4's
// limits or the passive joint beyond its own: each is tested first for the
// price of the torso chain (torsoCanReach) and drawn again, up to
// restart_draws times, before the arm search. Deterministic: the generator
// is reseeded every solve.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hrik/solve/whole_body_solver.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/arm_search.h"

namespace hrik {

namespace {

// SplitMix64: a tiny, fixed-memory generator.
struct SplitMix64 {
  std::uint64_t state;
  double uniform(double lo, double hi) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
  }
};

// The held configuration with every torso variable drawn uniformly within
// its limits at what is drawn so far (at most [-pi, pi]).
void drawTorsoPose(const whole_body::Structure& s, const JointVector<double>& held, SplitMix64& rng,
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

bool WholeBodyProblem::restartPoint(const JointVector<double>& torso_pose, int search_levels, double* x) {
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
    ArmLimits limits;
    for (int k = 0; k < kArmJoints; ++k) {
      const JointRange lim = jointLimits(m, arm.joint[k], q.data());
      limits.lower[k] = lim.lower, limits.upper[k] = lim.upper;
    }
    const ArmSearchResult s = searchArmAngle(arm.geometry, scratch_.frames[arm.base_link], *data_.target[a], limits,
                                             psi, data_.branch[a], search_levels);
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
  SplitMix64 rng{options_.seed};
  JointVector<double> torso = p.best().q;
  for (int k = 0; k < restarts_ && !p.best().valid() && !pastDeadline(); ++k) {
    if (k > 0) {
      for (int draw = 0; draw < options_.restart_draws; ++draw) {
        drawTorsoPose(p.structure(), p.solveData().held, rng, torso);
        if (p.torsoCanReach(torso)) break;
      }
    }
    ++r.restarts;
    Variables x;
    if (p.restartPoint(torso, options_.restart_search_levels, x.data())) runLm(x, true, r);
  }
}

}  // namespace hrik
