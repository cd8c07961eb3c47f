#include "hrik_rt/ik_task.h"

#include <algorithm>
#include <cmath>

#include "hrik_rt/clock.h"

namespace hrik::rt {

IkTask::IkTask(const Model& model, const SolverSettings& settings, const double* q_start)
    : model_(model), solver_(model, settings) {
  for (int j = 0; j < model_.num_joints; ++j) last_[j] = q_start[j];
  applyPassiveCouplings(model_, last_.data());
}

void IkTask::run(const TargetFrame& target, const JointStateFrame* measured, IkOutput& out) {
  const Pose<double>* targets[kMaxArms] = {};
  const Pose<double>* previous[kMaxArms] = {};
  bool previous_known = have_last_targets_;
  for (int a = 0; a < model_.num_arms; ++a) {
    targets[a] = target.active[a] ? &target.pose[a] : nullptr;
    previous[a] = last_active_[a] ? &last_targets_[a] : nullptr;
    if (target.active[a] && !last_active_[a]) previous_known = false;
  }
  const double* q_init = measured ? measured->q.data() : last_.data();

  solver_.setBudget(SolveBudget{target.max_iterations, target.restarts});  // the message's numbers mean the same
  const std::int64_t t0 = monotonicNs();
  const SolveResult& r = solver_.solve(targets, q_init, last_.data(), previous_known ? previous : nullptr);
  const std::int64_t t1 = monotonicNs();

  out.seq = target.seq;
  out.utime_us = target.utime_us;
  out.arrival_ns = target.arrival_ns;
  out.iterations = r.iterations;
  out.restarts = r.restarts;
  out.solve_time_us = (t1 - t0) * 1e-3;
  out.position_error = r.report.position_error;
  out.rotation_error = r.report.rotation_error;
  out.valid = r.status == SolveStatus::kSolved;
  out.status = targetStatusOf(r.status);
  if (out.valid) {
    // A solution that differs from the last one only by rounding (a target
    // sent again) keeps the last one bit for bit: the command stays still.
    double change = 0.0;
    for (int j = 0; j < model_.num_joints; ++j) change = std::max(change, std::abs(r.q[j] - last_[j]));
    if (change > kStillTolerance) last_ = r.q;
    for (int a = 0; a < model_.num_arms; ++a) {
      last_active_[a] = target.active[a];
      last_targets_[a] = target.pose[a];
    }
    have_last_targets_ = true;
  }
  out.q = last_;  // the last valid solution: what the loop keeps commanding
}

void IkTask::restartFrom(const double* q) {
  for (int j = 0; j < model_.num_joints; ++j) last_[j] = q[j];
  applyPassiveCouplings(model_, last_.data());
  last_active_.fill(false);
  have_last_targets_ = false;
}

bool IkTask::warmUp() {
  if (!have_last_targets_) return false;
  const Pose<double>* targets[kMaxArms] = {};
  for (int a = 0; a < model_.num_arms; ++a) targets[a] = last_active_[a] ? &last_targets_[a] : nullptr;
  solver_.solve(targets, last_.data(), last_.data(), targets);
  return true;
}

}  // namespace hrik::rt
