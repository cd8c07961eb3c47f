#pragma once
// The real-time side of the daemon: a periodic loop (1 kHz by default) on
// absolute deadlines that outputs a smooth, limit-respecting joint command
// every cycle, and the IK task (every 10th cycle) in its own thread on the
// same timeline, started `ik_lead` before its loop cycle so that cycle
// already commands the new solution. The LCM bridge feeds targets and
// joint states through lock-free latest-value buffers and drains commands
// from a lock-free ring. After start() neither real-time thread allocates,
// locks or blocks (tests/rt/test_rt_no_allocation.cpp counts).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hrik_rt/ik_task.h"
#include "hrik_rt/joint_interpolator.h"
#include "hrik_rt/latest_value.h"
#include "hrik_rt/path_frames.h"
#include "hrik_rt/realtime_setup.h"
#include "hrik_rt/rt_stats.h"
#include "hrik_rt/spsc_ring.h"

namespace hrik::rt {

struct RuntimeOptions {
  int loop_hz = 1000;
  int ik_divider = 10;                      // IK every ik_divider-th loop cycle (100 Hz)
  std::int64_t ik_lead_ns = 500000;         // IK starts this long before its loop cycle
  std::int64_t ik_warmup_ns = 300000;       // and wakes this much earlier for a warm-up solve (0: none)
  std::int64_t watchdog_ns = 200000000;     // no target for this long: brake to rest, hold, report
  std::int64_t joint_state_max_age_ns = 50000000;  // older measured joints are not used
  // Every solve stops searching (between its stages) this long after its IK
  // cycle's start; at most the IK period minus the warm-up (clamped).
  std::int64_t ik_deadline_ns = 2000000;
  ReconfigurationPolicy on_reconfiguration = ReconfigurationPolicy::kHold;
  // kHold: after a reconfiguration held this long (targets' arrival time), a solution found is
  // moved to, flagged (which one: hold_end).
  std::int64_t hold_ns = kDefaultHoldNs;
  // A reconfiguration within this many step bounds of the last goal is followed, flagged, not
  // held or moved to (1: none is; at most kMaxFollowSteps).
  double follow_steps = kDefaultFollowSteps;
  HoldEnd hold_end = HoldEnd::kRoomiest;  // where a hold that is over moves to (ik_task.h)
  // Targets of a path known ahead the runtime can play (path_planning.h
  // plans them), at most kMaxPathTargets; 0: no paths.
  int path_capacity = 0;
  ThreadSetup loop_thread{80, -1, 200000};
  ThreadSetup ik_thread{70, -1, 200000};
  bool lock_memory = true;
  InterpolatorOptions interpolator;
  // Called once in each real-time thread right before its first cycle (tests
  // count allocations from there on).
  void (*on_rt_thread_start)(const char* thread_name) = nullptr;
};

// A flagged move ends when its goal is reached, or once the command has
// followed the goals' path within this fraction of a step
// (hrik/solve/continuity.h), one step from the goal, for a whole IK period.
constexpr double kInStepFraction = 0.02;
// A flagged move goes on to each new goal (setGoal) until the command is
// this many steps from it, every joint moving with the goals (Runtime::
// canMerge); from there the goals are followed (followGoal).
constexpr double kMergeSteps = 2.0;
static_assert(kMergeSteps >= kMaxFollowSteps, "a near miss is a goal the loop follows");

class Runtime {
 public:
  using CommandRing = SpscRing<CommandFrame, 256>;

  Runtime(const Model& model, const SolverSettings& solver, const RuntimeOptions& options, const double* q_start);
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  // The solver covers the model and the start configuration is within every
  // limit (passive joints through their coupling).
  bool valid() const { return ik_.valid() && start_valid_; }
  bool solverValid() const { return ik_.valid(); }
  // Starts both threads; lines saying what real-time setup was granted go to *report.
  void start(std::vector<std::string>* report);
  void stop();

  // Loop cycle `tick` at time now_ns, preceded by the IK cycle due before it
  // (every ik_divider-th tick from ik_divider on, at now_ns - ik_lead), in the
  // calling thread, with `ik_deadline` for the solve: what the two threads
  // do, on a clock the caller keeps (tests). Never together with start().
  void runCycle(std::int64_t tick, std::int64_t now_ns, const Deadline& ik_deadline);
  // The IK deadline after the cycle start, as clamped.
  std::int64_t ikDeadlineNs() const { return ik_deadline_ns_; }

  // The LCM bridge's side (one writer each).
  LatestValue<TargetFrame>& targetInput() { return targets_; }
  LatestValue<JointStateFrame>& jointStateInput() { return joint_states_; }
  // The planning thread's side (path_planning.h): plans in, sized for
  // pathCapacity() (null when 0); and where the IK task's goal stands (its
  // one reader).
  LatestValue<PlannedPath>* plannedPaths() { return plans_.get(); }
  int pathCapacity() const { return path_capacity_; }
  JointVector<double> goalForPlanning();
  const SolverSettings& solverSettings() const { return ik_.settings(); }
  bool popCommand(CommandFrame& c) { return commands_.pop(c); }

  RtStats& stats() { return stats_; }
  const RtStats& stats() const { return stats_; }
  const Model& model() const { return model_; }
  // The IK task's state (tests; read while the threads are not running).
  const IkTask& ikTask() const { return ik_; }
  const JointInterpolator& interpolator() const { return interpolator_; }
  // The step bound the solver keeps, over this runtime's IK period.
  const Continuity& continuity() const { return continuity_; }
  bool holding() const { return holding_.load(std::memory_order_relaxed); }
  bool realtimeScheduling() const { return fifo_loop_.load() && fifo_ik_.load(); }
  bool memoryLocked() const { return memory_locked_; }
  std::int64_t loopPeriodNs() const { return loop_period_ns_; }
  std::int64_t ikPeriodNs() const { return ik_period_ns_; }

 private:
  void loopThread();
  void ikThread();
  void loopCycle(std::int64_t tick, std::int64_t now_ns);
  void ikCycle(std::int64_t woke_ns, const Deadline& deadline);
  void publishGoal();  // the IK task's goal, for the planning thread
  // The loop takes an IK result's goal (GoalChange).
  void takeGoal(const IkOutput& out);
  // A flagged move to goal: point to point, or chasing it where it continues
  // the last goal (the goals move on: JointInterpolator::chaseGoal).
  void moveTo(const JointVector<double>& goal, bool chase);
  // Whether a flagged move can end in following `goal` (runtime.cpp).
  bool canMerge(const JointVector<double>& goal) const;
  // During a flagged move, while a segment plays: whether the command is in step with it.
  bool inStep() const;

  const Model& model_;
  RuntimeOptions options_;
  std::int64_t loop_period_ns_, ik_period_ns_, ik_deadline_ns_;
  Continuity continuity_;  // the step bound of the solver, over this IK period
  RtStats stats_;
  IkTask ik_;
  JointInterpolator interpolator_;
  LatestValue<TargetFrame> targets_;
  LatestValue<JointStateFrame> joint_states_;
  LatestValue<IkOutput> ik_output_;
  LatestValue<JointVector<double>> rest_after_stop_;  // loop -> IK task
  CommandRing commands_;
  int path_capacity_ = 0;
  std::unique_ptr<LatestValue<PlannedPath>> plans_;   // planning thread -> IK task
  LatestValue<JointVector<double>> goals_;             // IK task -> planning thread

  // Playing a path (IK task only).
  bool playing_ = false;
  int play_step_ = 0;      // the playing path's schedule entry
  int counted_row_ = -1;   // its last row counted held or not
  int flagged_row_ = -1;   // its last row counted flagged
  int moved_to_row_ = -1;  // a row moved to, flagged: the schedule waits there until the command is
  std::int64_t newest_target_arrival_ns_ = 0;  // of the streamed targets the IK task took

  // Loop state (loop thread only).
  IkOutput answered_{};               // the IK output the commands answer
  std::int64_t last_arrival_ns_ = 0;  // of the newest target the IK task handled
  bool any_target_ = false;
  bool rest_reported_ = false;        // the rest after the last watchdog stop went to the IK task
  bool reconfiguring_ = false;        // a flagged move: off the path, until in step with the goals
  bool near_miss_ = false;            // that flag is a near miss's: the goals are followed, not moved to
  int in_step_ticks_ = 0;             // loop ticks in step since
  bool stopped_ = false;              // the watchdog stopped the command; no goal since
  bool manual_ = false;               // runCycle: the caller's clock
  // Watchdog stops so far (loop -> IK task: acquire the next target).
  std::atomic<std::int64_t> watchdog_stops_{0};
  std::int64_t stops_seen_ = 0;       // IK task only

  std::atomic<bool> running_{false}, holding_{false}, fifo_loop_{false}, fifo_ik_{false};
  // Loop -> IK task: the path row the command answers in step (not flagged,
  // not stopped), or -2.
  std::atomic<int> arrived_row_{-2};
  std::atomic<bool> loop_ready_{false}, ik_ready_{false};  // their report lines are written
  bool memory_locked_ = false;
  bool start_valid_ = false;
  std::int64_t t0_ns_ = 0;
  std::thread loop_, ik_thread_;
  std::vector<std::string>* report_ = nullptr;
  std::string loop_report_, ik_report_;
};

}  // namespace hrik::rt
