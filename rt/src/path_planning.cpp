#include "hrik_rt/path_planning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "hrik/model/validity.h"

namespace hrik::rt {

bool PathFrame::assign(const Model& m, const PathFrame& from) {
  if (from.n > capacity(m) || from.n > from.capacity(m)) return false;
  seq = from.seq, utime_us = from.utime_us, arrival_ns = from.arrival_ns, n = from.n;
  std::copy_n(from.pose.begin(), static_cast<std::size_t>(n) * m.num_arms, pose.begin());
  return true;
}

PathPlanning::PathPlanning(Runtime& runtime, const WholeBodyPathPlanOptions& options)
    : runtime_(runtime),
      model_(runtime.model()),
      planner_(runtime.model(), runtime.solverSettings(), std::max(1, runtime.pathCapacity()), options),
      retiming_(planner_.maxTargets() + 1),
      velocity_(runtime.interpolator().velocityLimits()),
      acceleration_(runtime.interpolator().accelerationLimits()) {
  incoming_.reserve(model_, planner_.maxTargets());
  working_.reserve(model_, planner_.maxTargets());
}

void PathPlanning::submit(const PathFrame& path) {
  bool replaced;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!incoming_.assign(model_, path)) return;  // the gate lets no longer path through
    replaced = pending_;
    pending_ = true;
  }
  if (replaced) runtime_.stats().counters.bump(Counter::kPathsSuperseded);
  wake_.notify_one();
}

bool PathPlanning::planPending() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!pending_) return false;
    std::swap(incoming_, working_);  // swaps the buffers, copies nothing
    pending_ = false;
    busy_ = true;
  }
  LatestValue<PlannedPath>* plans = runtime_.plannedPaths();
  if (plans == nullptr) return busy_ = false, false;  // a runtime without paths: nothing to hand the plan to
  const Model& m = model_;
  PlannedPath& out = plans->writeSlot();
  const JointVector<double> start = runtime_.goalForPlanning();
  std::copy(start.begin(), start.begin() + m.num_joints, out.start());
  last_result_ = planner_.plan(start.data(), true, working_.pose.data(), working_.n, out.rowJoints(m, 0));
  out.seq = working_.seq;
  out.utime_us = working_.utime_us;
  out.arrival_ns = working_.arrival_ns;
  out.n = working_.n;
  out.flagged = last_result_.flagged;
  LinkFrames<double> frames;
  const ValidityTolerances tolerances;  // the solvers' defaults: a reached row is exact to 1e-9
  for (int t = 0; t < out.n; ++t) {
    const Pose<double>* targets[kMaxArms] = {};
    for (int a = 0; a < m.num_arms; ++a) targets[a] = &working_.pose[static_cast<std::size_t>(t) * m.num_arms + a];
    const ValidityReport r = checkValidity(m, out.rowJoints(m, t), targets, tolerances, frames);
    out.row[t] = PlannedRow{r.valid, r.position_error, r.rotation_error};
  }
  // The planner's contract says every row is within the limits; a row that
  // is not even finite would be a bug, and no command of it is ever made.
  bool finite = true;
  for (std::size_t k = 0; k < static_cast<std::size_t>(out.n + 1) * m.num_joints; ++k) finite = finite && std::isfinite(out.q[k]);
  // The pace, from the start on: the robot moves onto the first row at the
  // pace its limits allow (a lead-in), the path's clock starting there.
  // Without a schedule (it cannot fit), the path's own.
  out.steps = !finite ? 0
                      : retiming_.retime(m, runtime_.solverSettings().continuity, out.q.data(), out.n + 1,
                                         runtime_.ikPeriodNs() * 1e-9, velocity_.data(), acceleration_.data(),
                                         out.schedule.data(), static_cast<int>(out.schedule.size()), 1);
  if (out.steps == 0) {
    out.steps = std::min(out.n + 1, static_cast<int>(out.schedule.size()));
    for (int k = 0; k < out.steps; ++k) out.schedule[k] = k;
  }
  bool superseded;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    superseded = pending_;
  }
  Counters& c = runtime_.stats().counters;
  if (!finite) {
    c.bump(Counter::kPathsUnplayable);
  } else if (superseded) {
    c.bump(Counter::kPathsSuperseded);
  } else {
    plans->publish();
    c.bump(Counter::kPathsPlanned);
  }
  busy_ = false;
  return true;
}

void PathPlanning::run(const std::atomic<bool>& stop) {
  while (!stop.load()) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(50), [&] { return pending_; });
    }
    if (stop.load()) break;
    planPending();
  }
}

}  // namespace hrik::rt
