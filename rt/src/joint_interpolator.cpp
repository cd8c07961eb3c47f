#include "hrik_rt/joint_interpolator.h"

#include <algorithm>
#include <cmath>

namespace hrik::rt {

namespace {
// Halvings tried before a cycle holds instead: bounded work per cycle.
constexpr int kMaxStepHalvings = 12;
}  // namespace

JointInterpolator::JointInterpolator(const Model& model, const InterpolatorOptions& options)
    : model_(model), options_(options) {
  for (int j = 0; j < model_.num_joints; ++j) {
    const double v = model_.joints[j].velocity;
    vmax_[j] = options_.velocity_scale * (std::isfinite(v) && v > 0 ? v : options_.default_velocity);
  }
}

bool JointInterpolator::reset(const double* q) {
  for (int j = 0; j < model_.num_joints; ++j) q_[j] = std::isfinite(q[j]) ? q[j] : 0.0;
  // Twice: variable limits depend on joints clamped in the first pass.
  // min/max rather than std::clamp: a table may give lower > upper.
  for (int pass = 0; pass < 2; ++pass) {
    for (int j = 0; j < model_.num_joints; ++j) {
      const JointRange r = jointLimits(model_, j, q_.data());
      q_[j] = std::min(std::max(q_[j], r.lower), r.upper);
    }
    applyPassiveCouplings(model_, q_.data());
  }
  v_.fill(0.0);
  goal_ = q_;
  return limitViolation(model_, q_.data()) <= 0.0;
}

bool JointInterpolator::setGoal(const double* q) {
  for (int j = 0; j < model_.num_joints; ++j)
    if (!std::isfinite(q[j])) return false;
  std::copy(q, q + model_.num_joints, goal_.begin());
  return true;
}

bool JointInterpolator::safe(const JointVector<double>& q_next, double dt) const {
  for (int j = 0; j < model_.num_joints; ++j) {
    if (!std::isfinite(q_next[j])) return false;
    // Beyond a limit (its own limits at q_next: a variable limit moves with
    // its source joint even when this joint stands still) only if it was
    // further beyond before, i.e. the step moves it back.
    const JointRange next = jointLimits(model_, j, q_next.data());
    const double beyond_next = std::max(next.lower - q_next[j], q_next[j] - next.upper);
    if (beyond_next > 0.0) {
      const JointRange now = jointLimits(model_, j, q_.data());
      const double beyond_now = std::max(now.lower - q_[j], q_[j] - now.upper);
      if (beyond_next >= beyond_now) return false;
    }
    if (std::abs(q_next[j] - q_[j]) > vmax_[j] * dt * (1.0 + 1e-12)) return false;
  }
  return true;
}

void JointInterpolator::step(double dt) {
  const double a = options_.acceleration;
  JointVector<double> v_next{};
  for (int j = 0; j < model_.num_joints; ++j) {
    if (model_.joints[j].passive) continue;
    const double e = goal_[j] - q_[j];
    // Fastest speed from which the joint can still stop at the goal.
    const double cap = std::min(vmax_[j], std::sqrt(2.0 * a * std::abs(e)));
    const double wanted = std::clamp(e / dt, -cap, cap);
    v_next[j] = std::clamp(std::clamp(wanted, v_[j] - a * dt, v_[j] + a * dt), -vmax_[j], vmax_[j]);
  }
  double scale = 1.0;
  for (int h = 0; h <= kMaxStepHalvings; ++h, scale *= 0.5) {
    JointVector<double> q_next = q_;
    for (int j = 0; j < model_.num_joints; ++j)
      if (!model_.joints[j].passive) q_next[j] = q_[j] + scale * v_next[j] * dt;
    applyPassiveCouplings(model_, q_next.data());
    if (!safe(q_next, dt)) continue;
    for (int j = 0; j < model_.num_joints; ++j) v_[j] = (q_next[j] - q_[j]) / dt;
    q_ = q_next;
    return;
  }
  v_.fill(0.0);  // nothing safe: hold
}

}  // namespace hrik::rt
