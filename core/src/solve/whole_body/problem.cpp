// The whole-body problem's set-up and its entry points: configure() once per
// model, prepare() once per solve, residuals() and jacobian() for LM.
#include <algorithm>

#include "hrik/criteria/motion.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/arm_continuation.h"
#include "jacobian_view.h"

namespace hrik {

bool WholeBodyProblem::configure(const Model& m, const Setup& setup, const Criteria& criteria) {
  whole_body::Structure& s = structure_;
  s = whole_body::Structure();
  s.model = &m;
  s.criteria = criteria;
  s.derivatives = setup.derivatives;
  s.difference_step = setup.difference_step;
  s.continuity = setup.continuity;
  for (int j = 0; j < m.num_joints; ++j) s.inv_step_bound[j] = 1.0 / stepBound(m, j, setup.continuity);
  s.layout = WholeBodyLayout{m.num_arms, m.num_joints};
  if (m.num_arms <= 0 || m.num_arms > kMaxArms) return false;
  // Torso variables: active joints outside every arm.
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive) continue;
    bool in_arm = false;
    for (int a = 0; a < m.num_arms; ++a)
      for (int k = 0; k < kArmJoints; ++k) in_arm = in_arm || m.arms[a].joint[k] == j;
    if (in_arm) continue;
    if (s.num_torso + m.num_arms >= kMaxBodyParameters) return false;  // not covered
    s.torso_joint[s.num_torso++] = j;
  }
  // The links whose frames the arm bases need: their ancestors, in order.
  std::array<bool, kMaxLinks> needed{};
  for (int a = 0; a < m.num_arms; ++a)
    for (int l = m.arms[a].base_link; l > 0; l = m.links[l].parent) needed[l] = true;
  for (int l = 1; l < m.num_links; ++l)
    if (needed[l]) s.torso_links[s.num_torso_links++] = l;
  for (int a = 0; a < m.num_arms; ++a)
    for (int l = m.arms[a].base_link; l > 0; l = m.links[l].parent)
      if (m.links[l].kind == JointKind::kRevolute) s.base_chain[a][s.base_chain_length[a]++] = l;
  for (int a = 0; a < m.num_arms; ++a) s.mapped[a] = setup.map_arm_angles && armAngleHasGaps(m.arms[a].geometry);
  for (int a = 0; a < m.num_arms; ++a) s.reach_bound[a] = armReachBound(m, a);
  return s.layout.size() <= kMaxBodyResiduals;
}

void WholeBodyProblem::clampTorsoIntoLimits() {
  // The motion continued (a tracking q_init) may cross a torso limit that the
  // last command was next to; LM started beyond it walks back steeply, a
  // whole step bound, and the torso then saws along the limit. Started on
  // it, LM slides along it. Twice: a variable limit reads a joint the first
  // pass may have moved.
  const Model& m = *structure_.model;
  JointVector<double>& q = data_.held;
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 0; i < structure_.num_torso; ++i) {
      const int j = structure_.torso_joint[i];
      const JointRange r = jointLimits(m, j, q.data());
      q[j] = std::min(std::max(q[j], r.lower), r.upper);
    }
}

void WholeBodyProblem::prepare(const Pose<double>* const* targets, const double* q_init, const double* q_previous,
                               const Pose<double>* const* previous_targets, double* x) {
  const Model& m = *structure_.model;
  whole_body::SolveData& d = data_;
  for (int j = 0; j < m.num_joints; ++j) d.held[j] = q_init[j];
  if (q_previous != nullptr) clampTorsoIntoLimits();
  applyPassiveCouplings(m, d.held.data());
  for (int j = 0; j < m.num_joints; ++j) d.reference[j] = q_previous ? q_previous[j] : d.held[j];
  const double tcp_motion = targetMotion(targets, previous_targets, m.num_arms);
  d.motion_weight = motionWeight(structure_.criteria, tcp_motion);
  // Targets that stand still need no continuity criteria (the warm start
  // is the previous solution); with them the tilts would creep the null
  // space while nothing moves.
  d.continues = q_previous != nullptr;
  d.tracking = q_previous != nullptr && tcp_motion != 0.0;
  std::fill(x, x + kMaxBodyParameters, 0.0);
  for (int i = 0; i < structure_.num_torso; ++i) x[i] = d.held[structure_.torso_joint[i]];
  for (int a = 0; a < m.num_arms; ++a) {
    d.target[a] = targets[a];
    d.wrist[a] = targets[a] != nullptr ? wristCentreOf(m.arms[a], *targets[a]) : Eigen::Vector3d::Zero();
    for (int k = 0; k < kArmJoints; ++k) d.solved_by_arm[m.arms[a].joint[k]] = targets[a] != nullptr;
    double qa[kArmJoints];
    for (int k = 0; k < kArmJoints; ++k) qa[k] = d.held[m.arms[a].joint[k]];
    d.branch[a] = branchOf(m.arms[a].geometry, ArmAlgorithm::kArmAngle, qa);
    // A tracked arm's angle is the nearest elbow's, below.
    if (!d.tracking || targets[a] == nullptr) x[structure_.armAngleIndex(a)] = armAngleOf(m.arms[a].geometry, qa);
  }
  bool torso_frames = false;  // the arm bases at x0: for the crossings and the arcs of mapped arms
  for (int a = 0; a < m.num_arms; ++a) {
    if (d.target[a] == nullptr || !(structure_.mapped[a] || d.tracking)) continue;
    if (!torso_frames)
      forwardKinematicsOf(m, d.held.data(), structure_.torso_links.data(), structure_.num_torso_links,
                          scratch_.frames.data());
    torso_frames = true;
    const Arm& arm = m.arms[a];
    const Pose<double>& base = scratch_.frames[arm.base_link];
    double& psi = x[structure_.armAngleIndex(a)];
    if (d.tracking) {  // the elbow held, the branch continued through a crossing next to the last command
      double qa[kArmJoints];
      for (int k = 0; k < kArmJoints; ++k) qa[k] = d.held[arm.joint[k]];
      psi = armAngleNearestShoulder(arm.geometry, base, *d.target[a], qa);
      ArmContinuation c;
      for (int k = 0; k < kArmJoints; ++k) {
        c.reference[k] = d.reference[arm.joint[k]];
        c.inv_step_bound[k] = structure_.inv_step_bound[arm.joint[k]];
      }
      seedNearReference(arm.geometry, base, *d.target[a], c, psi, d.branch[a], qa);
    }
    if (structure_.mapped[a]) psi = armVariableFor(a, psi, base);
  }
  best_ = whole_body::BestPoint();
}

bool WholeBodyProblem::stepsWithinBound(const JointVector<double>& q) const {
  return !data_.continues ||
         withinStepBound(largestStep(*structure_.model, q.data(), data_.reference.data(), structure_.continuity));
}

bool WholeBodyProblem::residuals(const double* x, double* r) {
  const Outcome o = evaluate(x, r, point_);
  // The step bound ranks reached points only: one that misses a TCP is
  // ranked by how near it comes.
  const bool bounded = o.reached && stepsWithinBound(point_.q);
  best_.consider(x, numVariables(), r, structure_.layout, o.reached, o.within, bounded, point_.q);
  return o.reached;
}

void WholeBodyProblem::jacobian(const double* x, const double* r, double* J, int rows) {
  const JacobianView view{J, rows};
  if (structure_.derivatives == Derivatives::kFiniteDifferences) {
    differenceJacobian(x, r, view);
  } else {
    implicitJacobian(x, r, view);
  }
}

namespace whole_body {

void BestPoint::consider(const double* x_in, int num_variables, const double* r, const WholeBodyLayout& layout,
                         bool reached_in, bool within_in, bool bounded_in, const JointVector<double>& q_in) {
  double c = 0;
  for (int i = 0; i < layout.size(); ++i) c += r[i] * r[i];
  const bool better =
      !any || (reached_in && !reached) ||
      (reached_in == reached &&
       ((within_in && !within) ||
        (within_in == within && ((bounded_in && !bounded) || (bounded_in == bounded && c < cost)))));
  if (!better) return;
  any = true, reached = reached_in, within = within_in, bounded = bounded_in, cost = c;
  ++updates;
  x.fill(0.0);
  std::copy(x_in, x_in + num_variables, x.begin());
  q = q_in;
  criteria = layout.criteriaOf(r);
}

}  // namespace whole_body

}  // namespace hrik
