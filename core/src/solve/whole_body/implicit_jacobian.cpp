// The whole-body Jacobian from implicit joint rates, in stages:
//   1. torsoRates: dq/dx of the torso joints (a variable moves its joint) and,
//      through the couplings, of the passive joints;
//   2. armRateColumns, per arm: the arm base moves by the torso's geometric
//      Jacobian, and the arm's joints follow by its closed form's implicit
//      rates (srs/arm_rates.h): one 4 x 4 and one 3 x 3 factorisation instead
//      of one closed form per column; the reach and c1 slopes from them;
//   3. singularityColumns, per arm: c5 from the singularity distance rebuilt
//      from the joints, differenced along each column's rates;
//   4. armDifferenceColumns: arms whose rates do not apply (out of reach,
//      within 1e-6 of a closed-form singularity, a mapped skewed shoulder)
//      by forward differences, as difference_jacobian.cpp does everywhere;
//   5. jointCriteriaColumns: c2 and c3/c4 of every joint from its rates.
#include <algorithm>

#include "hrik/criteria/elbow.h"
#include "hrik/criteria/joint_limits.h"
#include "hrik/criteria/motion.h"
#include "hrik/criteria/reach.h"
#include "hrik/criteria/singularity.h"
#include "hrik/criteria/tilt.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/arm_rates.h"
#include "jacobian_view.h"

namespace hrik {

void WholeBodyProblem::implicitJacobian(const double* x, const double* r, const JacobianView& J) {
  JointRates rates = JointRates::Zero();
  torsoRates(x, rates);
  std::array<bool, kMaxArms> by_differences{};
  bool any_by_differences = false;
  for (int a = 0; a < structure_.model->num_arms; ++a) {
    if (data_.target[a] == nullptr) continue;
    if (!armRateColumns(a, rates, J)) {
      by_differences[a] = any_by_differences = true;
      continue;
    }
    singularityColumns(a, rates, J);
  }
  if (any_by_differences) armDifferenceColumns(x, r, by_differences, rates, J);
  jointCriteriaColumns(rates, J);
}

void WholeBodyProblem::torsoRates(const double* x, JointRates& rates) const {
  const whole_body::Structure& s = structure_;
  const Model& m = *s.model;
  for (int i = 0; i < s.num_torso; ++i) rates(s.torso_joint[i], i) = 1.0;
  for (int k = 0; k < m.num_passive; ++k) {  // in coupling order, as applyPassiveCouplings
    const PassiveCoupling& c = m.passive[k];
    Eigen::Matrix<double, 1, kMaxBodyParameters> row = Eigen::Matrix<double, 1, kMaxBodyParameters>::Zero();
    if (c.function == nullptr) {
      for (int t = 0; t < c.num_terms; ++t) row += c.coeff[t] * rates.row(c.source[t]);
    } else {
      // The gradient where evaluate() called it: held arms, these torso joints.
      JointVector<double> qc = data_.held, grad{};
      for (int i = 0; i < s.num_torso; ++i) qc[s.torso_joint[i]] = x[i];
      applyPassiveCouplings(m, qc.data());
      c.function(qc.data(), m.num_joints, grad.data(), c.user_data);
      for (int i = 0; i < m.num_joints; ++i)
        if (grad[i] != 0.0 && i != c.joint) row += grad[i] * rates.row(i);
    }
    rates.row(c.joint) = row;
  }
}

bool WholeBodyProblem::armRateColumns(int a, JointRates& rates, const JacobianView& J) const {
  const whole_body::Structure& st = structure_;
  const Model& m = *st.model;
  const Criteria& cr = st.criteria;
  const WholeBodyLayout& L = st.layout;
  const whole_body::Evaluation& e = point_;
  const Arm& arm = m.arms[a];
  const SrsGeometry& g = arm.geometry;
  const ArmSolution<double>& s = e.arm[a];
  ArmRates arm_rates;
  // A mapped arm's angle moves with the torso (its arc does): differences.
  if (st.mapped[a] || !reachesTarget(s.status) || !prepareArmRates(g, s.cos_q.data(), s.sin_q.data(), arm_rates))
    return false;
  const Pose<double>& base = e.frames[arm.base_link];
  const Eigen::Vector3d wrist = g.shoulder + arm_rates.d;  // base frame
  const double distance = arm_rates.d.norm();
  const Penalty<double> reach = reachPenalty(s.reach_excess, cr);
  const double reach_sign = distance - g.max_reach > g.min_reach - distance ? 1.0 : -1.0;
  const Eigen::Vector3d elbow = g.shoulder + arm_rates.es;
  const int num_columns = st.variables();
  for (int c = 0; c < num_columns; ++c) {
    const bool own_angle = c == st.armAngleIndex(a);
    if (c >= st.num_torso && !own_angle) continue;  // another arm's angle: nothing of this arm moves
    // The base's body twist (v, w) for this column: torso columns only.
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    for (int n = 0; n < st.base_chain_length[a] && c < st.num_torso; ++n) {
      const int l = st.base_chain[a][n];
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
  return true;
}

void WholeBodyProblem::singularityColumns(int a, const JointRates& rates, const JacobianView& J) const {
  const whole_body::Structure& st = structure_;
  const ArmSolution<double>& s = point_.arm[a];
  // While tracking the row is the sum of the tilts (singularRow), each
  // differenced on its own; otherwise c5 of the smallest measure.
  Penalty<double> tilt[kBodyTilts.size()];
  Penalty<double> singular;
  if (data_.tracking) {
    for (int i = 0; i < int(kBodyTilts.size()); ++i) {
      tilt[i] = point_.slopes.tilt[a][i];  // evaluate()'s, at this point
      singular.active = singular.active || tilt[i].active;
    }
  } else {
    singular = singularRow(a, s);
  }
  if (!singular.active) return;
  const Arm& arm = st.model->arms[a];
  const SrsGeometry& g = arm.geometry;
  const ArmBranch branch = data_.branch[a];
  const double h = st.difference_step;
  const double* cq = s.cos_q.data();
  const double* sq = s.sin_q.data();
  // Only the smallest measure is differenced: the minimum's slope is its.
  ArmSingularity nearest = ArmSingularity::kElbow;
  const double sigma = data_.tracking ? 0.0 : armAngleSingularityDistance(g, cq, sq, branch, &nearest);
  const int num_columns = st.variables();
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
    if (data_.tracking) {
      double slope = 0.0;
      for (int i = 0; i < int(kBodyTilts.size()); ++i)
        if (tilt[i].active) slope += (tiltOf(a, i, cp, sp).value - tilt[i].value) / h;
      J(st.layout.singular(a), c) = slope;
      continue;
    }
    const double slope = (armAngleSingularityMeasure(g, cp, sp, branch, nearest) - sigma) / h;
    J(st.layout.singular(a), c) = singular.slope * slope;
  }
}

void WholeBodyProblem::armDifferenceColumns(const double* x, const double* r, const std::array<bool, kMaxArms>& arms,
                                            JointRates& rates, const JacobianView& J) {
  // Per torso column the torso chain once, then one closed form per such
  // arm; one more per arm angle.
  const whole_body::Structure& st = structure_;
  const Model& m = *st.model;
  const WholeBodyLayout& L = st.layout;
  const whole_body::Evaluation& e = point_;
  const double h = st.difference_step;
  std::array<double, kMaxBodyResiduals> rp;
  for (int c = 0; c < st.num_torso + 1; ++c) {
    if (c < st.num_torso) {
      scratch_.q = data_.held;
      for (int i = 0; i < st.num_torso; ++i) scratch_.q[st.torso_joint[i]] = x[i] + (i == c ? h : 0.0);
      applyPassiveCouplings(m, scratch_.q.data());
      forwardKinematicsOf(m, scratch_.q.data(), st.torso_links.data(), st.num_torso_links, scratch_.frames.data());
    }
    for (int a = 0; a < m.num_arms; ++a) {
      if (!arms[a]) continue;
      const Arm& arm = m.arms[a];
      const bool angle = c == st.num_torso;  // the arm's own angle column
      const int column = angle ? st.armAngleIndex(a) : c;
      if (angle) scratch_.q = e.q;
      const Pose<double>& base = angle ? e.frames[arm.base_link] : scratch_.frames[arm.base_link];
      const ArmSolution<double> s = solveArmAt(a, x[st.armAngleIndex(a)] + (angle ? h : 0.0), base);
      std::copy(r, r + numResiduals(), rp.begin());
      JointVector<double> qv = scratch_.q;
      armResiduals(a, s, base, qv, rp.data());
      for (int k = 0; k < kArmJoints; ++k) rates(arm.joint[k], column) = wrapAngle(s.q[k] - e.arm[a].q[k]) / h;
      for (const int row : {L.reach(a), L.singular(a)}) J(row, column) = (rp[row] - r[row]) / h;
      if (elbowActs(st.criteria))
        for (int i = 0; i < 3; ++i) J(L.elbow(a) + i, column) = (rp[L.elbow(a) + i] - r[L.elbow(a) + i]) / h;
    }
  }
}

void WholeBodyProblem::jointCriteriaColumns(const JointRates& rates, const JacobianView& J) const {
  // c2 from its gap's slope (over the joint and its limits' source joint),
  // c3/c4 from the joint's own rates.
  const whole_body::Structure& st = structure_;
  const Model& m = *st.model;
  const WholeBodyLayout& L = st.layout;
  const JointVector<double>& q = point_.q;
  const int num_columns = st.variables();
  for (int j = 0; j < m.num_joints; ++j) {
    const LimitGap gap = limitGapOf(m, j, q.data());
    const Penalty<double> limit =
        limitPenalty(gap.gap, st.criteria, BeyondLimit::kSteep, limitWeight(st.criteria, data_.tracking));
    if (limit.active) {
      Eigen::Matrix<double, 1, kMaxBodyParameters> d_gap = gap.own * rates.row(j);
      if (gap.source >= 0) d_gap += gap.source_slope * rates.row(gap.source);
      for (int c = 0; c < num_columns; ++c) J(L.limit(j), c) = limit.slope * d_gap(c);
    }
    if (m.joints[j].passive) continue;
    const double slope = point_.slopes.motion[j];  // evaluate()'s, at this point
    for (int c = 0; c < num_columns; ++c) J(L.motion(j), c) = slope * rates(j, c);
  }
}

}  // namespace hrik
