#pragma once
// A runtime driven tick by tick on a clock the test keeps (Runtime::runCycle:
// the loop and IK cycles in the test's thread, 1 ms a tick, a deadline that
// never passes, so every run is the same); every command is checked against
// every limit and kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "../test_support.h"
#include "hrik/solve/continuity.h"
#include "hrik/workloads/tracking_paths.h"
#include "hrik_rt/clock.h"
#include "hrik_rt/runtime.h"

namespace hrik::rt::test_driven {

constexpr std::int64_t kMs = 1000000;

inline RuntimeOptions fakeClockOptions(ReconfigurationPolicy policy = ReconfigurationPolicy::kHold) {
  RuntimeOptions o;
  o.lock_memory = false;
  o.watchdog_ns = 100 * kMs;
  o.on_reconfiguration = policy;
  return o;
}

// A runtime driven tick by tick; every command is checked (limits, speed,
// acceleration against the one before, no NaN) and kept.
class Driven {
 public:
  Driven(const Model& m, const JointVector<double>& start, const RuntimeOptions& o,
         const SolverSettings& s = SolverSettings())
      : model(m), runtime(m, s, o, start.data()), limits(m, o.interpolator), acceleration(o.interpolator.acceleration) {}

  std::int64_t now() const { return kT0 + tick * kMs; }
  // A target of every arm, arriving now (or `age_ns` ago: one the IK task answers late).
  void send(const std::array<Pose<double>, kMaxArms>& poses, std::int64_t age_ns = 0) {
    TargetFrame& f = runtime.targetInput().writeSlot();
    f = TargetFrame();
    f.seq = ++seq;
    f.utime_us = realtimeUs();
    f.arrival_ns = now() - age_ns;
    for (int a = 0; a < model.num_arms; ++a) f.active[a] = true, f.pose[a] = poses[a];
    runtime.targetInput().publish();
  }
  const CommandFrame& step() {
    runtime.runCycle(tick, now(), ik_deadline != nullptr ? *ik_deadline : never);
    ++tick;
    CommandFrame c;
    EXPECT_TRUE(runtime.popCommand(c));
    EXPECT_FALSE(runtime.popCommand(c)) << "one command per cycle";
    check(c);
    commands.push_back(c);
    goals.push_back(runtime.interpolator().goal());
    return commands.back();
  }
  // Streams `poses` at 100 Hz (one target every 10 ticks, sent between IK cycles) for `ticks` ticks.
  void stream(const std::array<Pose<double>, kMaxArms>& poses, int ticks) {
    for (int i = 0; i < ticks; ++i) {
      if (tick % 10 == 5) send(poses);
      step();
    }
  }
  void check(const CommandFrame& c) {
    ASSERT_LE(limitViolation(model, c.q.data()), 0.0) << "tick " << c.tick;
    for (int j = 0; j < model.num_joints; ++j) {
      ASSERT_TRUE(std::isfinite(c.q[j]) && std::isfinite(c.v[j])) << "tick " << c.tick;
      ASSERT_LE(std::abs(c.v[j]), limits.velocityLimit(j) * (1 + 1e-9)) << "tick " << c.tick << " joint " << j;
      if (!commands.empty()) {
        ASSERT_LE(std::abs(c.v[j] - commands.back().v[j]) / 1e-3, acceleration * (1 + 1e-6))
            << "tick " << c.tick << " joint " << j;
      }
    }
  }
  double tcpError(const CommandFrame& c, const std::array<Pose<double>, kMaxArms>& poses) const {
    LinkFrames<double> f;
    forwardKinematics(model, c.q.data(), f.data());
    double worst = 0;
    for (int a = 0; a < model.num_arms; ++a)
      worst = std::max({worst, test::positionError(f[model.arms[a].tcp_link], poses[a]),
                        test::rotationError(f[model.arms[a].tcp_link], poses[a])});
    return worst;
  }

  static constexpr std::int64_t kT0 = 1000000 * kMs;  // any fixed start
  const Model& model;
  Runtime runtime;
  JointInterpolator limits;
  double acceleration;
  NeverDeadline never;
  const Deadline* ik_deadline = nullptr;  // every IK cycle's, if set; else one that never passes
  std::int64_t tick = 0, seq = 0;
  std::vector<CommandFrame> commands;
  std::vector<JointVector<double>> goals;  // the interpolator's goal after each command
  // The command's distance from its goal, in step bounds.
  double steps(std::size_t i) const {
    return largestStep(model, commands[i].q.data(), goals[i].data(), runtime.continuity());
  }
};

inline std::array<Pose<double>, kMaxArms> posesAt(const Model& m, const JointVector<double>& q) {
  return workloads::tcpPoses(m, q);
}

// The commanded TCP's distance from the path, lag excluded: the nearest
// point of the last `window` seconds of it, the worst arm, at time t.
inline double distanceFromPath(const Model& m, const workloads::JointPath& path, const JointVector<double>& q, double t,
                        double window) {
  const auto at = posesAt(m, q);
  double best = INFINITY;
  for (double s = std::max(0.0, t - window); s <= std::min(t, path.duration()); s += 1e-3) {
    const auto p = posesAt(m, path.at(s));
    double worst = 0;
    for (int a = 0; a < m.num_arms; ++a) worst = std::max(worst, (at[a].p - p[a].p).norm());
    best = std::min(best, worst);
  }
  return best;
}

}  // namespace hrik::rt::test_driven
