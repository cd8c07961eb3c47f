// The runtime without LCM: targets go into its input buffer as the bridge
// would put them, commands come out of its ring. Checks that every target is
// answered, commands stay within limits and reach the targets, unreachable
// targets hold the last valid command, and the watchdog holds and reports.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "../test_support.h"
#include "hrik_rt/clock.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/runtime.h"

namespace hrik::rt {
namespace {

RuntimeOptions testOptions() {
  RuntimeOptions o;
  o.loop_thread.priority = 0;  // shared test machines: no real-time priorities
  o.ik_thread.priority = 0;
  o.lock_memory = false;
  o.watchdog_ns = 100000000;
  return o;
}

class RuntimeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model = test::loadShipped("justin");
    demo = std::make_unique<TrayDemo>(*model);
    runtime = std::make_unique<Runtime>(*model, SolverSettings(), testOptions(), demo->home().data());
    ASSERT_TRUE(runtime->valid());
  }
  void send(std::int64_t seq, const Pose<double>* poses) {
    TargetFrame& f = runtime->targetInput().writeSlot();
    f = TargetFrame();
    f.seq = seq;
    f.utime_us = realtimeUs();
    f.arrival_ns = monotonicNs();
    for (int a = 0; a < model->num_arms; ++a) f.active[a] = true, f.pose[a] = poses[a];
    runtime->targetInput().publish();
  }
  // Collects commands for `ms` milliseconds, checking each one.
  void drain(int ms) {
    const std::int64_t end = monotonicNs() + std::int64_t{ms} * 1000000;
    while (monotonicNs() < end) {
      CommandFrame c;
      while (runtime->popCommand(c)) {
        ASSERT_LE(limitViolation(*model, c.q.data()), 0.0) << "tick " << c.tick;
        for (int j = 0; j < model->num_joints; ++j) {
          ASSERT_TRUE(std::isfinite(c.q[j]) && std::isfinite(c.v[j]));
          ASSERT_LE(std::abs(c.v[j]), model->joints[j].velocity * (1 + 1e-9));
        }
        if (!commands.empty()) {
          ASSERT_GT(c.tick, commands.back().tick);
          ASSERT_GE(c.target_seq, commands.back().target_seq);
        }
        commands.push_back(c);
      }
      sleepUntil(monotonicNs() + 2000000);
    }
  }
  // Drains until done() (checked every 10 ms) or max_ms have passed: a
  // condition to wait for rather than a time it should take, since the
  // threads may be stalled on a loaded machine.
  template <class Done>
  void drainUntil(Done done, int max_ms) {
    for (int waited = 0; waited < max_ms && !done(); waited += 10) drain(10);
  }
  std::unique_ptr<Model> model;
  std::unique_ptr<TrayDemo> demo;
  std::unique_ptr<Runtime> runtime;
  std::vector<CommandFrame> commands;
};

// The IK thread's warm-up solve changes no output: two tasks on the same
// demo stream, one warmed up before every solve, answer bit for bit alike.
TEST(IkTask, WarmUpChangesNoResult) {
  auto model = test::loadShipped("justin");
  TrayDemo demo(*model);
  IkTask plain(*model, SolverSettings(), demo.home().data());
  IkTask warmed(*model, SolverSettings(), demo.home().data());
  EXPECT_FALSE(warmed.warmUp());  // nothing solved yet
  const NeverDeadline never;
  int warmups = 0;
  for (int i = 1; i <= 300; ++i) {
    TargetFrame t;
    t.seq = i;
    demo.targetsAt(0.01 * i, t.pose.data());
    for (int a = 0; a < model->num_arms; ++a) t.active[a] = true;
    if (i % 50 == 0) t.pose[0].p.x() += 5.0;  // now and then out of reach: the held solution is warmed from
    IkOutput a, b;
    plain.run(t, nullptr, never, a);
    warmups += warmed.warmUp();
    warmed.run(t, nullptr, never, b);
    ASSERT_EQ(a.valid, b.valid) << i;
    ASSERT_EQ(a.iterations, b.iterations) << i;
    for (int j = 0; j < model->num_joints; ++j) ASSERT_EQ(a.q[j], b.q[j]) << "step " << i << " joint " << j;
  }
  EXPECT_EQ(warmups, 299);  // every step but the first
}

TEST_F(RuntimeTest, AnswersTargetsAndItsCommandsReachThem) {
  // The first target's acquisition (a flagged move from the start) may take
  // longer than the other tests' watchdog: the last target is not streamed on.
  RuntimeOptions patient = testOptions();
  patient.watchdog_ns = 5000000000;
  runtime = std::make_unique<Runtime>(*model, SolverSettings(), patient, demo->home().data());
  runtime->start(nullptr);
  Pose<double> poses[kMaxArms];
  // 50 targets of the tray demo, the next one sent once the last one is
  // answered (a target superseded before the IK task runs is not answered).
  for (int seq = 1; seq <= 50; ++seq) {
    demo->targetsAt(seq * 0.02, poses);
    send(seq, poses);
    drainUntil([&] { return !commands.empty() && commands.back().target_seq >= seq; }, 2000);
  }
  drain(1500);  // the interpolator settles on the last solution
  runtime->stop();
  ASSERT_FALSE(commands.empty());
  std::vector<bool> answered(51, false);
  for (const CommandFrame& c : commands)
    if (c.target_seq > 0) answered[c.target_seq] = true;
  for (int seq = 1; seq <= 50; ++seq) EXPECT_TRUE(answered[seq]) << "target " << seq << " never answered";
  const CommandFrame& last = commands.back();
  EXPECT_EQ(last.target_seq, 50);
  EXPECT_EQ(last.status, TargetStatus::kSolved);
  LinkFrames<double> f;
  forwardKinematics(*model, last.q.data(), f.data());
  for (int a = 0; a < model->num_arms; ++a) {
    EXPECT_LT(test::positionError(f[model->arms[a].tcp_link], poses[a]), 1e-9);
    EXPECT_LT(test::rotationError(f[model->arms[a].tcp_link], poses[a]), 1e-9);
  }
  EXPECT_EQ(runtime->stats().counters.get(Counter::kSolved), 50);
  EXPECT_EQ(runtime->stats().counters.get(Counter::kCommandsDropped), 0);
  EXPECT_GT(runtime->stats().end_to_end.count(), 0);
}

TEST_F(RuntimeTest, UnreachableTargetHoldsTheLastValidCommand) {
  runtime->start(nullptr);
  Pose<double> poses[kMaxArms];
  demo->targetsAt(0.0, poses);
  send(1, poses);
  drainUntil([&] { return !commands.empty() && commands.back().target_seq == 1; }, 5000);
  drain(1500);
  const CommandFrame settled = commands.back();
  ASSERT_EQ(settled.status, TargetStatus::kSolved);
  poses[0].p += Eigen::Vector3d(3.0, 0, 0);  // 3 m away: nothing reaches it
  send(2, poses);
  commands.clear();
  drainUntil([&] { return !commands.empty() && commands.back().target_seq == 2; }, 5000);
  drain(300);
  runtime->stop();
  ASSERT_FALSE(commands.empty());
  EXPECT_EQ(commands.back().target_seq, 2);
  EXPECT_EQ(commands.back().status, TargetStatus::kUnreachable);
  for (const CommandFrame& c : commands)
    for (int j = 0; j < model->num_joints; ++j) ASSERT_NEAR(c.q[j], settled.q[j], 1e-12);
  EXPECT_EQ(runtime->stats().counters.get(Counter::kUnreachable), 1);
}

TEST_F(RuntimeTest, WatchdogHoldsAndReportsWhenTargetsStop) {
  runtime->start(nullptr);
  Pose<double> poses[kMaxArms];
  for (int seq = 1; seq <= 5; ++seq) {
    demo->targetsAt(seq * 0.02, poses);
    send(seq, poses);
    drain(20);
  }
  // (A loaded machine may have stalled this thread past the watchdog above:
  // then it holds already, and that trip is counted.)
  const std::int64_t trips_before = runtime->stats().counters.get(Counter::kWatchdogTrips);
  const bool held_already = runtime->holding();
  drain(1000);  // 10 watchdog periods without targets
  EXPECT_TRUE(runtime->holding());
  EXPECT_TRUE(commands.back().holding);
  EXPECT_EQ(runtime->stats().counters.get(Counter::kWatchdogTrips), trips_before + (held_already ? 0 : 1));
  const CommandFrame held = commands.back();
  commands.clear();
  drain(200);
  for (const CommandFrame& c : commands)
    for (int j = 0; j < model->num_joints; ++j) ASSERT_EQ(c.q[j], held.q[j]);
  // Targets again: the hold ends.
  demo->targetsAt(0.2, poses);
  send(6, poses);
  drainUntil([&] { return !commands.empty() && commands.back().target_seq == 6 && !commands.back().holding; }, 5000);
  runtime->stop();
  EXPECT_FALSE(commands.back().holding);
  EXPECT_EQ(commands.back().target_seq, 6);
}

// A sender that stops in the middle of a large motion: once the watchdog
// trips, every joint brakes within the acceleration limit to rest, within
// the time its velocity allows, and the command then holds exactly; it
// never goes on to the goal it was heading for. A new target moves it again.
TEST_F(RuntimeTest, WatchdogStopsALargeMotionUnderControlAndHolds) {
  // The far target is a reconfiguration: moved to (the default holds it).
  RuntimeOptions move = testOptions();
  move.on_reconfiguration = ReconfigurationPolicy::kMove;
  runtime = std::make_unique<Runtime>(*model, SolverSettings(), move, demo->home().data());
  runtime->start(nullptr);
  Pose<double> poses[kMaxArms];
  demo->targetsAt(0.0, poses);
  send(1, poses);
  drainUntil([&] { return !commands.empty() && commands.back().target_seq == 1; }, 5000);
  drain(1500);  // settled at the first target
  // A target far away at every arm joint: a motion of about a second.
  JointVector<double> far = commands.back().q;
  for (int a = 0; a < model->num_arms; ++a)
    for (int k = 0; k < kArmJoints; ++k) far[model->arms[a].joint[k]] += k % 2 ? 0.9 : -0.9;
  const test::Targets t = test::tcpTargets(*model, far);
  // Sent every 10 ms until the command is at speed, then no more: the 100 ms
  // watchdog trips during the motion, however late the IK task answered.
  const auto speedOf = [&](const CommandFrame& c) {
    double v = 0;
    for (int j = 0; j < model->num_joints; ++j) v = std::max(v, std::abs(c.v[j]));
    return v;
  };
  std::int64_t last_seq = 1;
  for (int waited = 0; waited < 5000 && (commands.back().target_seq < 2 || speedOf(commands.back()) < 0.5);
       waited += 10) {
    send(++last_seq, t.pose.data());
    drain(10);
  }
  drain(1150);
  runtime->stop();
  const InterpolatorOptions o;
  const JointInterpolator limits(*model, o);
  std::size_t trip = 0;
  for (std::size_t i = 1; i < commands.size(); ++i) {
    const CommandFrame &c = commands[i], &p = commands[i - 1];
    for (int j = 0; j < model->num_joints; ++j)
      ASSERT_LE(std::abs(c.v[j] - p.v[j]) / 1e-3, o.acceleration * (1 + 1e-6)) << "tick " << c.tick << " joint " << j;
    if (c.holding && trip == 0 && c.target_seq >= 2) trip = i;  // (it held before target 2 too)
  }
  ASSERT_GT(trip, 0u) << "the watchdog never tripped";
  EXPECT_EQ(commands[trip].target_seq, last_seq);
  const CommandFrame& before = commands[trip - 1];
  double speed = 0;
  for (int j = 0; j < model->num_joints; ++j) speed = std::max(speed, std::abs(before.v[j]));
  ASSERT_GT(speed, 0.2) << "it tripped after the motion ended: the test needs a longer motion";
  // At rest within the slowest joint's stopping time (1 rad/s at 4 rad/s^2 on
  // the torso, 3.56 rad/s at 8 on the arms: under 0.5 s), then held.
  std::size_t rest = trip;
  while (rest < commands.size() && commands[rest].v != JointVector<double>{}) ++rest;
  ASSERT_LT(rest, commands.size());
  EXPECT_LE(rest - trip, 500u);  // commands, each one loop step (an overrun skips ticks, not steps)
  for (std::size_t i = rest; i < commands.size(); ++i) ASSERT_EQ(commands[i].q, commands[rest].q) << i;
  // Each active joint went no further than braking from its speed at the
  // trip takes it: it did not go on to the goal.
  for (int j = 0; j < model->num_joints; ++j) {
    if (model->joints[j].passive) continue;
    const double v = std::abs(before.v[j]), a = limits.accelerationLimit(j);
    EXPECT_LE(std::abs(commands[rest].q[j] - before.q[j]), v * v / (2 * a) + v * 1e-3 + 1e-12) << "joint " << j;
  }
}

// A wait for a far deadline ends once running turns false, before the
// deadline (20 s away here: a wait that ignored the flag would reach it and
// say so), so a long loop or IK period does not hold a stop back.
TEST(Clock, AWaitEndsOnceRunningTurnsFalse) {
  constexpr std::int64_t kFar = 20LL * 1000000000;
  std::atomic<bool> running{false};
  EXPECT_FALSE(waitUntilWhile(monotonicNs() + kFar, 0, running));
  running = true;
  EXPECT_TRUE(waitUntilWhile(monotonicNs() - 1, 0, running)) << "a deadline passed already is reached";
  std::thread stopper([&] {
    sleepUntil(monotonicNs() + 2 * kStopCheckNs);
    running = false;
  });
  EXPECT_FALSE(waitUntilWhile(monotonicNs() + kFar, 1000, running));
  stopper.join();
}

}  // namespace
}  // namespace hrik::rt
