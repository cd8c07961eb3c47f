// Tracking through the runtime on a clock the test keeps (Runtime::runCycle:
// the loop and IK cycles in this thread, 1 ms a tick, a deadline that never
// passes, so every run is the same): the first target is acquired within
// one IK cycle as a flagged move, continuous goals are followed in step
// (the commanded TCPs stay on the path), a watchdog stop and an unreachable
// stretch are followed by a flagged acquisition, reconfigurations are held
// or moved to by the policy, and the IK deadline bounds the search. Every
// command is checked against every limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "../test_support.h"
#include "hrik/solve/limit_room.h"
#include "hrik/solve/continuity.h"
#include "hrik/workloads/targets.h"
#include "hrik/workloads/tracking_paths.h"
#include "hrik_rt/clock.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/runtime.h"
#include "driven_runtime.h"

namespace hrik::rt {
namespace {

using namespace test_driven;

// A valid configuration far from q at every arm joint (seeded), its TCPs a
// target the warm start from q does not reach.
JointVector<double> farConfiguration(const Model& m, const JointVector<double>& q, std::uint64_t seed) {
  workloads::Random rng(seed);
  for (;;) {
    const JointVector<double> c = workloads::validConfiguration(m, rng);
    double nearest = INFINITY;
    for (int a = 0; a < m.num_arms; ++a)
      for (int k = 0; k < kArmJoints; ++k)
        nearest = std::min(nearest, std::abs(c[m.arms[a].joint[k]] - q[m.arms[a].joint[k]]));
    if (nearest > 0.3) return c;
  }
}

// The decision table of the IK task, every case.
TEST(GoalChange, AcquisitionMovesFlaggedTrackingFollowsReconfigurationByPolicy) {
  using P = ReconfigurationPolicy;
  for (P p : {P::kHold, P::kMove}) {
    EXPECT_EQ(goalChangeOf(true, SolveStatus::kSolved, p), GoalChange::kMove);
    EXPECT_EQ(goalChangeOf(true, SolveStatus::kReconfiguration, p), GoalChange::kMove);
    EXPECT_EQ(goalChangeOf(false, SolveStatus::kSolved, p), GoalChange::kFollow);
    for (bool acquiring : {false, true})
      for (SolveStatus s : {SolveStatus::kNoValidSolution, SolveStatus::kOutOfReach, SolveStatus::kInvalidInput})
        EXPECT_EQ(goalChangeOf(acquiring, s, p), GoalChange::kNone);
  }
  EXPECT_EQ(goalChangeOf(false, SolveStatus::kReconfiguration, P::kHold), GoalChange::kNone);
  EXPECT_EQ(goalChangeOf(false, SolveStatus::kReconfiguration, P::kMove), GoalChange::kMove);
  for (P p : {P::kHold, P::kMove}) {
    // A near miss is followed, flagged, whatever the policy; only a reconfiguration can be one.
    EXPECT_EQ(goalChangeOf(false, SolveStatus::kReconfiguration, p, true), GoalChange::kFollowFlagged);
    EXPECT_EQ(goalChangeOf(true, SolveStatus::kReconfiguration, p, true), GoalChange::kMove);
    EXPECT_EQ(goalChangeOf(false, SolveStatus::kSolved, p, true), GoalChange::kFollow);
    EXPECT_EQ(goalChangeOf(false, SolveStatus::kNoValidSolution, p, true), GoalChange::kNone);
  }
  ReconfigurationPolicy parsed;
  EXPECT_TRUE(reconfigurationPolicyFromName("hold", &parsed) && parsed == P::kHold);
  EXPECT_TRUE(reconfigurationPolicyFromName("move", &parsed) && parsed == P::kMove);
  EXPECT_FALSE(reconfigurationPolicyFromName("jump", &parsed));
  HoldEnd end = HoldEnd::kNearest;
  EXPECT_TRUE(holdEndFromName("roomiest", &end) && end == HoldEnd::kRoomiest);
  EXPECT_TRUE(holdEndFromName("nearest", &end) && end == HoldEnd::kNearest);
  EXPECT_FALSE(holdEndFromName("roomy", &end));
  EXPECT_EQ(end, HoldEnd::kNearest);
}

// The built-in demo's stream, as the IK task solves it (every 10 ms, warm
// from the last solution): two laps, each solve a continuation within the
// step bound. Both arms' wrist centres sit close to their joint 1 axes
// here, where the arm angle's reference plane turns fast with the targets.
TEST(TrayDemo, TwoLapsAreTrackedWithoutAReconfiguration) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  Solver solver(*model);
  ASSERT_TRUE(solver.valid());
  JointVector<double> q = demo.home();
  std::array<Pose<double>, kMaxArms> previous, now;
  const double period = solver.settings().continuity.period;
  demo.targetsAt(0.0, previous.data());
  const int steps = int(std::lround(2.0 * TrayDemoOptions().lap_seconds / period));
  for (int i = 1; i <= steps; ++i) {
    demo.targetsAt(i * period, now.data());
    const Pose<double>* t[2] = {&now[0], &now[1]};
    const Pose<double>* p[2] = {&previous[0], &previous[1]};
    const SolveResult& r = solver.solve(t, q.data(), q.data(), p);
    ASSERT_EQ(r.status, SolveStatus::kSolved) << "step " << i << ", largest step " << r.step << " of the bound";
    q = r.q, previous = now;
  }
}

// The demo's stream for one arm (its hand holds its pose while the base
// drives the circle), ten laps solved as the IK task solves them (warm from
// the last solution moved on by its last step): from the eighth lap on, a
// shoulder joint rides 0.3 mrad inside its limit for seconds, where LM's
// trade of the tracking rows ends a hair beyond it (the single arm's c2 is
// flat beyond a limit). The warm start puts that joint back inside along the
// arm angle, so no solve there needs the local search (before, every one of
// them did: a few hundred microseconds each).
class TrayDemoOneArm : public ::testing::TestWithParam<const char*> {};
TEST_P(TrayDemoOneArm, AJointRidingItsLimitNeedsNoLocalSearch) {
  const auto model = test::loadShipped(GetParam());
  const Model& m = *model;
  const TrayDemo demo(m);
  Solver solver(m);
  ASSERT_TRUE(solver.valid());
  JointVector<double> last = demo.home(), last_step{};
  Pose<double> previous = workloads::tcpTargets(m, last).pose[0];
  const int laps = 10, per_lap = 2000;
  int riding = 0, local_searches = 0;
  for (int i = 1; i <= laps * per_lap; ++i) {
    Pose<double> now[kMaxArms];
    demo.targetsAtAngle(2.0 * kPi * (i - 1) / per_lap, now);
    const Pose<double>* t[kMaxArms] = {&now[0]};
    const Pose<double>* p[kMaxArms] = {&previous};
    JointVector<double> predicted{};
    continueMotion(m, last.data(), last_step.data(), t, predicted.data());
    const SolveResult& r = solver.solve(t, predicted.data(), last.data(), p);
    ASSERT_EQ(r.status, SolveStatus::kSolved) << "solve " << i << ", largest step " << r.step << " of the bound";
    double least_gap = kPi;
    for (int j = 0; j < m.num_joints; ++j) {
      const JointRange lim = jointLimits(m, j, r.q.data());
      least_gap = std::min({least_gap, r.q[j] - lim.lower, lim.upper - r.q[j]});
    }
    const bool rides = least_gap < 1e-3;
    riding += rides;
    local_searches += rides && r.searched_locally;
    for (int j = 0; j < m.num_joints; ++j) last_step[j] = r.q[j] - last[j];
    last = r.q, previous = now[0];
  }
  std::printf("%s: %d solves within 1 mrad of a limit, %d of them searched locally\n", GetParam(), riding,
              local_searches);
  EXPECT_GT(riding, 100);  // the stream does ride a limit
  EXPECT_EQ(local_searches, 0);
}
INSTANTIATE_TEST_SUITE_P(Models, TrayDemoOneArm, ::testing::Values("lwr", "iiwa14"),
                         [](const auto& info) { return std::string(info.param); });

// At start the command holds the start configuration until a target is
// acquired (not while the first targets are unreachable); the first
// reachable target, far from the start, is answered by the first IK cycle
// after it arrives, valid and flagged, and the command moves there within
// every limit, flagged until the rest of the way is one step, and reaches it.
TEST(TrackingRuntime, AcquiresAFarFirstTargetWithinOneIkCycleFlaggedAndReachesIt) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  // Targets the warm start from the start configuration does not reach (the
  // restart search finds them).
  for (std::uint64_t seed : {5, 8, 30}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Driven d(*model, demo.home(), fakeClockOptions());
    const JointVector<double> start = d.runtime.ikTask().lastSolution();
    auto unreachable = posesAt(*model, start);
    unreachable[0].p.x() += 3.0;
    d.stream(unreachable, 60);
    for (const CommandFrame& c : d.commands) {
      ASSERT_EQ(c.q, start) << "tick " << c.tick;
      ASSERT_FALSE(c.reconfiguring);
    }
    EXPECT_EQ(d.commands.back().status, TargetStatus::kUnreachable);

    const JointVector<double> far = farConfiguration(*model, start, seed);
    const auto target = posesAt(*model, far);
    while (d.tick % 10 != 5) d.step();
    d.send(target);
    const std::int64_t first = d.seq;
    for (int i = 0; i < 5; ++i) EXPECT_NE(d.step().target_seq, first);  // before the IK cycle
    const CommandFrame& answer = d.step();                                // the IK cycle's own tick
    ASSERT_EQ(answer.target_seq, first) << "not answered by the first IK cycle after it";
    ASSERT_EQ(answer.status, TargetStatus::kSolved);
    EXPECT_TRUE(answer.reconfiguring);
    EXPECT_GT(d.runtime.stats().counters.get(Counter::kSolved), 0);
    // Streamed on until it is reached: flagged, then in step and no more flagged.
    const std::size_t from = d.commands.size() - 1;
    d.stream(target, 10000);
    std::size_t unflagged = 0;
    for (std::size_t i = from; i < d.commands.size(); ++i) {
      if (!d.commands[i].reconfiguring && unflagged == 0) unflagged = i;
      if (unflagged > 0) {
        ASSERT_FALSE(d.commands[i].reconfiguring) << "flagged again at tick " << d.commands[i].tick;
      }
      ASSERT_NE(d.commands[i].status, TargetStatus::kUnreachable);
    }
    ASSERT_GT(unflagged, from) << "still flagged after 10 s";
    EXPECT_LE(d.steps(unflagged), 1.0);
    EXPECT_GT(d.steps(from), 1.0) << "the test needs a first target further than one step";
    // On the target: the tracking solves of the same target may still move
    // the goal along the self-motion, by less than a step.
    EXPECT_LE(d.steps(d.commands.size() - 1), 1.0);
    EXPECT_LT(d.tcpError(d.commands.back(), target), 1e-6);
  }
}

// A deadline that passes after its first `checks` checks.
class CountingDeadline final : public Deadline {
 public:
  explicit CountingDeadline(int checks) : left_(checks) {}
  bool passed() const override { return left_-- <= 0; }

 private:
  mutable int left_;
};

// A finite target further away than a float holds (4e38 m) is unreachable,
// and the command's error fields, floats, stay finite (the largest float)
// for either solver.
TEST(Runtime, ACommandsErrorFieldsStayFiniteForAnyFiniteTarget) {
  for (const char* name : {"lwr", "justin"}) {
    SCOPED_TRACE(name);
    const auto model = test::loadShipped(name);
    const TrayDemo demo(*model);
    Driven d(*model, demo.home(), fakeClockOptions());
    std::array<Pose<double>, kMaxArms> far = posesAt(*model, demo.home());
    for (int a = 0; a < model->num_arms; ++a) far[a].p = Eigen::Vector3d(4e38, 0.0, 0.0);
    d.stream(far, 50);
    bool answered = false;
    for (const CommandFrame& c : d.commands) {
      if (c.target_seq <= 0) continue;
      answered = true;
      EXPECT_EQ(c.status, TargetStatus::kUnreachable);
      ASSERT_TRUE(std::isfinite(c.position_error) && std::isfinite(c.rotation_error)) << "tick " << c.tick;
      EXPECT_EQ(c.position_error, std::numeric_limits<float>::max());
    }
    EXPECT_TRUE(answered);
  }
}

// The IK task's deadline reaches the search: an acquisition that needs
// restarts runs none with a deadline already passed, at most k with one
// that passes after k checks, and all it needs with none; the answer says
// whether the deadline cut it short.
TEST(IkTask, TheDeadlineBoundsTheAcquisitionSearch) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  TargetFrame t;
  t.seq = 1;
  IkTask task(*model, SolverSettings(), demo.home().data());
  IkOutput unbounded, none, few;
  // A far target whose acquisition takes restarts: the restart search finds
  // most within the first few, so look for one among the far ones.
  for (std::uint64_t seed = 5; seed < 505 && !(unbounded.valid && unbounded.restarts > 3); ++seed) {
    const auto poses = posesAt(*model, farConfiguration(*model, demo.home(), seed));
    for (int a = 0; a < model->num_arms; ++a) t.active[a] = true, t.pose[a] = poses[a];
    task.restartFrom(demo.home().data());
    task.run(t, nullptr, NeverDeadline(), unbounded);
  }
  ASSERT_TRUE(unbounded.valid && unbounded.acquired);
  ASSERT_GT(unbounded.restarts, 3) << "the test needs a target that takes restarts";
  task.restartFrom(demo.home().data());
  task.run(t, nullptr, CountingDeadline(0), none);
  EXPECT_EQ(none.restarts, 0);
  EXPECT_FALSE(none.valid);
  EXPECT_TRUE(none.cut_short) << "a search the deadline stopped does not say so";
  EXPECT_FALSE(task.tracking());
  task.restartFrom(demo.home().data());
  task.run(t, nullptr, CountingDeadline(2), few);
  EXPECT_LE(few.restarts, 2);
  EXPECT_FALSE(few.valid);
  EXPECT_TRUE(few.cut_short);
  // The same search again, unbounded: the same answer bit for bit.
  IkOutput again;
  task.restartFrom(demo.home().data());
  task.run(t, nullptr, NeverDeadline(), again);
  EXPECT_EQ(again.q, unbounded.q);
  EXPECT_EQ(again.restarts, unbounded.restarts);
  EXPECT_FALSE(unbounded.cut_short);
  EXPECT_FALSE(again.cut_short);
}

// Continuous goals are followed in step: along a smooth path streamed at
// 100 Hz, every command after the first target's acquisition puts both TCPs
// within 1 mm of the path (lag excluded), no command is flagged, and the
// command never stops between goals.
TEST(TrackingRuntime, FollowsContinuousGoalsAlongThePath) {
  const auto model = test::loadShipped("justin");
  workloads::PathOptions po;
  po.kind = workloads::PathKind::kTame;
  po.duration_s = 5;
  po.seed = 1;
  const workloads::JointPath path(*model, po);
  Driven d(*model, path.sample(0), fakeClockOptions());
  while (d.tick % 10 != 5) d.step();
  const std::int64_t first_tick = d.tick;
  for (int k = 0; k < path.numSamples(); ++k) d.stream(posesAt(*model, path.sample(k)), 10);
  double worst = 0;
  int checked = 0;
  bool acquired = false;
  for (const CommandFrame& c : d.commands) {
    // The acquisition of the first target: the cold solve need not return
    // the start itself (the criteria choose among the solutions).
    acquired = acquired || (c.target_seq >= 1 && !c.reconfiguring);
    if (!acquired) continue;
    ASSERT_FALSE(c.reconfiguring) << "tick " << c.tick;
    ASSERT_EQ(c.status, TargetStatus::kSolved) << "tick " << c.tick;
    const double t = (c.tick - first_tick) * 1e-3;
    worst = std::max(worst, distanceFromPath(*model, path, c.q, t, 0.5));
    ++checked;
    double speed = 0;
    for (int j = 0; j < model->num_joints; ++j) speed = std::max(speed, std::abs(c.v[j]));
    ASSERT_GT(speed, 0.0) << "stopped between goals at tick " << c.tick;
  }
  EXPECT_GT(checked, 3000) << "the first target's flagged move took more than 2 s";
  EXPECT_LT(worst, 1e-3) << "metres";
}

// The tray demo's targets at 100 Hz, streamed from `from` seconds into it
// for `ticks` ticks.
void streamDemo(Driven& d, const TrayDemo& demo, double from, int ticks) {
  for (int i = 0; i < ticks; ++i) {
    if (d.tick % 10 == 5) {
      std::array<Pose<double>, kMaxArms> poses;
      demo.targetsAt(from + i * 1e-3, poses.data());
      d.send(poses);
    }
    d.step();
  }
}

// The first command answering target `seq` (or null).
const CommandFrame* firstAnswer(const Driven& d, std::int64_t seq) {
  for (const CommandFrame& c : d.commands)
    if (c.target_seq == seq) return &c;
  return nullptr;
}

// After a watchdog stop the next target is acquired: a cold solve, its
// answer a flagged move; the stop itself is holding, not flagged.
TEST(TrackingRuntime, AWatchdogStopIsFollowedByAFlaggedAcquisition) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  Driven d(*model, demo.home(), fakeClockOptions());
  streamDemo(d, demo, 0.0, 2000);
  ASSERT_TRUE(d.runtime.ikTask().tracking());
  ASSERT_FALSE(d.commands.back().reconfiguring) << "the first acquisition did not end";
  const std::size_t silent = d.commands.size();
  for (int i = 0; i < 400; ++i) d.step();  // no targets: the watchdog (100 ms) stops the command
  EXPECT_EQ(d.runtime.stats().counters.get(Counter::kWatchdogTrips), 1);
  for (std::size_t i = silent; i < d.commands.size(); ++i) ASSERT_FALSE(d.commands[i].reconfiguring);
  ASSERT_TRUE(d.commands.back().holding);
  const std::int64_t resumed = d.seq + 1;
  streamDemo(d, demo, 2.4, 2000);
  const CommandFrame* answer = firstAnswer(d, resumed);
  ASSERT_NE(answer, nullptr);
  EXPECT_EQ(answer->status, TargetStatus::kSolved);
  EXPECT_TRUE(answer->reconfiguring) << "the acquisition after a stop is a flagged move";
  EXPECT_FALSE(answer->holding);
  EXPECT_FALSE(d.commands.back().reconfiguring) << "still flagged 2 s later";
}

// An answer that comes later than the watchdog after its target arrived (an
// IK task slower than the watchdog) does not restart the stopped command:
// it stays at rest and holding until an answer to a fresh target.
TEST(TrackingRuntime, AnAnswerOlderThanTheWatchdogIsNotMovedTo) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  const RuntimeOptions o = fakeClockOptions();
  Driven d(*model, demo.home(), o);
  streamDemo(d, demo, 0.0, 2000);
  for (int i = 0; i < 400; ++i) d.step();  // the watchdog stops the command, which comes to rest
  ASSERT_TRUE(d.commands.back().holding);
  const JointVector<double> rest = d.commands.back().q;
  for (int j = 0; j < model->num_joints; ++j) ASSERT_EQ(d.commands.back().v[j], 0.0);
  // A target the IK task answers only now, 1.5 watchdogs after it arrived,
  // far from where the command rests.
  std::array<Pose<double>, kMaxArms> poses;
  demo.targetsAt(1.0, poses.data());
  d.send(poses, 3 * o.watchdog_ns / 2);
  const std::int64_t late_seq = d.seq;
  for (int i = 0; i < 200; ++i) {
    const CommandFrame& c = d.step();
    ASSERT_TRUE(c.holding) << "tick " << c.tick;
    ASSERT_NE(c.target_seq, late_seq) << "the late answer was taken at tick " << c.tick;
    for (int j = 0; j < model->num_joints; ++j) ASSERT_EQ(c.q[j], rest[j]) << "tick " << c.tick;
  }
  // A fresh target is acquired as after any stop.
  const std::int64_t resumed = d.seq + 1;
  streamDemo(d, demo, 1.0, 500);
  const CommandFrame* answer = firstAnswer(d, resumed);
  ASSERT_NE(answer, nullptr);
  EXPECT_FALSE(answer->holding);
  EXPECT_TRUE(answer->reconfiguring);
}

// The first answer after start, later than the watchdog: not taken, and a
// watchdog stop (the command still at rest); the next target is acquired,
// so the move to it is flagged, never an unflagged follow.
TEST(TrackingRuntime, ALateFirstAnswerIsAStopAndTheNextTargetIsAcquired) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  const RuntimeOptions o = fakeClockOptions();
  Driven d(*model, demo.home(), o);
  for (int i = 0; i < 5; ++i) d.step();
  const auto far = posesAt(*model, farConfiguration(*model, demo.home(), 5));
  d.send(far, 3 * o.watchdog_ns / 2);  // answered 1.5 watchdogs after it arrived
  for (int i = 0; i < 20; ++i) d.step();
  EXPECT_EQ(d.runtime.stats().counters.get(Counter::kWatchdogTrips), 1);
  EXPECT_TRUE(d.commands.back().holding);
  EXPECT_EQ(d.commands.back().target_seq, -1) << "the late answer was reported";
  const std::size_t from = d.commands.size();
  d.stream(far, 2000);
  // Every unflagged command either stands (before the acquisition) or has
  // its TCPs on the target (the tracking solves may still move it in the
  // null space): the way there is flagged.
  int flagged = 0, unflagged_off_target = 0;
  for (std::size_t i = from; i < d.commands.size(); ++i) {
    const CommandFrame& c = d.commands[i];
    double speed = 0;
    for (int j = 0; j < model->num_joints; ++j) speed = std::max(speed, std::abs(c.v[j]));
    if (c.reconfiguring) ++flagged;
    else if (speed > 0 && d.tcpError(c, far) > 1e-3) ++unflagged_off_target;
  }
  EXPECT_GT(flagged, 0) << "the move to the first taken answer was not flagged";
  EXPECT_EQ(unflagged_off_target, 0) << "the command moved toward the target unflagged";
  EXPECT_LT(d.tcpError(d.commands.back(), far), 1e-6) << "the target was not reached";
}

// An unreachable stretch holds the last goal (unflagged: nothing moves);
// the next reachable target is acquired, flagged.
TEST(TrackingRuntime, AnUnreachableStretchIsFollowedByAFlaggedAcquisition) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  Driven d(*model, demo.home(), fakeClockOptions());
  streamDemo(d, demo, 0.0, 2000);
  ASSERT_FALSE(d.commands.back().reconfiguring);
  std::array<Pose<double>, kMaxArms> away;
  demo.targetsAt(2.0, away.data());
  away[0].p.x() += 3.0;
  const std::size_t from = d.commands.size();
  d.stream(away, 50);  // five targets nothing reaches
  for (int i = 0; i < 6; ++i) d.step();  // the last one answered
  EXPECT_EQ(d.runtime.stats().counters.get(Counter::kUnreachable), 5);
  EXPECT_EQ(d.commands.back().status, TargetStatus::kUnreachable);
  for (std::size_t i = from; i < d.commands.size(); ++i) ASSERT_FALSE(d.commands[i].reconfiguring);
  EXPECT_FALSE(d.runtime.ikTask().tracking());
  const std::int64_t back = d.seq + 1;
  streamDemo(d, demo, 2.05, 2000);
  const CommandFrame* answer = firstAnswer(d, back);
  ASSERT_NE(answer, nullptr);
  EXPECT_EQ(answer->status, TargetStatus::kSolved);
  EXPECT_TRUE(answer->reconfiguring);
  EXPECT_TRUE(d.runtime.ikTask().tracking());
  EXPECT_FALSE(d.commands.back().reconfiguring);
}

// Whether the solver reports a target out of one step's reach from q as a
// reconfiguration (the continuity of the solver core). Before it does,
// a jump is solved like any target and the policies have nothing to act on.
bool solverFlagsReconfigurations(const Model& m, const JointVector<double>& q,
                                 const std::array<Pose<double>, kMaxArms>& from,
                                 const std::array<Pose<double>, kMaxArms>& to) {
  Solver solver(m);
  const Pose<double>* targets[kMaxArms] = {};
  const Pose<double>* previous[kMaxArms] = {};
  for (int a = 0; a < m.num_arms; ++a) targets[a] = &to[a], previous[a] = &from[a];
  return solver.solve(targets, q.data(), q.data(), previous).status == SolveStatus::kReconfiguration;
}

RuntimeOptions withHold(RuntimeOptions o, std::int64_t hold_ns) {
  o.hold_ns = hold_ns;
  return o;
}

// Tracks a target, then streams one whose every solution is a jump from
// there (the TCPs of a configuration far from it), under a policy.
struct JumpRun {
  JumpRun(const Model& m, ReconfigurationPolicy policy, std::int64_t hold_ns = kDefaultHoldNs)
      : d(m, TrayDemo(m).home(), withHold(fakeClockOptions(policy), hold_ns)) {
    const TrayDemo demo(m);
    demo.targetsAt(0.0, near.data());
    d.stream(near, 2000);
    settled = d.commands.back();
    far_q = farConfiguration(m, settled.q, 5);
    far = posesAt(m, far_q);
  }
  Driven d;
  std::array<Pose<double>, kMaxArms> near{}, far{};
  CommandFrame settled;
  JointVector<double> far_q{};
};

// Hold, for less than the hold time: the command stays on the last goal
// (reached bit for bit), unflagged; the status says reconfiguration and each
// one is counted; tracking goes on from the held goal (the old target again
// is solved in step).
TEST(TrackingRuntime, HoldPolicyHoldsCountsAndTracksOnFromTheHeldGoal) {
  const auto model = test::loadShipped("justin");
  JumpRun run(*model, ReconfigurationPolicy::kHold);
  Driven& d = run.d;
  ASSERT_FALSE(run.settled.reconfiguring);
  if (!solverFlagsReconfigurations(*model, d.runtime.ikTask().lastSolution(), run.near, run.far))
    GTEST_SKIP() << "the solver core does not report reconfigurations yet";
  const std::size_t from = d.commands.size();
  d.stream(run.far, 300);  // 30 targets
  for (int i = 0; i < 6; ++i) d.step();  // the last one answered
  EXPECT_EQ(d.commands.back().status, TargetStatus::kReconfiguration);
  EXPECT_EQ(d.runtime.stats().counters.get(Counter::kReconfigurations), 30);
  const JointVector<double> held = d.goals[from - 1];
  for (std::size_t i = from; i < d.commands.size(); ++i) {
    ASSERT_EQ(d.goals[i], held) << "tick " << d.commands[i].tick;
    ASSERT_FALSE(d.commands[i].reconfiguring);
  }
  EXPECT_EQ(d.commands.back().q, held);
  EXPECT_TRUE(d.runtime.ikTask().tracking());
  EXPECT_TRUE(d.runtime.ikTask().holding());
  d.stream(run.near, 300);
  EXPECT_EQ(d.commands.back().status, TargetStatus::kSolved);
  EXPECT_FALSE(d.commands.back().reconfiguring);
  EXPECT_LT(d.tcpError(d.commands.back(), run.near), 1e-6);
  EXPECT_FALSE(d.runtime.ikTask().holding());
  EXPECT_EQ(d.runtime.stats().counters.get(Counter::kHoldReacquisitions), 0);
}

// Streams `poses` from the next target on until `targets` of them have been
// sent and answered; returns the seq of the first.
std::int64_t streamTargets(Driven& d, const std::array<Pose<double>, kMaxArms>& poses, int targets) {
  while (d.tick % 10 != 5) d.step();
  const std::int64_t first = d.seq + 1;
  d.stream(poses, 10 * targets);
  for (int i = 0; i < 6; ++i) d.step();  // the last one answered
  return first;
}

// Checks a hold that starts at target `first`: every command answering a
// target that arrived less than hold_ns after it stays on the held goal,
// unflagged, a reconfiguration; the first one at or after hold_ns is
// moved to, flagged, still a reconfiguration (a jump), and counted once.
// Returns the index of that command.
std::size_t expectHoldThenReacquisition(const Driven& d, std::int64_t first, std::int64_t hold_ns,
                                        const JointVector<double>& held) {
  const std::int64_t reacquired = first + hold_ns / (10 * kMs);  // one target per 10 ms
  std::size_t i = 0;
  while (i < d.commands.size() && d.commands[i].target_seq < first) ++i;
  EXPECT_LT(i, d.commands.size());
  for (; i < d.commands.size() && d.commands[i].target_seq < reacquired; ++i) {
    EXPECT_EQ(d.goals[i], held) << "tick " << d.commands[i].tick;
    EXPECT_FALSE(d.commands[i].reconfiguring) << "tick " << d.commands[i].tick;
    EXPECT_EQ(d.commands[i].status, TargetStatus::kReconfiguration) << "tick " << d.commands[i].tick;
  }
  EXPECT_LT(i, d.commands.size()) << "no target answered after the hold time";
  if (i == d.commands.size()) return i;
  EXPECT_EQ(d.commands[i].target_seq, reacquired);
  EXPECT_EQ(d.commands[i].status, TargetStatus::kReconfiguration);
  EXPECT_TRUE(d.commands[i].reconfiguring) << "the move after a hold is not flagged";
  EXPECT_NE(d.goals[i], held);
  EXPECT_GT(d.steps(i), 1.0) << "the test needs a jump";
  return i;
}

// Hold, for the hold time (the default and a shorter one): then a solution
// of the current target is moved to, flagged until in step, reached within
// every limit, and tracked on from there; one reacquisition is counted.
TEST(TrackingRuntime, HoldPolicyMovesToTheTargetAfterTheHoldTimeFlagged) {
  const auto model = test::loadShipped("justin");
  for (std::int64_t hold_ns : {kDefaultHoldNs, 200 * kMs}) {
    SCOPED_TRACE("hold " + std::to_string(hold_ns / kMs) + " ms");
    JumpRun run(*model, ReconfigurationPolicy::kHold, hold_ns);
    Driven& d = run.d;
    ASSERT_FALSE(run.settled.reconfiguring);
    if (!solverFlagsReconfigurations(*model, d.runtime.ikTask().lastSolution(), run.near, run.far))
      GTEST_SKIP() << "the solver core does not report reconfigurations yet";
    const JointVector<double> held = d.runtime.interpolator().goal();
    const std::int64_t first = streamTargets(d, run.far, 1000);  // 10 s
    const std::size_t moved = expectHoldThenReacquisition(d, first, hold_ns, held);
    ASSERT_LT(moved, d.commands.size());
    EXPECT_EQ(d.runtime.stats().counters.get(Counter::kHoldReacquisitions), 1);
    std::size_t i = moved;
    while (i < d.commands.size() && d.commands[i].reconfiguring) ++i;
    ASSERT_LT(i, d.commands.size()) << "still flagged 9 s after the reacquisition";
    EXPECT_GT(i - moved, 100u) << "a jump this far takes longer than 0.1 s";
    for (; i < d.commands.size(); ++i) {
      ASSERT_FALSE(d.commands[i].reconfiguring) << "flagged again at tick " << d.commands[i].tick;
      ASSERT_EQ(d.commands[i].status, TargetStatus::kSolved) << "tick " << d.commands[i].tick;
    }
    EXPECT_LT(d.tcpError(d.commands.back(), run.far), 1e-6);
    EXPECT_FALSE(d.runtime.ikTask().holding());
  }
}

// Hold, and the path comes back within the hold time: tracking resumes from
// the held goal at once, unflagged, with no reacquisition. The next hold
// gets the whole hold time again (measured from its own first target), then
// reacquires.
TEST(TrackingRuntime, HoldPolicyResumesWhenThePathComesBackAndTheNextHoldStartsAnew) {
  const auto model = test::loadShipped("justin");
  JumpRun run(*model, ReconfigurationPolicy::kHold);
  Driven& d = run.d;
  if (!solverFlagsReconfigurations(*model, d.runtime.ikTask().lastSolution(), run.near, run.far))
    GTEST_SKIP() << "the solver core does not report reconfigurations yet";
  const JointVector<double> held = d.runtime.interpolator().goal();
  const int within = static_cast<int>(kDefaultHoldNs / (10 * kMs)) - 10;  // targets, 0.1 s short of the hold time
  streamTargets(d, run.far, within);
  ASSERT_TRUE(d.runtime.ikTask().holding());
  const std::size_t back = d.commands.size();
  const std::int64_t near_again = streamTargets(d, run.near, 30);
  for (std::size_t i = back; i < d.commands.size(); ++i) {
    if (d.commands[i].target_seq < near_again) continue;  // the last jump's answer
    ASSERT_FALSE(d.commands[i].reconfiguring) << "tick " << d.commands[i].tick;
    ASSERT_NE(d.commands[i].status, TargetStatus::kReconfiguration) << "tick " << d.commands[i].tick;
  }
  EXPECT_EQ(d.commands.back().status, TargetStatus::kSolved);
  EXPECT_LT(d.tcpError(d.commands.back(), run.near), 1e-6);
  EXPECT_FALSE(d.runtime.ikTask().holding());
  EXPECT_EQ(d.runtime.stats().counters.get(Counter::kHoldReacquisitions), 0);

  const JointVector<double> held_again = d.runtime.interpolator().goal();
  EXPECT_LE(largestStep(*model, held_again.data(), held.data(), d.runtime.continuity()), 1.0);
  const std::int64_t first = streamTargets(d, run.far, 100);
  ASSERT_LT(expectHoldThenReacquisition(d, first, kDefaultHoldNs, held_again), d.commands.size());
  EXPECT_EQ(d.runtime.stats().counters.get(Counter::kHoldReacquisitions), 1);
}

// Move: the command moves to the new solution, flagged on every command
// from the answer until it is in step again; it gets there within every
// limit and tracks on from it.
TEST(TrackingRuntime, MovePolicyMovesFlaggedAndTracksOnFromTheNewGoal) {
  const auto model = test::loadShipped("justin");
  JumpRun run(*model, ReconfigurationPolicy::kMove);
  Driven& d = run.d;
  ASSERT_FALSE(run.settled.reconfiguring);
  if (!solverFlagsReconfigurations(*model, d.runtime.ikTask().lastSolution(), run.near, run.far))
    GTEST_SKIP() << "the solver core does not report reconfigurations yet";
  while (d.tick % 10 != 5) d.step();
  d.send(run.far);
  const std::int64_t jump = d.seq;
  d.step();
  d.stream(run.far, 10000);
  const CommandFrame* answer = firstAnswer(d, jump);
  ASSERT_NE(answer, nullptr);
  EXPECT_EQ(answer->status, TargetStatus::kReconfiguration);
  EXPECT_GE(d.runtime.stats().counters.get(Counter::kReconfigurations), 1);
  std::size_t i = answer - d.commands.data();
  for (; i < d.commands.size() && d.commands[i].reconfiguring; ++i) {
  }
  ASSERT_LT(i, d.commands.size()) << "still flagged after 10 s";
  EXPECT_GT(i - (answer - d.commands.data()), 100u) << "a jump this far takes longer than 0.1 s";
  for (; i < d.commands.size(); ++i) ASSERT_FALSE(d.commands[i].reconfiguring) << "flagged again";
  EXPECT_EQ(d.commands.back().status, TargetStatus::kSolved);
  EXPECT_LT(d.tcpError(d.commands.back(), run.far), 1e-6);
}

// lwr's configuration q with the elbow moved by `bounds` step bounds: its
// TCP is a target every solution of which moves the elbow by at least that
// much from q (the TCP fixes the shoulder-wrist distance on a fixed base,
// and with it the elbow angle up to its sign), and q itself moved is one.
JointVector<double> elbowMovedBy(const Model& m, const JointVector<double>& q, double bounds) {
  JointVector<double> moved = q;
  const int elbow = m.arms[0].joint[3];
  moved[elbow] += std::copysign(bounds * stepBound(m, elbow, SolverSettings().continuity), q[elbow]);
  return moved;
}

// The task acquires lwr's home TCP (target 1, arriving at 1 s) with a bent
// elbow; t is set up to go on from there. Returns the goal.
JointVector<double> acquireLwrHome(const Model& m, IkTask& task, TargetFrame& t) {
  t = TargetFrame();
  t.active[0] = true;
  t.pose[0] = posesAt(m, TrayDemo(m).home())[0];
  t.seq = 1, t.arrival_ns = 1000 * kMs;
  IkOutput out;
  task.run(t, nullptr, NeverDeadline(), out);
  EXPECT_TRUE(out.acquired);
  EXPECT_GT(std::abs(out.q[m.arms[0].joint[3]]), 0.3) << "the tests need a bent elbow";
  return out.q;
}

// A near miss (a reconfiguration within follow_steps step bounds) is
// followed, flagged, under either policy, and does not start a hold; a
// larger one is held or moved to by the policy; with a follow limit of 1
// the near miss is an ordinary reconfiguration.
TEST(IkTask, ANearMissIsFollowedFlaggedWhateverThePolicyALargerStepIsNot) {
  const auto model = test::loadShipped("lwr");
  const TrayDemo demo(*model);
  for (double follow : {kDefaultFollowSteps, 1.0})
    for (ReconfigurationPolicy p : {ReconfigurationPolicy::kHold, ReconfigurationPolicy::kMove}) {
      SCOPED_TRACE(std::string(toString(p)) + ", follow " + std::to_string(follow));
      IkTask task(*model, SolverSettings(), demo.home().data(), p, kDefaultHoldNs, follow);
      TargetFrame t;
      const JointVector<double> q0 = acquireLwrHome(*model, task, t);
      ASSERT_FALSE(HasFailure());
      IkOutput out;

      t.pose[0] = posesAt(*model, elbowMovedBy(*model, q0, 1.5))[0];
      t.seq = 2, t.arrival_ns += 10 * kMs;
      task.run(t, nullptr, NeverDeadline(), out);
      ASSERT_EQ(out.status, TargetStatus::kReconfiguration);
      const double step = largestStep(*model, out.q.data(), q0.data(), Continuity());
      const bool followed = follow > 1.0;
      if (followed) {
        EXPECT_EQ(out.goal, GoalChange::kFollowFlagged);
        EXPECT_GT(step, 1.0);
        EXPECT_LE(step, follow);
        EXPECT_FALSE(task.holding());
      } else {
        EXPECT_EQ(out.goal, p == ReconfigurationPolicy::kHold ? GoalChange::kNone : GoalChange::kMove);
        EXPECT_EQ(task.holding(), p == ReconfigurationPolicy::kHold);
      }
      EXPECT_EQ(out.near_miss_followed, followed);
      EXPECT_FALSE(out.reacquired_after_hold);
      if (!followed) continue;

      const JointVector<double> q1 = out.q;
      t.pose[0] = posesAt(*model, elbowMovedBy(*model, q1, 2.0 * kDefaultFollowSteps))[0];
      t.seq = 3, t.arrival_ns += 10 * kMs;
      task.run(t, nullptr, NeverDeadline(), out);
      ASSERT_EQ(out.status, TargetStatus::kReconfiguration);
      EXPECT_FALSE(out.near_miss_followed);
      if (p == ReconfigurationPolicy::kHold) {
        EXPECT_EQ(out.goal, GoalChange::kNone);
        EXPECT_EQ(out.q, q1);
        EXPECT_TRUE(task.holding());
      } else {
        EXPECT_EQ(out.goal, GoalChange::kMove);
        EXPECT_GT(largestStep(*model, out.q.data(), q1.data(), Continuity()), follow);
      }
    }
}

// Under the default policy (hold), a near miss moves the command at once:
// the elbow follows the new goal, slowed to its velocity limit, flagged
// from the answer until the command is in step, within every limit, then
// tracked unflagged; nothing is held, one near miss is counted.
TEST(TrackingRuntime, ANearMissIsFollowedFlaggedUntilInStepNotHeld) {
  const auto model = test::loadShipped("lwr");
  const TrayDemo demo(*model);
  Driven d(*model, demo.home(), fakeClockOptions(ReconfigurationPolicy::kHold));
  d.stream(posesAt(*model, demo.home()), 2000);
  ASSERT_FALSE(d.commands.back().reconfiguring);
  const JointVector<double> q0 = d.runtime.ikTask().lastSolution();
  const int elbow = model->arms[0].joint[3];
  ASSERT_GT(std::abs(q0[elbow]), 0.3) << "the test needs a bent elbow";
  const auto moved = posesAt(*model, elbowMovedBy(*model, q0, 1.5));
  while (d.tick % 10 != 5) d.step();
  d.send(moved);
  const std::int64_t miss = d.seq;
  while (d.step().target_seq < miss) {
  }
  EXPECT_TRUE(d.runtime.interpolator().following()) << "moved to point to point, not followed";
  d.stream(moved, 1000);
  const CommandFrame* answer = firstAnswer(d, miss);
  ASSERT_NE(answer, nullptr);
  EXPECT_EQ(answer->status, TargetStatus::kReconfiguration);
  EXPECT_TRUE(answer->reconfiguring);
  std::size_t i = answer - d.commands.data();
  EXPECT_NE(d.goals[i], q0) << "held";
  const std::size_t from = i;
  for (; i < d.commands.size() && d.commands[i].reconfiguring; ++i) {
  }
  ASSERT_LT(i, d.commands.size()) << "still flagged after 1 s";
  // From rest, the elbow's 1.5 step bounds take 2 sqrt(d / a) at the
  // acceleration limit a (ticks of 1 ms); flagged until then, not much longer.
  const double d_elbow = std::abs(d.goals[from][elbow] - q0[elbow]);
  const double ticks = 2.0 * std::sqrt(d_elbow / d.acceleration) * 1e3;
  EXPECT_GE(i - from, static_cast<std::size_t>(ticks / 2));
  EXPECT_LE(i - from, static_cast<std::size_t>(2 * ticks)) << "a near miss is followed, not held";
  for (; i < d.commands.size(); ++i) {
    ASSERT_FALSE(d.commands[i].reconfiguring) << "flagged again at tick " << d.commands[i].tick;
    ASSERT_EQ(d.commands[i].status, TargetStatus::kSolved) << "tick " << d.commands[i].tick;
  }
  EXPECT_LT(d.tcpError(d.commands.back(), moved), 1e-6);
  EXPECT_FALSE(d.runtime.ikTask().holding());
  EXPECT_EQ(d.runtime.stats().counters.get(Counter::kReconfigurations), 1);
  EXPECT_EQ(d.runtime.stats().counters.get(Counter::kNearMissesFollowed), 1);
  EXPECT_EQ(d.runtime.stats().counters.get(Counter::kHoldReacquisitions), 0);
}

// A hold while the path goes on (lwr's elbow 4 step bounds away, then on by
// 0.2 bounds a target), under a hold-end rule: the command stands on the
// held goal for the hold time; then it moves, flagged. Returns that move's
// answer and sets t to the target it answered.
IkOutput holdUntilItEnds(const Model& m, HoldEnd hold_end, JointVector<double>* q0, TargetFrame* t) {
  IkTask task(m, SolverSettings(), TrayDemo(m).home().data(), ReconfigurationPolicy::kHold, kDefaultHoldNs,
              kDefaultFollowSteps, hold_end);
  *q0 = acquireLwrHome(m, task, *t);
  IkOutput out;
  const int held_targets = static_cast<int>(kDefaultHoldNs / (10 * kMs));
  for (int i = 0; i <= held_targets; ++i) {
    SCOPED_TRACE("target " + std::to_string(i));
    t->pose[0] = posesAt(m, elbowMovedBy(m, *q0, 2.0 * kMaxFollowSteps + 0.2 * i))[0];
    ++t->seq, t->arrival_ns += 10 * kMs;
    task.run(*t, nullptr, NeverDeadline(), out);
    EXPECT_EQ(out.status, TargetStatus::kReconfiguration);
    if (i < held_targets) {
      EXPECT_EQ(out.goal, GoalChange::kNone);
      EXPECT_EQ(out.q, *q0);
      EXPECT_TRUE(task.holding());
      continue;
    }
    EXPECT_EQ(out.goal, GoalChange::kMove);
    EXPECT_TRUE(out.reacquired_after_hold);
    EXPECT_FALSE(task.holding());
  }
  return out;
}

// The move goes to the nearest solution of the current target the task
// knows of, here the elbow just that far from the held goal with every other
// joint where it was (no solution is nearer: the TCP fixes the elbow angle):
// under HoldEnd::kNearest, and under kRoomiest too, since the acquisition
// finds none with more room (the elbow, which the TCP fixes, is the
// tightest joint).
TEST(IkTask, AHoldEndsOnTheNearestSolutionOfTheCurrentTarget) {
  const auto model = test::loadShipped("lwr");
  const int elbow = model->arms[0].joint[3];
  const double bound = stepBound(*model, elbow, Continuity());
  for (HoldEnd rule : {HoldEnd::kNearest, HoldEnd::kRoomiest}) {
    SCOPED_TRACE(toString(rule));
    JointVector<double> q0;
    TargetFrame t;
    const IkOutput out = holdUntilItEnds(*model, rule, &q0, &t);
    ASSERT_FALSE(HasFailure());
    const double offset = 2.0 * kMaxFollowSteps + 0.2 * (kDefaultHoldNs / (10 * kMs));
    EXPECT_NEAR(std::abs(out.q[elbow] - q0[elbow]) / bound, offset, 1e-6);
    EXPECT_NEAR(largestStep(*model, out.q.data(), q0.data(), Continuity()), offset, 0.05);
  }
}

// HoldEnd::kRoomiest (the default), along lwr's tame paths: two tasks, one
// per rule, answer alike up to the first hold's end; there the roomiest
// rule's move goes to the nearest rule's solution, or to the acquisition's
// (solved from the held goal, as the task's cold search is) where that has
// more room to the joint limits: a flagged reconfiguration onto the target
// either way, with at least the nearest's room. (On these paths it is the
// acquisition's; a tie keeps the nearest: the test above.)
TEST(IkTask, AHoldEndsOnTheAcquisitionsSolutionWhereThatHasMoreRoom) {
  const auto model = test::loadShipped("lwr");
  const TrayDemo demo(*model);
  int ends = 0, acquisitions = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    workloads::PathOptions po;
    po.kind = workloads::PathKind::kTame;
    po.duration_s = 20;
    po.seed = seed;
    const workloads::JointPath path(*model, po);
    IkTask nearest(*model, SolverSettings(), demo.home().data(), ReconfigurationPolicy::kHold, kDefaultHoldNs,
                   kDefaultFollowSteps, HoldEnd::kNearest);
    IkTask roomiest(*model, SolverSettings(), demo.home().data());
    TargetFrame t;
    t.active[0] = true;
    IkOutput a, b;
    JointVector<double> held{};
    for (int k = 0; k < path.numSamples(); ++k) {
      t.pose[0] = workloads::tcpPoses(*model, path.sample(k))[0];
      t.seq = k + 1, t.arrival_ns = 1000 * kMs + k * 10 * kMs;
      held = nearest.lastSolution();
      nearest.run(t, nullptr, NeverDeadline(), a);
      roomiest.run(t, nullptr, NeverDeadline(), b);
      if (a.reacquired_after_hold) break;
      ASSERT_EQ(a.q, b.q) << "target " << k << ": the rules differ before a hold ends";
    }
    if (!a.reacquired_after_hold) continue;
    ++ends;
    ASSERT_TRUE(b.reacquired_after_hold);
    EXPECT_EQ(b.goal, GoalChange::kMove);
    EXPECT_EQ(b.status, TargetStatus::kReconfiguration);
    const Pose<double>* targets[kMaxArms] = {&t.pose[0]};
    Solver solver(*model, SolverSettings());
    const NeverDeadline never;
    solver.setBudget(SolveBudget{t.max_iterations, t.restarts, &never, true});
    const SolveResult& acquired = solver.solve(targets, held.data());
    const double room_nearest = limitRoom(*model, a.q.data(), targets);
    const bool roomier = isValid(acquired.status) && limitRoom(*model, acquired.q.data(), targets) > room_nearest;
    EXPECT_EQ(b.q, roomier ? acquired.q : a.q);
    EXPECT_GE(limitRoom(*model, b.q.data(), targets), room_nearest);
    LinkFrames<double> f;
    forwardKinematics(*model, b.q.data(), f.data());
    EXPECT_LT(test::positionError(f[model->arms[0].tcp_link], t.pose[0]), 1e-6);
    EXPECT_LT(test::rotationError(f[model->arms[0].tcp_link], t.pose[0]), 1e-6);
    acquisitions += roomier;
  }
  std::printf("%d of %d first hold ends on the acquisition's solution\n", acquisitions, ends);
  EXPECT_GT(acquisitions, 0) << "no hold ended on the acquisition's solution: the test needs one that does";
}

// A deadline that never passes and counts how often it was asked.
class CountedNever final : public Deadline {
 public:
  bool passed() const override {
    ++checks_;
    return false;
  }
  int checks() const { return checks_; }

 private:
  mutable int checks_ = 0;
};

// While a hold lasts, a target is solved by the tracking solve, then (unless
// the deadline has passed by then) along the hold's own continuation. The
// answer says it was cut short exactly when one of the deadline's checks
// said passed, whichever it was: within the tracking solve, the task's own
// before the continuation (which is then skipped), or within the
// continuation; and the runtime counts such answers.
TEST(IkTask, AHoldCutShortByTheDeadlineSaysSoWhereverItWasCut) {
  const auto model = test::loadShipped("lwr");
  const TrayDemo demo(*model);
  // The same three targets on a fresh task (deterministic), the last one
  // solved under `deadline`: an acquisition, then two held reconfigurations.
  const auto secondHeld = [&](const Deadline& deadline, bool* holding) {
    IkTask task(*model, SolverSettings(), demo.home().data(), ReconfigurationPolicy::kHold);
    TargetFrame t;
    const JointVector<double> q0 = acquireLwrHome(*model, task, t);
    IkOutput out;
    // The second three step bounds on: its continuation too leaves the bound.
    for (const double offset : {2.0 * kMaxFollowSteps, 2.0 * kMaxFollowSteps + 3.0}) {
      t.pose[0] = posesAt(*model, elbowMovedBy(*model, q0, offset))[0];
      ++t.seq, t.arrival_ns += 10 * kMs;
      const bool last = offset > 2.0 * kMaxFollowSteps;
      task.run(t, nullptr, last ? deadline : static_cast<const Deadline&>(NeverDeadline()), out);
    }
    *holding = task.holding();
    return out;
  };
  CountedNever counting;
  bool holding = false;
  const IkOutput full = secondHeld(counting, &holding);
  ASSERT_FALSE(HasFailure());
  ASSERT_TRUE(holding && full.status == TargetStatus::kReconfiguration) << "the test needs a hold going on";
  EXPECT_FALSE(full.cut_short);
  // The tracking solve's local search asks at least once, the task once
  // more, the continuation's own search at least once.
  ASSERT_GE(counting.checks(), 3);
  std::printf("%d checks of the deadline\n", counting.checks());
  for (int k = 0; k < counting.checks(); ++k) {
    const IkOutput o = secondHeld(CountingDeadline(k), &holding);
    EXPECT_TRUE(o.cut_short) << "the deadline passed at check " << k + 1 << " of " << counting.checks()
                             << ", and the answer does not say so";
  }
  EXPECT_FALSE(secondHeld(CountingDeadline(counting.checks()), &holding).cut_short)
      << "no check said passed, and the answer says it was cut short";

  // The runtime counts such answers: Justin's first target far from the
  // start, every IK cycle's deadline passed at once, so the acquisition's
  // warm start runs and its restarts are cut (and again at every target
  // while nothing valid is found).
  const auto justin = test::loadShipped("justin");
  const TrayDemo justin_demo(*justin);
  Driven d(*justin, justin_demo.home(), fakeClockOptions());
  const CountingDeadline passed(0);
  d.ik_deadline = &passed;
  d.stream(posesAt(*justin, farConfiguration(*justin, justin_demo.home(), 5)), 100);
  const std::int64_t cut_short = d.runtime.stats().counters.get(Counter::kSearchesCutShort);
  EXPECT_GT(cut_short, 0);
  std::printf("%lld of %lld answers cut short\n", static_cast<long long>(cut_short),
              static_cast<long long>(d.runtime.stats().counters.get(Counter::kSolved) +
                                     d.runtime.stats().counters.get(Counter::kUnreachable) +
                                     d.runtime.stats().counters.get(Counter::kReconfigurations)));
  EXPECT_STREQ(counterName(Counter::kSearchesCutShort), "searches_cut_short");
}

// Tracking starts from the last goal's motion continued; an arm whose target
// stops coming is held exactly where the last goal has it, not carried on by
// its last step, while the other arm's target goes on moving.
TEST(IkTask, AnArmWithoutATargetStaysOnTheLastGoalWhileTheOtherMoves) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  IkTask task(*model, SolverSettings(), demo.home().data(), ReconfigurationPolicy::kHold);
  const auto along = [&](int i) {  // both elbows bending at 0.3 rad/s
    JointVector<double> q = demo.home();
    for (int a = 0; a < model->num_arms; ++a) q[model->arms[a].joint[3]] += 0.003 * i;
    applyPassiveCouplings(*model, q.data());
    return q;
  };
  TargetFrame t;
  for (int a = 0; a < model->num_arms; ++a) t.active[a] = true;
  IkOutput out;
  for (int i = 0; i < 10; ++i) {
    t.pose = posesAt(*model, along(i));
    ++t.seq, t.arrival_ns += 10 * kMs;
    task.run(t, nullptr, NeverDeadline(), out);
    ASSERT_EQ(out.status, TargetStatus::kSolved) << "target " << i;
  }
  const JointVector<double> last = out.q;
  const Arm& left = model->arms[1];
  ASSERT_GT(std::abs(last[left.joint[3]] - along(8)[left.joint[3]]), 0.002) << "the left elbow must be moving";
  t.active[1] = false;
  for (int i = 10; i < 40; ++i) {
    SCOPED_TRACE("target " + std::to_string(i));
    t.pose[0] = posesAt(*model, along(i))[0];
    ++t.seq, t.arrival_ns += 10 * kMs;
    task.run(t, nullptr, NeverDeadline(), out);
    ASSERT_EQ(out.status, TargetStatus::kSolved);
    for (int k = 0; k < kArmJoints; ++k) ASSERT_EQ(out.q[left.joint[k]], last[left.joint[k]]) << "joint " << k;
  }
}

// A jump the tracking solve finds nothing for (the real-time variant does not
// restart while tracking): the cold search in the same cycle finds it, and
// it is a reconfiguration, held or moved to by the policy, rather than an
// unreachable target whose successor is acquired whatever the policy.
TEST(IkTask, AJumpTrackingCannotReachIsAReconfigurationFoundByTheColdSearch) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  std::array<Pose<double>, kMaxArms> near;
  demo.targetsAt(0.0, near.data());
  const auto far = posesAt(*model, farConfiguration(*model, demo.home(), 5));
  for (ReconfigurationPolicy p : {ReconfigurationPolicy::kHold, ReconfigurationPolicy::kMove}) {
    SCOPED_TRACE(toString(p));
    IkTask task(*model, SolverSettings(), demo.home().data(), p);
    TargetFrame t;
    for (int a = 0; a < model->num_arms; ++a) t.active[a] = true, t.pose[a] = near[a];
    IkOutput out;
    t.seq = 1;
    task.run(t, nullptr, NeverDeadline(), out);
    ASSERT_TRUE(out.acquired);
    const JointVector<double> tracked = out.q;
    for (int a = 0; a < model->num_arms; ++a) t.pose[a] = far[a];
    t.seq = 2;
    task.run(t, nullptr, NeverDeadline(), out);
    EXPECT_EQ(out.status, TargetStatus::kReconfiguration);
    EXPECT_TRUE(out.valid);
    EXPECT_FALSE(out.acquired);
    EXPECT_GT(out.restarts, 0) << "found without the cold search: the test needs a harder jump";
    EXPECT_TRUE(task.tracking());
    if (p == ReconfigurationPolicy::kHold) {
      EXPECT_EQ(out.goal, GoalChange::kNone);
      EXPECT_EQ(out.q, tracked);
    } else {
      EXPECT_EQ(out.goal, GoalChange::kMove);
      EXPECT_GT(largestStep(*model, out.q.data(), tracked.data(), Continuity()), 1.0);
    }
  }
}

// The hold time in the IK task, on the targets' arrival stamps: a jump
// arriving within it of the first one held is held; one at or after it is
// acquired (the cold search) and moved to, whatever the arrival of those in
// between; a hold time of 0 acquires the first jump at once.
TEST(IkTask, AHoldEndsInAnAcquisitionAtTheHoldTime) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  std::array<Pose<double>, kMaxArms> near;
  demo.targetsAt(0.0, near.data());
  const auto far = posesAt(*model, farConfiguration(*model, demo.home(), 5));
  for (std::int64_t hold_ns : {std::int64_t{0}, 300 * kMs}) {
    SCOPED_TRACE("hold " + std::to_string(hold_ns / kMs) + " ms");
    IkTask task(*model, SolverSettings(), demo.home().data(), ReconfigurationPolicy::kHold, hold_ns);
    TargetFrame t;
    for (int a = 0; a < model->num_arms; ++a) t.active[a] = true, t.pose[a] = near[a];
    IkOutput out;
    t.seq = 1;
    t.arrival_ns = 1000 * kMs;
    task.run(t, nullptr, NeverDeadline(), out);
    ASSERT_TRUE(out.acquired);
    const JointVector<double> tracked = out.q;
    for (int a = 0; a < model->num_arms; ++a) t.pose[a] = far[a];
    const std::int64_t first = 1010 * kMs;
    for (std::int64_t arrival : {first, first + 10 * kMs, first + hold_ns - 1, first + hold_ns}) {
      if (hold_ns == 0 && arrival != first) break;
      ++t.seq;
      t.arrival_ns = arrival;
      task.run(t, nullptr, NeverDeadline(), out);
      EXPECT_EQ(out.status, TargetStatus::kReconfiguration);
      const bool over = arrival - first >= hold_ns;
      EXPECT_EQ(out.reacquired_after_hold, over) << "at " << (arrival - first) / kMs << " ms";
      if (over) {
        EXPECT_EQ(out.goal, GoalChange::kMove);
        EXPECT_GT(largestStep(*model, out.q.data(), tracked.data(), Continuity()), 1.0);
        EXPECT_FALSE(task.holding());
      } else {
        EXPECT_EQ(out.goal, GoalChange::kNone);
        EXPECT_EQ(out.q, tracked);
        EXPECT_TRUE(task.holding());
      }
      EXPECT_TRUE(task.tracking());
    }
  }
}

}  // namespace
}  // namespace hrik::rt
