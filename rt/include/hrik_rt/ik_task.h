#pragma once
// The 100 Hz IK task: one solve on the newest target, warm-started from the
// measured joints when they are fresh, else from the last goal, within an
// anytime deadline. Allocation-free.
//
// Two modes:
// - Acquiring (at start, after a watchdog stop, after an unreachable
//   target): a cold solve (no previous command to continue) with the
//   restart search (SolveBudget::acquire). A valid solution is a flagged move
//   (GoalChange::kMove), and the task tracks from it.
// - Tracking: the solve continues the last goal (q_previous), every joint
//   within its step bound (hrik/solve/continuity.h). A solution in step is
//   followed (kFollow). A reconfiguration (valid, but only beyond the bound)
//   is held or moved to, by the policy; either way it is reported and
//   counted. A near miss (a reconfiguration within `follow_steps` step
//   bounds of the last goal) is neither: it is followed along the path,
//   flagged (kFollowFlagged), whatever the policy: the interpolator slows
//   that segment to the velocity limits, so the command lags the path for a
//   few periods rather than stopping on it (a hold) or leaving it. When
//   the tracking solve finds nothing valid (and, in a hold, neither does
//   the hold's continuation), a cold search (as in acquiring) follows in
//   the same cycle: what it finds is a reconfiguration (or, within one step,
//   solved). A target none finds is unreachable: the last goal stays and
//   the next target is acquired.
// - While a hold lasts, each target is also solved along the hold's own
//   continuation (from the last held target's solution, while the same
//   arms have targets and the deadline has not passed), so the task keeps
//   following the path while the command stands. The continuation takes
//   what the solver gives, a reconfiguration of its own included: it is
//   what the move policy would have commanded.
// - A hold ends: a target in step with the held goal is followed at once,
//   and one within `follow_steps` of it (the tracking solve's or the
//   continuation's) is followed flagged; a reconfiguration that arrives
//   `hold` or more after the first held one is moved to, flagged, whatever
//   the policy: the nearest the held goal of the tracking solve's, the
//   continuation's and (if neither is valid) the cold search's solutions;
//   or, by the hold-end rule (HoldEnd::kRoomiest, the default), the cold
//   search's (an acquisition: each arm at its roomiest solution) where that
//   leaves the arms more room to their joint limits (limitRoom,
//   hrik/solve/limit_room.h) than the nearest. The task tracks on from there.
#include "hrik/solve/solver.h"
#include "hrik_rt/messages.h"
#include "hrik_rt/path_frames.h"

namespace hrik::rt {

// A new solution within this of the last one at every joint (radians) is
// rounding, not motion: the last one is kept.
constexpr double kStillTolerance = 1e-12;

// What the task does with a reconfiguration while tracking.
enum class ReconfigurationPolicy : std::int8_t {
  kHold,  // keep the last goal (the robot stops on the path) and track on from it, for a while
  kMove,  // move to the new solution, flagged as off-path motion, and track on from there
};
const char* toString(ReconfigurationPolicy p);
// False if name is not "hold" or "move".
bool reconfigurationPolicyFromName(const char* name, ReconfigurationPolicy* out);

// How a solve's outcome moves the goal: acquiring (a cold solve), any valid
// solution is a flagged move; tracking, a solution in step is followed, a
// near miss is followed flagged and any other reconfiguration is moved to or
// held by the policy; nothing valid, nothing.
GoalChange goalChangeOf(bool acquiring, SolveStatus s, ReconfigurationPolicy p, bool near_miss = false);

// Where a hold that is over moves to (hrikd --hold-end). A hold ends where
// the path has left the held goal's reach, often next to a joint limit; the
// nearest solution is the shortest move, and often one that soon runs into
// the same limit and holds again. The roomiest costs a longer move, once, for
// fewer holds after it (docs/tracking.md, "Where a hold ends").
enum class HoldEnd : std::int8_t {
  kNearest,   // the nearest the held goal of the solutions the task found
  kRoomiest,  // that, or the acquisition's where it leaves more room to the limits
};
const char* toString(HoldEnd e);
// False if name is not "nearest" or "roomiest".
bool holdEndFromName(const char* name, HoldEnd* out);

// A reconfiguration within this many step bounds of the last goal is a near
// miss, followed flagged rather than held or moved to (hrikd --follow-steps;
// 1: none is). At most kMaxFollowSteps: the loop follows a goal that far
// from the command (further, a segment would ask more than the acceleration
// limits give, and it moves there point to point: runtime.h, kMergeSteps).
constexpr double kMaxFollowSteps = 2.0;
constexpr double kDefaultFollowSteps = kMaxFollowSteps;

// How long a held reconfiguration lasts, in the targets' arrival time,
// before the nearest solution found is moved to (hrikd --hold-seconds).
constexpr std::int64_t kDefaultHoldNs = 500000000;

// A deadline that never passes: every solve runs its whole budget (tests,
// determinism).
class NeverDeadline final : public Deadline {
 public:
  bool passed() const override { return false; }
};

class IkTask {
 public:
  // q_start: the configuration before the first target (e.g. the robot's home).
  // hold_ns: how long kHold holds a reconfiguration (0: not at all, it is moved to at once).
  // follow_steps: a reconfiguration within this many step bounds is a near miss, followed
  // (clamped to [1, kMaxFollowSteps]).
  // hold_end: where a hold that is over moves to.
  IkTask(const Model& model, const SolverSettings& settings, const double* q_start,
         ReconfigurationPolicy policy = ReconfigurationPolicy::kHold, std::int64_t hold_ns = kDefaultHoldNs,
         double follow_steps = kDefaultFollowSteps, HoldEnd hold_end = HoldEnd::kRoomiest);
  bool valid() const { return solver_.valid(); }

  // Solves `target`; `measured` (or null) is the initial configuration.
  // The solve searches (warm start, local search, restarts) until `deadline`
  // passes, checked between its stages; the warm start always runs.
  void run(const TargetFrame& target, const JointStateFrame* measured, const Deadline& deadline, IkOutput& out);

  // Row `at` of a planned path (fractional: the rows on either side
  // interpolated, hrik/plan/path_retiming.h's rowAt) is the goal, as of
  // now_ns (the answer's arrival, for the watchdog), after row `before` (the
  // schedule's entry before, or -1). The answer is the row it is at or
  // moving toward (rowAnswered), for every row since the one `before`
  // answered: unreachable if the plan holds an arm at any of them, else
  // solved, where its step from the last goal is within the bound; followed
  // flagged within `follow_steps`, else moved to, flagged (status
  // reconfiguration). The task tracks on from it; the motion before
  // it is not continued (a streamed target after a path is solved from the
  // row, as after a hold).
  void play(const PlannedPath& path, double before, double at, std::int64_t now_ns, IkOutput& out);

  // Solves the last solved target again from the last goal (warm start only)
  // and drops the result: run shortly before a cycle's solve, it brings the
  // solver's code and data back into the caches and predictors a 10 ms sleep
  // (and a virtual machine's host) took them from. Changes nothing that
  // run() uses: solves are deterministic whatever came before. False if
  // nothing was solved yet.
  bool warmUp();

  // The command was stopped (watchdog): the next target is acquired.
  void reacquire() { tracking_ = false, held_ = false; }
  // Forgets the last goal and targets: the next target is acquired, from q
  // (where the command came to rest after a watchdog stop).
  void restartFrom(const double* q);

  const JointVector<double>& lastSolution() const { return last_; }
  const SolverSettings& settings() const { return solver_.settings(); }
  // Whether the next solve continues the last goal (else it acquires).
  bool tracking() const { return tracking_; }
  // Whether the last goal is a held reconfiguration's (the hold not over).
  bool holding() const { return held_; }

 private:
  // The hold's continuation reached q, solving target.
  void continueHold(const JointVector<double>& q, const TargetFrame& target);

  const Model& model_;
  Solver solver_;
  SolveResult tracking_result_{};  // the tracking solve's, kept while the continuation or a cold search runs
  SolveResult nearest_result_{};   // a hold's nearest end, kept while the acquisition runs
  ReconfigurationPolicy policy_;
  std::int64_t hold_ns_;
  double follow_steps_;
  HoldEnd hold_end_;
  bool tracking_ = false;
  bool held_ = false;                           // the last goal is held against a reconfiguration
  std::int64_t held_since_ns_ = 0;              // the arrival of the first target held
  // While holding: the hold's own continuation (the last held target's
  // solution, solved from the one before) and the targets it solved.
  JointVector<double> held_continuation_{};
  std::array<Pose<double>, kMaxArms> held_targets_{};
  std::array<bool, kMaxArms> held_active_{};
  JointVector<double> last_{};                  // the goal commanded last
  // The last goal's step from the one before, when it was followed in step:
  // the tracking solve starts from last_ plus it, the motion continued,
  // which is what tells a singular crossing from a bounce back.
  JointVector<double> last_step_{};
  bool have_last_step_ = false;
  std::array<Pose<double>, kMaxArms> last_targets_{};
  std::array<bool, kMaxArms> last_active_{};
  bool have_last_targets_ = false;
};

}  // namespace hrik::rt
