// Jacobians of the whole-body residuals with respect to the optimisation
// variables (torso joints, one arm angle per arm).
//
// Implicit (the default): the joint rates dq/dx first, then every residual's
// slope from them. Torso variables move their joints (and the passive joints
// through the couplings); the arm bases then move by the torso's geometric
// Jacobian, and each arm's joints follow by its closed form's implicit rates
// (arm_rates.h): one 4 x 4 and one 3 x 3 factorisation per arm instead of one
// closed form per column. c5 takes its slope from the singularity distance
// rebuilt from the joints, differenced along the rates. An arm whose rates do not
// apply (out of reach, or within 1e-6 of a closed-form singularity) gets its
// columns by forward differences, as the whole Jacobian does with
// Derivatives::kFiniteDifferences.
#include <cmath>

#include "hrik/criteria/elbow.h"
#include "hrik/criteria/joint_limits.h"
#include "hrik/criteria/motion.h"
#include "hrik/criteria/reach.h"
#include "hrik/criteria/singularity.h"
#include "hrik/srs/arm_rates.h"
#include "whole_body_residuals.h"

namespace hrik {

using whole_body::Layout;

void WholeBodyProblem::differenceJacobian(const double* x, const double* r, const JacobianView& J) const {
  const double h = options->difference_step;
  std::array<double, NUM_PARAMETERS> xp;
  std::copy(x, x + NUM_PARAMETERS, xp.begin());
  std::array<double, NUM_RESIDUALS> rp{};  // evaluate() writes the model's residuals only
  // Torso variables move everything: full evaluations.
  for (int i = 0; i < num_torso; ++i) {
    xp[i] = x[i] + h;
    evaluate(xp.data(), rp.data(), scratch);
    xp[i] = x[i];
    for (int k = 0; k < J.rows; ++k) J(k, i) = (rp[k] - r[k]) / h;
  }
  // An arm angle moves its own arm only: one closed form per column.
  for (int a = 0; a < model->num_arms; ++a) {
    if (target[a] == nullptr) continue;
    const Arm& arm = model->arms[a];
    std::copy(r, r + NUM_RESIDUALS, rp.begin());
    scratch.q = point.q;
    const Pose<double>& base = point.frames[arm.base_link];
    const ArmSolution<double> s = solveArm(arm.geometry, base, *target[a], ArmAlgorithm::kArmAngle,
                                           armAngleAt(a, x[armAngleIndex(a)] + h, base), branch[a]);
    armResiduals(a, s, point.frames[arm.base_link], scratch.q, rp.data());
    const int c = armAngleIndex(a);
    for (int k = 0; k < J.rows; ++k) J(k, c) = (rp[k] - r[k]) / h;
  }
}

void WholeBodyProblem::implicitJacobian(const double* x, const double* r, const JacobianView& J) const {
  const Model& m = *model;
  const WholeBodyOptions& o = *options;
  const Criteria& cr = *criteria;
  const Layout L{m.num_arms, m.num_joints};
  const Evaluation& e = point;
  const int num_columns = num_torso + m.num_arms;
  // dq/dx for every joint.
  Eigen::Matrix<double, kMaxJoints, NUM_PARAMETERS> rates = Eigen::Matrix<double, kMaxJoints, NUM_PARAMETERS>::Zero();
  for (int i = 0; i < num_torso; ++i) rates(torso_joint[i], i) = 1.0;
  for (int k = 0; k < m.num_passive; ++k) {  // in coupling order, as applyPassiveCouplings
    const PassiveCoupling& c = m.passive[k];
    Eigen::Matrix<double, 1, NUM_PARAMETERS> row = Eigen::Matrix<double, 1, NUM_PARAMETERS>::Zero();
    if (c.function == nullptr) {
      for (int t = 0; t < c.num_terms; ++t) row += c.coeff[t] * rates.row(c.source[t]);
    } else {
      // The gradient where evaluate() called it: held arms, these torso joints.
      JointVector<double> qc = held, grad{};
      for (int i = 0; i < num_torso; ++i) qc[torso_joint[i]] = x[i];
      applyPassiveCouplings(m, qc.data());
      c.function(qc.data(), m.num_joints, grad.data(), c.user_data);
      for (int i = 0; i < m.num_joints; ++i)
        if (grad[i] != 0.0 && i != c.joint) row += grad[i] * rates.row(i);
    }
    rates.row(c.joint) = row;
  }

  std::array<bool, kMaxArms> by_differences{};
  bool any_by_differences = false;
  ArmRates arm_rates;
  for (int a = 0; a < m.num_arms; ++a) {
    if (target[a] == nullptr) continue;
    const Arm& arm = m.arms[a];
    const SrsGeometry& g = arm.geometry;
    const ArmSolution<double>& s = e.arm[a];
    // A mapped arm's angle moves with the torso (its arc does): differences.
    if (mapped[a] || !reachesTarget(s.status) || !prepareArmRates(g, s.cos_q.data(), s.sin_q.data(), arm_rates)) {
      by_differences[a] = any_by_differences = true;
      continue;
    }
    const Pose<double>& base = e.frames[arm.base_link];
    const Eigen::Vector3d wrist = g.shoulder + arm_rates.d;  // base frame
    const double distance = arm_rates.d.norm();
    const Penalty<double> reach = reachPenalty(s.reach_excess, cr);
    const double reach_sign = distance - g.max_reach > g.min_reach - distance ? 1.0 : -1.0;
    const Eigen::Vector3d elbow = g.shoulder + arm_rates.es;
    for (int c = 0; c < num_columns; ++c) {
      const bool own_angle = c == armAngleIndex(a);
      if (c >= num_torso && !own_angle) continue;  // another arm's angle: nothing of this arm moves
      // The base's body twist (v, w) for this column: torso columns only.
      Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
      for (int n = 0; n < base_chain_length[a] && c < num_torso; ++n) {
        const int l = base_chain[a][n];
        const double rate = rates(m.links[l].joint, c);
        if (rate == 0.0) continue;
        const Eigen::Vector3d axis = e.frames[l].R * m.links[l].axis;
        w += rate * axis;
        v += rate * axis.cross(base.p - e.frames[l].p);
      }
      w = base.R.transpose() * w;
      v = base.R.transpose() * v;
      // The target moves the other way relative to the base.
      const Eigen::Vector3d wrist_velocity = -(v + w.cross(wrist));
      double dq[kArmJoints];
      armJointRates(arm_rates, wrist_velocity, -w, own_angle ? 1.0 : 0.0, dq);
      for (int k = 0; k < kArmJoints; ++k) rates(arm.joint[k], c) = dq[k];
      if (reach.active) J(L.reach(a), c) = reach.slope * reach_sign * arm_rates.d.dot(wrist_velocity) / distance;
      if (elbowActs(cr)) {
        Eigen::Vector3d velocity = v + w.cross(elbow);
        for (int k = 0; k < 3; ++k) velocity += dq[k] * arm_rates.omega[k].cross(arm_rates.es);
        const Eigen::Vector3d slope = elbowSlope(cr) * (base.R * velocity);
        for (int i = 0; i < 3; ++i) J(L.elbow(a) + i, c) = slope(i);
      }
    }
    const Penalty<double> singular = singularityPenalty(s.singularity_distance, cr);
    if (singular.active) {
      // c5: the closed form's singularity distance as a function of the
      // joints (a few rotations, no closed form), differenced along each
      // column's joint rates.
      const double h = o.difference_step;
      const double* cq = s.cos_q.data();
      const double* sq = s.sin_q.data();
      // Only the smallest measure is differenced: the minimum's slope is its.
      ArmSingularity nearest;
      const double sigma = armAngleSingularityDistance(g, cq, sq, branch[a], &nearest);
      for (int c = 0; c < num_columns; ++c) {
        // cos and sin of q + delta by the addition formulas: delta <= 1e-6
        // here, where 1 - delta^2 / 2 and delta - delta^3 / 6 are exact.
        double cp[kArmJoints], sp[kArmJoints];
        bool moves = false;
        for (int k = 0; k < kArmJoints; ++k) {
          const double delta = h * rates(arm.joint[k], c);
          const double cd = 1.0 - 0.5 * delta * delta, sd = delta * (1.0 - delta * delta / 6.0);
          cp[k] = cq[k] * cd - sq[k] * sd;
          sp[k] = sq[k] * cd + cq[k] * sd;
          moves = moves || delta != 0.0;
        }
        if (!moves) continue;
        const double slope = (armAngleSingularityMeasure(g, cp, sp, branch[a], nearest) - sigma) / h;
        J(L.singular(a), c) = singular.slope * slope;
      }
    }
  }

  if (any_by_differences) {
    // Those arms' columns by forward differences: per torso column the torso
    // chain once, then one closed form per such arm; one more per arm angle.
    const double h = o.difference_step;
    std::array<double, NUM_RESIDUALS> rp;
    for (int c = 0; c < num_torso + 1; ++c) {
      if (c < num_torso) {
        scratch.q = held;
        for (int i = 0; i < num_torso; ++i) scratch.q[torso_joint[i]] = x[i] + (i == c ? h : 0.0);
        applyPassiveCouplings(m, scratch.q.data());
        forwardKinematicsOf(m, scratch.q.data(), torso_links.data(), num_torso_links, scratch.frames.data());
      }
      for (int a = 0; a < m.num_arms; ++a) {
        if (!by_differences[a]) continue;
        const Arm& arm = m.arms[a];
        const bool angle = c == num_torso;  // the arm's own angle column
        const int column = angle ? armAngleIndex(a) : c;
        if (angle) scratch.q = e.q;
        const Pose<double>& base = angle ? e.frames[arm.base_link] : scratch.frames[arm.base_link];
        const ArmSolution<double> s =
            solveArm(arm.geometry, base, *target[a], ArmAlgorithm::kArmAngle,
                     armAngleAt(a, x[armAngleIndex(a)] + (angle ? h : 0.0), base), branch[a]);
        std::copy(r, r + NUM_RESIDUALS, rp.begin());
        JointVector<double> qv = scratch.q;
        armResiduals(a, s, base, qv, rp.data());
        for (int k = 0; k < kArmJoints; ++k) rates(arm.joint[k], column) = wrapAngle(s.q[k] - e.arm[a].q[k]) / h;
        for (const int row : {L.reach(a), L.singular(a)}) J(row, column) = (rp[row] - r[row]) / h;
        if (elbowActs(cr))
          for (int i = 0; i < 3; ++i) J(L.elbow(a) + i, column) = (rp[L.elbow(a) + i] - r[L.elbow(a) + i]) / h;
      }
    }
  }

  // c2 and c3/c4 of every joint from its rates (and its limits' source joint).
  for (int j = 0; j < m.num_joints; ++j) {
    const LimitGap gap = limitGapOf(m, j, e.q.data());
    const Penalty<double> limit = limitPenalty(gap.gap, cr);
    if (limit.active) {
      Eigen::Matrix<double, 1, NUM_PARAMETERS> d_gap = gap.own * rates.row(j);
      if (gap.source >= 0) d_gap += gap.source_slope * rates.row(gap.source);
      for (int c = 0; c < num_columns; ++c) J(L.limit(j), c) = limit.slope * d_gap(c);
    }
    if (m.joints[j].passive) continue;
    const double slope = motionPenalty(e.q[j], reference[j], motion_weight).slope;
    for (int c = 0; c < num_columns; ++c) J(L.motion(j), c) = slope * rates(j, c);
  }
}

}  // namespace hrik
