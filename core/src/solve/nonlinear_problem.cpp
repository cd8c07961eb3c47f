// Residuals of the nonlinear baseline and their analytic Jacobian, row block
// by row block (NonlinearLayout). Every block writes only its own rows and the
// columns of free joints; prepare() decides which joints are free.
#include <algorithm>
#include <cmath>

#include "hrik/criteria/joint_limits.h"
#include "hrik/criteria/motion.h"
#include "hrik/criteria/singularity.h"
#include "hrik/math/rotation_error.h"
#include "hrik/solve/nonlinear_solver.h"

namespace hrik {

namespace {

using JacobianMap = Eigen::Map<Eigen::Matrix<double, kNonlinearResiduals, kNonlinearParameters>>;

}  // namespace

void NonlinearProblem::prepare(const Pose<double>* const* targets, const double* q_held, const double* q_reference) {
  const Model& m = model_;
  free_.fill(false);
  for (int j = 0; j < m.num_joints; ++j) free_[j] = true;
  for (int a = 0; a < m.num_arms; ++a) {
    target_[a] = targets[a];
    if (targets[a] == nullptr)
      for (int k = 0; k < kArmJoints; ++k) free_[m.arms[a].joint[k]] = false;
  }
  held_.fill(0.0);
  reference_.fill(0.0);
  for (int j = 0; j < m.num_joints; ++j) held_[j] = q_held[j], reference_[j] = q_reference[j];
}

void NonlinearProblem::tcpRows(double* r, double* jacobian) const {
  const Model& m = model_;
  const NonlinearOptions& o = options_;
  const NonlinearLayout L = nonlinearLayoutOf(m);
  for (int a = 0; a < m.num_arms; ++a) {
    if (target_[a] == nullptr) continue;
    const int row = L.tcp(a);
    const Pose<double>& tcp = frames_[m.arms[a].tcp_link];
    const Eigen::Vector3d dp = o.weight_position * (tcp.p - target_[a]->p);
    const Eigen::Vector3d phi = rotationErrorVector(tcp.R, target_[a]->R);
    for (int i = 0; i < 3; ++i) r[row + i] = dp(i), r[row + 3 + i] = o.weight_rotation * phi(i);
    if (jacobian == nullptr) continue;
    // Position rows: the linear velocity of the TCP point. Rotation rows:
    // the rotation vector moves by L(phi) times the angular velocity.
    linkJacobian(m, frames_.data(), m.arms[a].tcp_link, Eigen::Vector3d::Zero(), link_jacobian_);
    const Eigen::Matrix3d rate = o.weight_rotation * rotationErrorRate(phi);
    JacobianMap J(jacobian);
    for (int j = 0; j < m.num_joints; ++j) {
      if (!free_[j]) continue;
      J.block<3, 1>(row, j) = o.weight_position * link_jacobian_.col(j).head<3>();
      J.block<3, 1>(row + 3, j) = rate * link_jacobian_.col(j).tail<3>();
    }
  }
}

void NonlinearProblem::couplingRows(const double* q, double* r, double* jacobian) const {
  const Model& m = model_;
  const double w = options_.weight_coupling;
  const NonlinearLayout L = nonlinearLayoutOf(m);
  for (int k = 0; k < m.num_passive; ++k) {
    const PassiveCoupling& c = m.passive[k];
    std::array<double, kMaxJoints> grad{};
    double g = c.offset;
    if (c.function == nullptr) {
      for (int i = 0; i < c.num_terms; ++i) g += c.coeff[i] * q[c.source[i]], grad[c.source[i]] += c.coeff[i];
    } else {
      g = c.function(q, m.num_joints, grad.data(), c.user_data);
    }
    grad[c.joint] = 0.0;  // g does not read the joint it drives (as applyPassiveCouplings)
    const int row = L.coupling(k);
    r[row] = w * (q[c.joint] - g);
    if (jacobian == nullptr) continue;
    JacobianMap J(jacobian);
    for (int i = 0; i < m.num_joints; ++i)
      if (free_[i]) J(row, i) = w * ((i == c.joint ? 1.0 : 0.0) - grad[i]);
  }
}

void NonlinearProblem::limitRows(const double* q, double* r, double* jacobian) const {
  const Model& m = model_;
  const NonlinearLayout L = nonlinearLayoutOf(m);
  for (int j = 0; j < m.num_joints; ++j) {
    const LimitGap gap = limitGapOf(m, j, q);
    const Penalty<double> p = limitPenalty(gap.gap, criteria_);
    r[L.limit(j)] = p.value;
    if (jacobian == nullptr || p.slope == 0.0) continue;
    JacobianMap J(jacobian);
    if (free_[j]) J(L.limit(j), j) += p.slope * gap.own;
    if (gap.source >= 0 && free_[gap.source]) J(L.limit(j), gap.source) += p.slope * gap.source_slope;
  }
}

void NonlinearProblem::motionRows(const double* q, double* r, double* jacobian) const {
  const Model& m = model_;
  const NonlinearLayout L = nonlinearLayoutOf(m);
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive) continue;  // nobody commands a passive joint
    const Penalty<double> p = motionPenalty(q[j], reference_[j], criteria_.weight_motion);
    r[L.motion(j)] = p.value;
    if (jacobian == nullptr || !free_[j]) continue;
    JacobianMap J(jacobian);
    J(L.motion(j), j) = p.slope;
  }
}

void NonlinearProblem::singularRows(const double* q, double* r, double* jacobian) const {
  const Model& m = model_;
  const NonlinearLayout L = nonlinearLayoutOf(m);
  for (int a = 0; a < m.num_arms; ++a) {
    const Arm& arm = m.arms[a];
    const SrsGeometry& g = arm.geometry;
    const int row = L.singular(a);
    // Elbow: stretched or folded where |e + R4 u| is extreme, i.e. where
    // sin(q4 - reach_phase) = 0 (the closed forms' elbow_sin).
    const double elbow = q[arm.joint[3]] - g.reach_phase;
    const double se = std::sin(elbow);
    const Penalty<double> pe = singularityPenalty(std::abs(se), criteria_);
    r[row] = pe.value;
    // Wrist: axes 5 and 7 aligned. Their angle depends on q6 alone (joint 5
    // turns axis 7 about axis 5, the rest move both rigidly), so its sine is
    // |a5 x Rot(a6, q6) a7| with the zero-configuration axes.
    const Eigen::Vector3d v = rotationAbout<double>(g.axis[5], q[arm.joint[5]]) * g.axis[6];
    const Eigen::Vector3d c = g.axis[4].cross(v);
    const double sw = c.norm();
    const Penalty<double> pw = singularityPenalty(sw, criteria_);
    r[row + 1] = pw.value;
    if (jacobian == nullptr) continue;
    JacobianMap J(jacobian);
    if (free_[arm.joint[3]] && se != 0.0) J(row, arm.joint[3]) = pe.slope * (se > 0.0 ? 1.0 : -1.0) * std::cos(elbow);
    if (free_[arm.joint[5]] && sw > 1e-12)
      J(row + 1, arm.joint[5]) = pw.slope * c.dot(g.axis[4].cross(g.axis[5].cross(v))) / sw;
  }
}

bool NonlinearProblem::operator()(const double* x, double* r, double* jacobian) const {
  const Model& m = model_;
  std::fill(r, r + NUM_RESIDUALS, 0.0);
  if (jacobian != nullptr) std::fill(jacobian, jacobian + NUM_RESIDUALS * NUM_PARAMETERS, 0.0);
  for (int j = 0; j < m.num_joints; ++j) q_[j] = free_[j] ? x[j] : held_[j];
  forwardKinematics(m, q_.data(), frames_.data());
  tcpRows(r, jacobian);
  couplingRows(q_.data(), r, jacobian);
  limitRows(q_.data(), r, jacobian);
  motionRows(q_.data(), r, jacobian);
  singularRows(q_.data(), r, jacobian);
  for (int i = 0; i < NUM_RESIDUALS; ++i)
    if (!std::isfinite(r[i])) return false;
  return true;
}

}  // namespace hrik
