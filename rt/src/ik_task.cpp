#include "hrik_rt/ik_task.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>

#include "hrik/solve/limit_room.h"
#include "hrik_rt/clock.h"

namespace hrik::rt {

namespace {

// The warm-up solve runs its first stage only.
class PassedDeadline final : public Deadline {
 public:
  bool passed() const override { return true; }
};
const PassedDeadline kPassed;

// The value of `values` whose toString is name.
template <class E>
bool fromName(const char* name, std::initializer_list<E> values, E* out) {
  for (E e : values) {
    if (std::strcmp(name, toString(e)) == 0) {
      *out = e;
      return true;
    }
  }
  return false;
}

}  // namespace

const char* toString(ReconfigurationPolicy p) {
  switch (p) {
    case ReconfigurationPolicy::kHold: return "hold";
    case ReconfigurationPolicy::kMove: return "move";
  }
  return "?";
}

bool reconfigurationPolicyFromName(const char* name, ReconfigurationPolicy* out) {
  return fromName(name, {ReconfigurationPolicy::kHold, ReconfigurationPolicy::kMove}, out);
}

const char* toString(HoldEnd e) {
  switch (e) {
    case HoldEnd::kNearest: return "nearest";
    case HoldEnd::kRoomiest: return "roomiest";
  }
  return "?";
}

bool holdEndFromName(const char* name, HoldEnd* out) {
  return fromName(name, {HoldEnd::kNearest, HoldEnd::kRoomiest}, out);
}

GoalChange goalChangeOf(bool acquiring, SolveStatus s, ReconfigurationPolicy p, bool near_miss) {
  if (!isValid(s)) return GoalChange::kNone;          // unreachable: the last goal stays
  if (acquiring) return GoalChange::kMove;            // from wherever the command is: off the path
  if (s == SolveStatus::kSolved) return GoalChange::kFollow;
  if (near_miss) return GoalChange::kFollowFlagged;   // a little beyond the bound: lag, not stop or leave
  return p == ReconfigurationPolicy::kMove ? GoalChange::kMove : GoalChange::kNone;  // a reconfiguration
}

IkTask::IkTask(const Model& model, const SolverSettings& settings, const double* q_start,
               ReconfigurationPolicy policy, std::int64_t hold_ns, double follow_steps, HoldEnd hold_end)
    : model_(model),
      solver_(model, settings),
      policy_(policy),
      hold_ns_(std::max<std::int64_t>(0, hold_ns)),
      follow_steps_(std::isfinite(follow_steps) ? std::clamp(follow_steps, 1.0, kMaxFollowSteps) : 1.0),
      hold_end_(hold_end) {
  for (int j = 0; j < model_.num_joints; ++j) last_[j] = q_start[j];
  applyPassiveCouplings(model_, last_.data());
}

void IkTask::run(const TargetFrame& target, const JointStateFrame* measured, const Deadline& deadline,
                 IkOutput& out) {
  const Pose<double>* targets[kMaxArms] = {};
  const Pose<double>* previous[kMaxArms] = {};
  bool previous_known = have_last_targets_;
  for (int a = 0; a < model_.num_arms; ++a) {
    targets[a] = target.active[a] ? &target.pose[a] : nullptr;
    previous[a] = last_active_[a] ? &last_targets_[a] : nullptr;
    if (target.active[a] && !last_active_[a]) previous_known = false;
  }
  const double* q_init = measured ? measured->q.data() : last_.data();
  const bool acquire = !tracking_;
  // A hold lasts hold_ns_ of the targets' arrival time from the first target
  // held: a reconfiguration that arrives later is not held again, the path
  // has moved on. (The sender's stamps are not used: they need not be
  // monotonic.)
  const bool hold_over = !acquire && policy_ == ReconfigurationPolicy::kHold &&
                         target.arrival_ns - (held_ ? held_since_ns_ : target.arrival_ns) >= hold_ns_;

  // The message's numbers mean the same as the budget's.
  const SolveBudget budget{target.max_iterations, target.restarts, &deadline, acquire};
  solver_.setBudget(budget);
  const std::int64_t t0 = monotonicNs();
  // Acquiring: a cold solve, nothing to continue. Tracking: continue the last
  // goal, starting from where its motion continued leads while the targets
  // move (a target sent again is answered from the last goal, so the command
  // stays still); an arm without a target stays where the last goal has it.
  JointVector<double> predicted = last_;
  if (have_last_step_ && previous_known && targetMotion(targets, previous, model_.num_arms) > 0.0)
    continueMotion(model_, last_.data(), last_step_.data(), targets, predicted.data());
  const SolveResult* r = acquire ? &solver_.solve(targets, q_init)
                                 : &solver_.solve(targets, predicted.data(), last_.data(),
                                                  previous_known ? previous : nullptr);
  SolveStatus status = r->status;
  int iterations = r->iterations, restarts = r->restarts;
  bool cut_short = r->cut_short;
  // A reconfiguration within follow_steps_ of the last goal: followed,
  // flagged, whatever the policy and the hold.
  const auto nearMiss = [&](const SolveResult& x, SolveStatus s) {
    return !acquire && s == SolveStatus::kReconfiguration &&
           largestStep(model_, x.q.data(), last_.data(), solver_.settings().continuity) <= follow_steps_;
  };
  bool near_miss = nearMiss(*r, status);
  bool reacquired = false;
  if (!acquire && status != SolveStatus::kSolved && !near_miss && (held_ || !isValid(status) || hold_over)) {
    // Not followed, and a hold goes on, or nothing valid was found within
    // reach of the last goal, or a hold is over (at once, with a hold time
    // of 0). The candidates: the tracking solve's reconfiguration; while a
    // hold lasts, the hold's own continuation (each held target solved from
    // the one before's solution, so it follows the path while the command
    // stands); a cold search (an acquisition, each arm at its roomiest
    // solution, within what is left of the deadline) only if neither is
    // valid. The one nearest the last goal is taken (a hold ends in the
    // shortest move the task knows of, not wherever a cold search lands),
    // unless the hold-end rule takes the roomier acquisition's. What it is
    // beyond one step is a reconfiguration, for the policy (moved to once
    // the hold is over); the robot program sees the jump either way.
    double nearest_step = INFINITY;
    const auto consider = [&](const SolveResult& x) {
      if (!isValid(x.status)) return false;
      const double step = largestStep(model_, x.q.data(), last_.data(), solver_.settings().continuity);
      if (step >= nearest_step) return false;
      nearest_step = step;
      return true;
    };
    const SolveResult* best = nullptr;
    if (consider(*r)) {
      tracking_result_ = *r;  // r is the solver's, overwritten by the next solve
      best = &tracking_result_;
    }
    // The continuation holds an arm without a target where it holds it, not
    // at the held goal: it is used only while the same arms have targets.
    bool same_arms = held_;
    const Pose<double>* continued[kMaxArms] = {};
    for (int a = 0; a < model_.num_arms; ++a) {
      continued[a] = held_active_[a] ? &held_targets_[a] : nullptr;
      if (target.active[a] != held_active_[a]) same_arms = false;
    }
    const bool continue_hold = same_arms && !deadline.passed();
    cut_short = cut_short || (same_arms && !continue_hold);
    if (continue_hold) {
      const SolveResult& h = solver_.solve(targets, held_continuation_.data(), held_continuation_.data(), continued);
      iterations += h.iterations, restarts += h.restarts;
      cut_short = cut_short || h.cut_short;
      if (isValid(h.status)) continueHold(h.q, target);
      if (consider(h)) best = &h;
    }
    const auto coldSearch = [&]() -> const SolveResult& {
      SolveBudget cold = budget;
      cold.acquire = true;
      solver_.setBudget(cold);
      const SolveResult& c = solver_.solve(targets, q_init);
      iterations += c.iterations, restarts += c.restarts;
      cut_short = cut_short || c.cut_short;
      return c;
    };
    if (!best) {
      const SolveResult& c = coldSearch();
      if (consider(c)) best = &c;
      else r = &c;  // nothing valid: its status is the answer
    } else if (hold_over && hold_end_ == HoldEnd::kRoomiest && nearest_step > follow_steps_) {
      // A hold ends in a move: to the acquisition's solution instead, where
      // that has more room to the limits than the nearest.
      if (best != &tracking_result_) {
        nearest_result_ = *best;  // the solver's, overwritten by the next solve
        best = &nearest_result_;
      }
      if (deadline.passed()) {
        cut_short = true;
      } else {
        const SolveResult& c = coldSearch();
        if (isValid(c.status) && limitRoom(model_, c.q.data(), targets) > limitRoom(model_, best->q.data(), targets)) {
          best = &c;
          nearest_step = largestStep(model_, c.q.data(), last_.data(), solver_.settings().continuity);
        }
      }
    }
    if (best) {
      r = best;
      status = statusOf(true, nearest_step);  // best is valid
    } else {
      status = r->status;
    }
    near_miss = nearMiss(*r, status);
    reacquired = hold_over && status == SolveStatus::kReconfiguration && !near_miss;
  }
  const std::int64_t t1 = monotonicNs();

  out.seq = target.seq;
  out.utime_us = target.utime_us;
  out.arrival_ns = target.arrival_ns;
  out.path_row = -1;
  out.iterations = iterations;
  out.restarts = restarts;
  out.solve_time_us = (t1 - t0) * 1e-3;
  out.position_error = r->report.position_error;
  out.rotation_error = r->report.rotation_error;
  out.valid = isValid(status);
  out.acquired = acquire && out.valid;
  out.status = targetStatusOf(status);
  out.reacquired_after_hold = reacquired;
  out.near_miss_followed = near_miss;
  out.cut_short = cut_short;
  // A hold that is over moves to what it found, flagged.
  out.goal = goalChangeOf(acquire, status, hold_over ? ReconfigurationPolicy::kMove : policy_, near_miss);
  // Valid: track on from the goal (a held reconfiguration's too). Not: the
  // next reachable target is acquired.
  tracking_ = out.valid;
  // A reconfiguration held starts a hold or goes on with it; anything else ends it.
  const bool held = status == SolveStatus::kReconfiguration && out.goal == GoalChange::kNone;
  if (held && !held_) {
    held_since_ns_ = target.arrival_ns;
    continueHold(r->q, target);  // the hold's continuation starts at its first reconfiguration
  }
  held_ = held;
  if (out.goal == GoalChange::kNone) have_last_step_ = false;  // the command stands: no motion to continue
  if (out.goal != GoalChange::kNone) {
    // A solution that differs from the last one only by rounding (a target
    // sent again) keeps the last one bit for bit: the command stays still.
    double change = 0.0;
    for (int j = 0; j < model_.num_joints; ++j) change = std::max(change, std::abs(r->q[j] - last_[j]));
    have_last_step_ = out.goal == GoalChange::kFollow && change > kStillTolerance;
    for (int j = 0; j < model_.num_joints; ++j) last_step_[j] = have_last_step_ ? r->q[j] - last_[j] : 0.0;
    if (change > kStillTolerance) last_ = r->q;
    else if (out.goal == GoalChange::kFollow) out.goal = GoalChange::kNone;
    for (int a = 0; a < model_.num_arms; ++a) {
      last_active_[a] = target.active[a];
      last_targets_[a] = target.pose[a];
    }
    have_last_targets_ = true;
  }
  out.q = last_;  // the goal the loop commands
}

void IkTask::play(const PlannedPath& path, double before, double at, std::int64_t now_ns, IkOutput& out) {
  JointVector<double> goal;
  rowAt(model_, path.q.data(), path.n + 1, at, goal.data());
  const double* q = goal.data();
  const int row = std::min(PlannedPath::targetAnswered(at), path.n - 1);
  PlannedRow planned = path.row[row];
  for (int r = before < 0 ? 0 : PlannedPath::targetAnswered(before) + 1; r < row; ++r) {  // rows passed within the period
    planned.reached = planned.reached && path.row[r].reached;
    planned.position_error = std::max(planned.position_error, path.row[r].position_error);
    planned.rotation_error = std::max(planned.rotation_error, path.row[r].rotation_error);
  }
  const double step = largestStep(model_, q, last_.data(), solver_.settings().continuity);
  const bool in_step = withinStepBound(step);
  out = IkOutput();
  out.seq = path.seq;
  out.utime_us = path.utime_us;
  out.arrival_ns = now_ns;
  out.path_row = row;
  out.valid = planned.reached;
  out.status = !in_step ? TargetStatus::kReconfiguration : planned.reached ? TargetStatus::kSolved
                                                                           : TargetStatus::kUnreachable;
  out.goal = in_step ? GoalChange::kFollow : step <= follow_steps_ ? GoalChange::kFollowFlagged : GoalChange::kMove;
  out.near_miss_followed = out.goal == GoalChange::kFollowFlagged;
  out.position_error = planned.position_error;
  out.rotation_error = planned.rotation_error;
  tracking_ = true;
  held_ = false;
  have_last_step_ = false;
  have_last_targets_ = false;
  double change = 0.0;
  for (int j = 0; j < model_.num_joints; ++j) change = std::max(change, std::abs(q[j] - last_[j]));
  if (change > kStillTolerance) {
    for (int j = 0; j < model_.num_joints; ++j) last_[j] = q[j];
  } else if (out.goal == GoalChange::kFollow) {
    out.goal = GoalChange::kNone;  // the row repeats the goal: the command stays still
  }
  out.q = last_;
}

void IkTask::continueHold(const JointVector<double>& q, const TargetFrame& target) {
  held_continuation_ = q;
  for (int a = 0; a < model_.num_arms; ++a) held_active_[a] = target.active[a], held_targets_[a] = target.pose[a];
}

void IkTask::restartFrom(const double* q) {
  for (int j = 0; j < model_.num_joints; ++j) last_[j] = q[j];
  applyPassiveCouplings(model_, last_.data());
  last_active_.fill(false);
  have_last_targets_ = false;
  have_last_step_ = false;
  tracking_ = false;
  held_ = false;
}

bool IkTask::warmUp() {
  if (!have_last_targets_) return false;
  const Pose<double>* targets[kMaxArms] = {};
  for (int a = 0; a < model_.num_arms; ++a) targets[a] = last_active_[a] ? &last_targets_[a] : nullptr;
  solver_.setBudget(SolveBudget{SolveBudget::kConfigured, SolveBudget::kNoRestarts, &kPassed, false});
  solver_.solve(targets, last_.data(), last_.data(), targets);
  return true;
}

}  // namespace hrik::rt
