#include "hrik_rt/runtime.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hrik_rt/clock.h"
#include "hrik_rt/forecast_deadline.h"

namespace hrik::rt {

namespace {

// The solver's step bound is over the IK period this runtime runs.
SolverSettings withPeriod(SolverSettings s, std::int64_t ik_period_ns) {
  s.continuity.period = ik_period_ns * 1e-9;
  return s;
}

// A measure for a float field of the command: a finite target can be
// further away than a float holds (1e38 m), and the field must stay finite.
float toReportedFloat(double x) {
  constexpr double kMax = std::numeric_limits<float>::max();
  return static_cast<float>(std::isnan(x) ? kMax : std::clamp(x, -kMax, kMax));
}

std::int64_t warmupNs(const RuntimeOptions& o, std::int64_t ik_period_ns) {
  return std::clamp<std::int64_t>(o.ik_warmup_ns, 0, ik_period_ns / 2);
}

}  // namespace

Runtime::Runtime(const Model& model, const SolverSettings& solver, const RuntimeOptions& options,
                 const double* q_start)
    : model_(model),
      options_(options),
      loop_period_ns_(1000000000LL / std::max(1, options.loop_hz)),
      ik_period_ns_(loop_period_ns_ * std::max(1, options.ik_divider)),
      // Never past the period: the next cycle's warm-up starts there.
      ik_deadline_ns_(std::clamp<std::int64_t>(options.ik_deadline_ns, 0,
                                               ik_period_ns_ - warmupNs(options, ik_period_ns_))),
      continuity_(withPeriod(solver, ik_period_ns_).continuity),
      stats_(loop_period_ns_, ik_period_ns_),
      ik_(model, withPeriod(solver, ik_period_ns_), q_start, options.on_reconfiguration, options.hold_ns,
          options.follow_steps, options.hold_end),
      interpolator_(model, options.interpolator) {
  start_valid_ = interpolator_.reset(ik_.lastSolution().data());
  answered_.q = interpolator_.position();
  goals_.writeSlot() = ik_.lastSolution();
  goals_.publish();
  path_capacity_ = std::clamp(options.path_capacity, 0, kMaxPathTargets);
  if (path_capacity_ > 0) {
    plans_ = std::make_unique<LatestValue<PlannedPath>>();
    plans_->forEachSlot([&](PlannedPath& p) { p.reserve(model_, path_capacity_); });
  }
}

JointVector<double> Runtime::goalForPlanning() {
  goals_.update();
  return goals_.read();
}

Runtime::~Runtime() { stop(); }

void Runtime::start(std::vector<std::string>* report) {
  if (running_.exchange(true)) return;
  if (options_.lock_memory) {
    const std::string line = lockMemory(&memory_locked_);
    if (report) report->push_back(line);
  }
  // Both threads share one timeline; the first cycle is far enough ahead
  // for them to finish their start-up.
  t0_ns_ = monotonicNs() + 50000000;
  loop_ = std::thread([this] { loopThread(); });
  ik_thread_ = std::thread([this] { ikThread(); });
  // Wait for both start-up lines (threads report before their first cycle).
  while (!(loop_ready_.load() && ik_ready_.load()) && monotonicNs() < t0_ns_) sleepUntil(monotonicNs() + 1000000);
  if (report) {
    report->push_back(loop_ready_.load() ? loop_report_ : "hrik-loop: no start-up report before the first cycle");
    report->push_back(ik_ready_.load() ? ik_report_ : "hrik-ik: no start-up report before the first cycle");
  }
  // The threads' stacks are mapped and touched: what is mapped later (the
  // LCM library's buffers, sized by what senders claim) is locked only as
  // it is used.
  if (memory_locked_) {
    const std::string line = lockFutureMemoryOnFault();
    if (report) report->push_back(line);
  }
}

void Runtime::stop() {
  if (!running_.exchange(false)) return;
  if (loop_.joinable()) loop_.join();
  if (ik_thread_.joinable()) ik_thread_.join();
}

void Runtime::ikThread() {
  bool fifo = false;
  std::string line = applyThreadSetup("hrik-ik", options_.ik_thread, &fifo);
  fifo_ik_ = fifo;
  prefaultStack();
  ik_report_ = line;
  ik_ready_.store(true);
  if (options_.on_rt_thread_start) options_.on_rt_thread_start("hrik-ik");
  // IK cycle n starts ik_lead before loop cycle n * ik_divider.
  const std::int64_t lead = std::clamp<std::int64_t>(options_.ik_lead_ns, 0, ik_period_ns_ - 1);
  std::int64_t deadline = t0_ns_ + ik_period_ns_ - lead;
  const std::int64_t warmup = warmupNs(options_, ik_period_ns_);
  // A fixed point of the cycle, one stage ahead (forecast_deadline.h).
  MonotonicForecastDeadline solve_deadline;
  while (running_.load(std::memory_order_relaxed)) {
    if (warmup > 0) {
      // After 10 ms asleep the first solve runs several times slower than
      // the next (docs/runtime.md); spend that on a throw-away solve, then
      // poll the clock to the deadline rather than risk a second wake-up.
      if (!waitUntilWhile(deadline - warmup, options_.ik_thread.spin_ns, running_)) break;
      ik_.warmUp();
    }
    if (!waitUntilWhile(deadline, options_.ik_thread.spin_ns + warmup, running_)) break;
    const std::int64_t woke = monotonicNs();
    stats_.ik_jitter.record(woke - deadline);
    solve_deadline.start(woke, deadline + ik_deadline_ns_);
    ikCycle(woke, solve_deadline);
    deadline += ik_period_ns_;
    // Overran whole periods: count them and skip ahead (no burst of late cycles).
    const std::int64_t now = monotonicNs();
    if (now > deadline) {
      const std::int64_t missed = (now - deadline) / ik_period_ns_ + 1;
      for (std::int64_t k = 0; k < missed && k < 1000; ++k) stats_.counters.bump(Counter::kIkOverruns);
      deadline += missed * ik_period_ns_;
    }
  }
}

void Runtime::ikCycle(std::int64_t woke, const Deadline& deadline) {
  // The command came to rest after a watchdog stop: solve on from there,
  // not from a goal it never reached.
  if (rest_after_stop_.update()) {
    ik_.restartFrom(rest_after_stop_.read().data());
    publishGoal();  // a path is planned from where the command came to rest
  }
  // The watchdog stopped the command (maybe not at rest yet): acquire anew.
  const std::int64_t stops = watchdog_stops_.load(std::memory_order_acquire);
  if (stops != stops_seen_) {
    stops_seen_ = stops;
    ik_.reacquire();
  }
  const bool fresh = targets_.update();
  if (fresh) newest_target_arrival_ns_ = targets_.read().arrival_ns;
  if (plans_ && plans_->update()) {
    if (playing_) stats_.counters.bump(Counter::kPathsSuperseded);  // the one playing: replaced
    // A plan of a path sent before the newest streamed target is not played:
    // the stream has moved the robot on.
    playing_ = plans_->read().arrival_ns > newest_target_arrival_ns_;
    play_step_ = 0;
    counted_row_ = flagged_row_ = moved_to_row_ = -1;
    if (!playing_) stats_.counters.bump(Counter::kPathsPreempted);
  }
  if (playing_) {
    const PlannedPath& p = plans_->read();
    if (fresh && targets_.read().arrival_ns > p.arrival_ns) {
      // A streamed target after the path: the stream takes over.
      playing_ = false;
      stats_.counters.bump(Counter::kPathsPreempted);
    } else {
      // A row moved to, flagged, stays the goal until the command is there:
      // a plan that begins where the robot is not (it moved while the path
      // was planned, or stood elsewhere) begins with a flagged move to its
      // first row, and the path is played from there, whole, at its
      // schedule's pace; so is the rest after a flagged step of the plan.
      const bool waiting = moved_to_row_ >= 0 && arrived_row_.load(std::memory_order_acquire) != moved_to_row_;
      if (!waiting) moved_to_row_ = -1;
      const int step = waiting ? play_step_ - 1 : play_step_;
      IkOutput& out = ik_output_.writeSlot();
      ik_.play(p, step > 0 ? p.schedule[step - 1] : -1.0, p.schedule[step], woke, out);
      if (out.status == TargetStatus::kReconfiguration) moved_to_row_ = out.path_row;
      // Each row counted once, however long it plays (held: those passed within a period too).
      if (out.status == TargetStatus::kReconfiguration && out.path_row != flagged_row_) {
        flagged_row_ = out.path_row;
        stats_.counters.bump(Counter::kPathRowsFlagged);
      }
      if (out.path_row != counted_row_) {
        for (int r = counted_row_ + 1; r <= out.path_row; ++r)
          if (!p.row[r].reached) stats_.counters.bump(Counter::kPathRowsHeld);
        counted_row_ = out.path_row;
      }
      ik_output_.publish();
      publishGoal();
      if (!waiting && ++play_step_ >= p.steps) {
        playing_ = false;
        stats_.counters.bump(Counter::kPathsPlayed);
      }
      return;
    }
  }
  if (!fresh) return;  // no target the IK task has not seen
  const TargetFrame& t = targets_.read();
  joint_states_.update();
  const JointStateFrame& js = joint_states_.read();
  const bool measured = js.arrival_ns > 0 && woke - js.arrival_ns <= options_.joint_state_max_age_ns;
  IkOutput& out = ik_output_.writeSlot();
  ik_.run(t, measured ? &js : nullptr, deadline, out);
  stats_.ik_compute.record(static_cast<std::int64_t>(out.solve_time_us * 1e3));
  stats_.counters.bump(!out.valid                                        ? Counter::kUnreachable
                       : out.status == TargetStatus::kReconfiguration ? Counter::kReconfigurations
                                                                      : Counter::kSolved);
  if (out.reacquired_after_hold) stats_.counters.bump(Counter::kHoldReacquisitions);
  if (out.near_miss_followed) stats_.counters.bump(Counter::kNearMissesFollowed);
  if (out.cut_short) stats_.counters.bump(Counter::kSearchesCutShort);
  ik_output_.publish();
  publishGoal();
}

void Runtime::publishGoal() {
  goals_.writeSlot() = ik_.lastSolution();
  goals_.publish();
}

void Runtime::runCycle(std::int64_t tick, std::int64_t now_ns, const Deadline& ik_deadline) {
  manual_ = true;
  const int divider = std::max(1, options_.ik_divider);
  if (tick > 0 && tick % divider == 0) {
    const std::int64_t lead = std::clamp<std::int64_t>(options_.ik_lead_ns, 0, ik_period_ns_ - 1);
    ikCycle(now_ns - lead, ik_deadline);
  }
  loopCycle(tick, now_ns);
}

void Runtime::loopThread() {
  bool fifo = false;
  std::string line = applyThreadSetup("hrik-loop", options_.loop_thread, &fifo);
  fifo_loop_ = fifo;
  prefaultStack();
  loop_report_ = line;
  loop_ready_.store(true);
  if (options_.on_rt_thread_start) options_.on_rt_thread_start("hrik-loop");
  std::int64_t deadline = t0_ns_;
  for (std::int64_t tick = 0; running_.load(std::memory_order_relaxed); ++tick) {
    if (!waitUntilWhile(deadline, options_.loop_thread.spin_ns, running_)) break;
    const std::int64_t woke = monotonicNs();
    stats_.loop_jitter.record(woke - deadline);
    loopCycle(tick, woke);
    const std::int64_t done = monotonicNs();
    stats_.loop_compute.record(done - woke);
    deadline += loop_period_ns_;
    if (done > deadline) {
      const std::int64_t missed = (done - deadline) / loop_period_ns_ + 1;
      for (std::int64_t k = 0; k < missed && k < 1000; ++k) stats_.counters.bump(Counter::kLoopOverruns);
      deadline += missed * loop_period_ns_;
      tick += missed;
    }
  }
}

void Runtime::loopCycle(std::int64_t tick, std::int64_t now_ns) {
  const double dt = loop_period_ns_ * 1e-9;
  bool answered_now = false;
  // An answer to a target older than the watchdog (the IK task was late by
  // that much) is not taken, but its arrival counts: the watchdog below trips
  // on it as on silence (the first answer after start too), the command
  // brakes or stays at rest, and the IK task acquires the next target afresh.
  if (ik_output_.update()) {
    const IkOutput& out = ik_output_.read();
    if (now_ns - out.arrival_ns <= options_.watchdog_ns) {
      answered_ = out;
      takeGoal(out);
      answered_now = true;
    }
    last_arrival_ns_ = out.arrival_ns;
    any_target_ = true;
  }
  // Watchdog: targets stopped coming. Every joint brakes to rest within its
  // acceleration limit and holds there until a new valid solution.
  const bool stale = any_target_ && now_ns - last_arrival_ns_ > options_.watchdog_ns;
  if (stale && !holding_.load(std::memory_order_relaxed)) {
    stats_.counters.bump(Counter::kWatchdogTrips);
    interpolator_.brake();
    rest_reported_ = false;
    reconfiguring_ = near_miss_ = false;  // braking, not moving to a goal
    stopped_ = true;
    watchdog_stops_.fetch_add(1, std::memory_order_release);
  }
  holding_.store(stale, std::memory_order_relaxed);

  interpolator_.step(dt);
  // A flagged move ends at its goal, or once the command has followed the
  // goals in step for a whole IK period (ticks between segments, which
  // approach the goal point to point, are not counted).
  if (reconfiguring_) {
    if (interpolator_.position() == interpolator_.goal()) {
      reconfiguring_ = near_miss_ = false;
    } else if (interpolator_.following()) {
      in_step_ticks_ = inStep() ? in_step_ticks_ + 1 : 0;
      if (in_step_ticks_ >= std::max(1, options_.ik_divider)) reconfiguring_ = near_miss_ = false;
    }
  }
  if (interpolator_.braking() && interpolator_.atRest() && !rest_reported_) {
    rest_after_stop_.writeSlot() = interpolator_.position();
    rest_after_stop_.publish();
    rest_reported_ = true;
  }

  CommandFrame c;
  c.tick = tick;
  c.utime_us = realtimeUs();
  c.q = interpolator_.position();
  c.v = interpolator_.velocity();
  c.target_seq = answered_.seq;
  c.target_utime_us = answered_.utime_us;
  c.path_row = answered_.path_row;
  c.status = answered_.status;
  c.holding = stale;
  c.reconfiguring = reconfiguring_;
  // For the IK task: the path row the command has reached.
  arrived_row_.store(!reconfiguring_ && !stale ? answered_.path_row : -2, std::memory_order_release);
  c.iterations = answered_.iterations;
  c.restarts = answered_.restarts;
  c.solve_time_us = toReportedFloat(answered_.solve_time_us);
  c.position_error = toReportedFloat(answered_.position_error);
  c.rotation_error = toReportedFloat(answered_.rotation_error);
  if (!commands_.push(c)) stats_.counters.bump(Counter::kCommandsDropped);
  // A path's row is no target's answer: its latency is the planning's.
  if (answered_now && answered_.path_row < 0) stats_.end_to_end.record((manual_ ? now_ns : monotonicNs()) - answered_.arrival_ns);
}

bool Runtime::inStep() const {
  // On the followed path (within a fraction of a step of the setpoint), at
  // its speed (off by no more than that fraction of a step per IK period),
  // and one step from the goal.
  const JointInterpolator& i = interpolator_;
  const JointVector<double>& q = i.position();
  const double period = ik_period_ns_ * 1e-9;
  for (int j = 0; j < model_.num_joints; ++j) {
    if (model_.joints[j].passive) continue;
    const double tolerance = kInStepFraction * stepBound(model_, j, continuity_);
    if (std::abs(q[j] - i.setpoint()[j]) > tolerance) return false;
    if (std::abs(i.velocity()[j] - i.setpointVelocity()[j]) * period > tolerance) return false;
  }
  return withinStepBound(largestStep(model_, q.data(), i.goal().data(), continuity_));
}

bool Runtime::canMerge(const JointVector<double>& goal) const {
  // Near the goal, and moving with the goals: a joint whose speed differs
  // from theirs by dv overshoots by dv^2 / 2a when it matches it, and more
  // than a step of that would take it out of step again at once.
  const JointInterpolator& i = interpolator_;
  if (largestStep(model_, i.position().data(), goal.data(), continuity_) > kMergeSteps) return false;
  const double period = ik_period_ns_ * 1e-9;
  for (int j = 0; j < model_.num_joints; ++j) {
    if (model_.joints[j].passive) continue;
    const double dv = i.velocity()[j] - (goal[j] - i.goal()[j]) / period;
    if (dv * dv / (2.0 * i.accelerationLimit(j)) > stepBound(model_, j, continuity_)) return false;
  }
  return true;
}

void Runtime::takeGoal(const IkOutput& out) {
  switch (out.goal) {
    case GoalChange::kNone: return;  // the last goal stays
    case GoalChange::kFollow:
    case GoalChange::kFollowFlagged:
      // In step, or merging onto the path near the end of a flagged move
      // (flagged until in step). Further away, or after a watchdog stop,
      // the flagged move goes on to the new goal: a segment from afar
      // would demand more than the acceleration limits give, and the
      // command would swing about the path for seconds. A near miss is
      // followed too (its segment slowed to the velocity limits), flagged
      // until the command is in step again, and so are the goals after it
      // while that flag lasts: the command is on the path, a little behind.
      if (!stopped_ && (!reconfiguring_ || near_miss_ || canMerge(out.q))) {
        interpolator_.followGoal(out.q.data(), ik_period_ns_ * 1e-9);
        if (out.goal == GoalChange::kFollowFlagged) {
          if (!reconfiguring_) near_miss_ = true;
          reconfiguring_ = true, in_step_ticks_ = 0;
        }
        return;
      }
      // Not near enough to merge: the flagged move goes on toward the new
      // goal alongside the goals' own motion (the last goal to this one over
      // a period), not stopping at each of them. After a watchdog stop it
      // starts afresh, point to point.
      moveTo(out.q, !stopped_);
      return;
    case GoalChange::kMove:
      moveTo(out.q, false);
      return;
  }
}

void Runtime::moveTo(const JointVector<double>& goal, bool chase) {
  if (chase) {
    const double period = ik_period_ns_ * 1e-9;
    JointVector<double> v{};
    for (int j = 0; j < model_.num_joints; ++j) v[j] = (goal[j] - interpolator_.goal()[j]) / period;
    interpolator_.chaseGoal(goal.data(), v.data(), period);
  } else {
    interpolator_.setGoal(goal.data());
  }
  reconfiguring_ = true;
  near_miss_ = false;
  in_step_ticks_ = 0;
  stopped_ = false;
}

}  // namespace hrik::rt
