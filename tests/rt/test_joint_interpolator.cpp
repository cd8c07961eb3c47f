// The 1 kHz command as property tests over long random runs on every shipped
// model: whatever the goals (valid ones, ones at and beyond the limits, wild
// ones), changed at random ticks, and random brakes, at every tick every
// joint is within its position limits (variable and passive included), its
// velocity limit and its acceleration limit, never NaN, the passive coupling
// exact; a brake comes to rest within the acceleration limit and then holds;
// a valid goal is reached exactly and the command then stays still.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../test_support.h"
#include "hrik_rt/joint_interpolator.h"
#include "hrik/workloads/tracking_paths.h"

namespace hrik::rt {
namespace {

constexpr double kDt = 1e-3;
// Rounding of (q_k - q_{k-1}) / dt: a few ulps of q over 1 ms.
constexpr double kVelocityEps = 1e-9;   // relative, of the velocity limit
constexpr double kAccelerationEps = 1e-6;  // relative, of the acceleration limit

// Checks one tick: `before_q`, `before_v` the state of the tick before.
class TickChecker {
 public:
  TickChecker(const Model& m, const JointInterpolator& ip, const InterpolatorOptions& o) : m_(m), ip_(ip), o_(o) {
    q_ = ip.position();
    v_ = ip.velocity();
  }
  // After each step.
  void check(long tick) {
    const JointVector<double>& q = ip_.position();
    const JointVector<double>& v = ip_.velocity();
    ASSERT_LE(limitViolation(m_, q.data()), 0.0) << "tick " << tick;
    JointVector<double> coupled = q;
    applyPassiveCouplings(m_, coupled.data());
    for (int j = 0; j < m_.num_joints; ++j) {
      ASSERT_TRUE(std::isfinite(q[j]) && std::isfinite(v[j])) << "tick " << tick << " joint " << j;
      ASSERT_EQ(q[j], coupled[j]) << "coupling, tick " << tick << " joint " << j;
      ASSERT_NEAR(v[j], (q[j] - q_[j]) / kDt, 1e-6) << "tick " << tick << " joint " << j;
      ASSERT_LE(std::abs(v[j]), ip_.velocityLimit(j) * (1 + kVelocityEps)) << "tick " << tick << " joint " << j;
      // Every joint, passive ones too, within the configured acceleration.
      const double acc = std::abs(v[j] - v_[j]) / kDt;
      ASSERT_LE(acc, o_.acceleration * (1 + kAccelerationEps)) << "tick " << tick << " joint " << j << " v "
                                                               << v_[j] << " -> " << v[j];
      if (!m_.joints[j].passive) {
        ASSERT_LE(acc, ip_.accelerationLimit(j) * (1 + kAccelerationEps)) << "tick " << tick << " joint " << j;
      }
      max_acc_ = std::max(max_acc_, acc);
    }
    q_ = q;
    v_ = v;
  }
  double maxAcceleration() const { return max_acc_; }

 private:
  const Model& m_;
  const JointInterpolator& ip_;
  InterpolatorOptions o_;
  JointVector<double> q_{}, v_{};
  double max_acc_ = 0;
};

// The longest a brake can take: the slowest joint from its velocity limit.
int brakeTicks(const Model& m, const JointInterpolator& ip) {
  double t = 0;
  for (int j = 0; j < m.num_joints; ++j)
    if (!m.joints[j].passive) t = std::max(t, ip.velocityLimit(j) / ip.accelerationLimit(j));
  return static_cast<int>(std::ceil(t / kDt)) + 2;
}

// A valid configuration near q (a straight joint-space path between valid
// points stays valid on the shipped models' couplings and tables).
JointVector<double> nearbyValid(const Model& m, const JointVector<double>& q, double radius, std::mt19937_64& rng) {
  for (;;) {
    JointVector<double> g = q;
    for (int j = 0; j < m.num_joints; ++j) g[j] += std::uniform_real_distribution<double>(-radius, radius)(rng);
    applyPassiveCouplings(m, g.data());
    if (limitViolation(m, g.data()) <= 0) return g;
  }
}

// Goals on a limit: some joints pushed exactly onto (or beyond) a bound.
JointVector<double> goalAtLimits(const Model& m, std::mt19937_64& rng, bool beyond) {
  JointVector<double> g = test::validConfiguration(m, rng);
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive || std::uniform_int_distribution<int>(0, 2)(rng) != 0) continue;
    const JointRange r = jointLimits(m, j, g.data());
    const bool up = std::uniform_int_distribution<int>(0, 1)(rng) == 1;
    const double bound = up ? r.upper : r.lower;
    if (!std::isfinite(bound)) continue;
    g[j] = bound + (beyond ? (up ? 0.5 : -0.5) : 0.0);
  }
  applyPassiveCouplings(m, g.data());
  return g;
}

// For each arm joint of q, +1 where the middle of its range lies above it,
// else -1: the way it has the more room (0 for every other joint).
JointVector<double> awayFromNearerLimit(const Model& m, const JointVector<double>& q) {
  JointVector<double> sign{};
  for (int a = 0; a < m.num_arms; ++a)
    for (int k = 0; k < kArmJoints; ++k) {
      const int j = m.arms[a].joint[k];
      sign[j] = q[j] < 0.5 * (m.joints[j].lower + m.joints[j].upper) ? 1.0 : -1.0;
    }
  return sign;
}

class Interpolator : public ::testing::TestWithParam<const char*> {};

using test::validConfiguration;

// 200,000 ticks of goals of every kind, switched at random ticks (often
// mid-motion, so the command must turn around), and random brakes.
TEST_P(Interpolator, LongRandomRunsKeepEveryLimitAtEveryTick) {
  const auto m = test::loadShipped(GetParam());
  const InterpolatorOptions o;
  JointInterpolator ip(*m, o);
  std::mt19937_64 rng(17);
  ASSERT_TRUE(ip.reset(validConfiguration(*m, rng).data()));
  TickChecker check(*m, ip, o);
  long tick = 0;
  int brakes = 0;
  for (int goal = 0; tick < 200000; ++goal) {
    JointVector<double> g;
    if (goal % 7 == 6) {  // a stream of followGoal (or chaseGoal) steps near the command
      const int n = std::uniform_int_distribution<int>(1, 60)(rng);
      const bool chase = goal % 14 == 13;
      for (int k = 0; k < n && tick < 200000; ++k) {
        const JointVector<double> next = nearbyValid(*m, k == 0 ? ip.position() : ip.goal(), 0.03, rng);
        if (chase) {  // the goals' velocity, or at times a wild one
          const double scale = std::uniform_int_distribution<int>(0, 4)(rng) == 0 ? 300.0 : 1.0;
          JointVector<double> v{};
          for (int j = 0; j < m->num_joints; ++j) v[j] = scale * (next[j] - ip.goal()[j]) / 0.01;
          ASSERT_TRUE(ip.chaseGoal(next.data(), v.data(), 0.01));
        } else {
          ASSERT_TRUE(ip.followGoal(next.data(), 0.01));
        }
        for (int i = 0; i < 10; ++i, ++tick) {
          ip.step(kDt);
          check.check(tick);
          if (HasFatalFailure()) return;
        }
      }
      continue;
    }
    switch (goal % 6) {
      case 0: g = validConfiguration(*m, rng); break;
      case 1: g = nearbyValid(*m, ip.position(), 0.2, rng); break;
      case 2: g = goalAtLimits(*m, rng, false); break;
      case 3: g = goalAtLimits(*m, rng, true); break;
      case 4:
        g = test::randomConfiguration(*m, rng);
        for (int j = 0; j < m->num_joints; ++j) g[j] *= 1.5;
        break;
      default:
        g = validConfiguration(*m, rng);
        g[std::uniform_int_distribution<int>(0, m->num_joints - 1)(rng)] = 1e6;
    }
    ASSERT_TRUE(ip.setGoal(g.data()));
    const int ticks = std::uniform_int_distribution<int>(1, 800)(rng);
    const int brake_at = std::uniform_int_distribution<int>(0, 3)(rng) == 0 ? ticks / 2 : -1;
    for (int k = 0; k < ticks; ++k, ++tick) {
      if (k == brake_at) ip.brake(), ++brakes;
      ip.step(kDt);
      check.check(tick);
      if (HasFatalFailure()) return;
    }
  }
  EXPECT_GT(brakes, 50);
  // The runs did accelerate hard (the check is not vacuous).
  EXPECT_GT(check.maxAcceleration(), 0.9 * o.acceleration / 2);
}

// A valid goal far away is reached exactly; after that the command is still:
// not one more radian, bit for bit, over the next two seconds.
TEST_P(Interpolator, ReachesAValidGoalExactlyAndThenStaysStill) {
  const auto m = test::loadShipped(GetParam());
  const InterpolatorOptions o;
  JointInterpolator ip(*m, o);
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < 30; ++trial) {
    const JointVector<double> start = validConfiguration(*m, rng);
    const JointVector<double> goal = trial % 2 ? validConfiguration(*m, rng) : nearbyValid(*m, start, 0.3, rng);
    ASSERT_TRUE(ip.reset(start.data()));
    ASSERT_TRUE(ip.setGoal(goal.data()));
    TickChecker check(*m, ip, o);
    int k = 0;
    for (; k < 20000; ++k) {
      ip.step(kDt);
      check.check(k);
      if (HasFatalFailure()) return;
      bool there = ip.atRest();
      for (int j = 0; j < m->num_joints && there; ++j) there = std::abs(ip.position()[j] - goal[j]) <= 1e-12;
      if (there) break;
    }
    ASSERT_LT(k, 20000) << "trial " << trial << ": goal not reached in 20 s";
    const JointVector<double> reached = ip.position();
    for (int s = 0; s < 2000; ++s) {
      ip.step(kDt);
      for (int j = 0; j < m->num_joints; ++j) {
        ASSERT_EQ(ip.position()[j], reached[j]) << "trial " << trial << " creeps: joint " << j;
        ASSERT_EQ(ip.velocity()[j], 0.0);
      }
    }
  }
}

// A brake at full speed: every joint at rest within its own stopping time
// at its acceleration limit, and then held exactly (the goal it was going to
// is forgotten) until the next goal.
TEST_P(Interpolator, BrakeComesToRestWithinTheAccelerationLimitAndHolds) {
  const auto m = test::loadShipped(GetParam());
  const InterpolatorOptions o;
  JointInterpolator ip(*m, o);
  std::mt19937_64 rng(31);
  const int bound = brakeTicks(*m, ip);
  for (int trial = 0; trial < 40; ++trial) {
    ASSERT_TRUE(ip.reset(validConfiguration(*m, rng).data()));
    const JointVector<double> goal = validConfiguration(*m, rng);
    ASSERT_TRUE(ip.setGoal(goal.data()));
    TickChecker check(*m, ip, o);
    const int run = std::uniform_int_distribution<int>(50, 600)(rng);
    for (int k = 0; k < run; ++k) ip.step(kDt), check.check(k);
    ip.brake();
    int k = 0;
    for (; k <= bound && !ip.atRest(); ++k) {
      ip.step(kDt);
      check.check(run + k);
      if (HasFatalFailure()) return;
    }
    ASSERT_TRUE(ip.atRest()) << "trial " << trial << ": still moving " << bound << " ticks after the brake";
    const JointVector<double> rest = ip.position();
    EXPECT_EQ(ip.goal(), rest);
    for (int s = 0; s < 500; ++s) {
      ip.step(kDt);
      ASSERT_EQ(ip.position(), rest) << "trial " << trial << ": moved after coming to rest";
    }
    // The next goal ends the hold.
    ASSERT_TRUE(ip.setGoal(goal.data()));
    ip.step(kDt);
    EXPECT_FALSE(ip.braking());
  }
}

TEST_P(Interpolator, NonFiniteGoalIsRefusedAndTheCommandHolds) {
  const auto m = test::loadShipped(GetParam());
  JointInterpolator ip(*m, InterpolatorOptions{});
  std::mt19937_64 rng(29);
  ASSERT_TRUE(ip.reset(validConfiguration(*m, rng).data()));
  const JointVector<double> goal = ip.goal();
  JointVector<double> bad = goal;
  bad[1] = std::nan("");
  EXPECT_FALSE(ip.setGoal(bad.data()));
  bad[1] = INFINITY;
  EXPECT_FALSE(ip.setGoal(bad.data()));
  EXPECT_FALSE(ip.followGoal(bad.data(), 0.01));
  EXPECT_FALSE(ip.chaseGoal(bad.data(), JointVector<double>{}.data(), 0.01));
  JointVector<double> bad_velocity{};
  bad_velocity[1] = std::nan("");
  EXPECT_FALSE(ip.chaseGoal(goal.data(), bad_velocity.data(), 0.01));
  EXPECT_EQ(ip.goal(), goal);
  ip.step(kDt);
  for (int j = 0; j < m->num_joints; ++j) EXPECT_TRUE(std::isfinite(ip.position()[j]));
}

TEST(InterpolatorJustin, ResetClampsIntoTheLimitsAndSaysWhenItCannot) {
  const auto m = test::loadShipped("justin");
  JointInterpolator ip(*m, InterpolatorOptions{});
  JointVector<double> q{};
  for (int j = 0; j < m->num_joints; ++j) q[j] = 10.0;  // every joint far beyond its upper limit
  q[1] = NAN;
  EXPECT_TRUE(ip.reset(q.data()));  // clamped, NaN replaced, passive recoupled: a valid start
  EXPECT_LE(limitViolation(*m, ip.position().data()), 0.0);
  // torso_2 and torso_3 at their lower limits put torso_4 = -(q2 + q3) = 2.8 beyond its upper
  // one (2.5): no clamp of the active joints alone can fix that, and reset says so.
  JointVector<double> bad{};
  bad[m->findJoint("torso_2")] = m->joints[m->findJoint("torso_2")].lower;
  bad[m->findJoint("torso_3")] = m->joints[m->findJoint("torso_3")].lower;
  JointVector<double> coupled = bad;
  applyPassiveCouplings(*m, coupled.data());
  const int p = m->findJoint("torso_4");
  ASSERT_GT(coupled[p], m->joints[p].upper);
  EXPECT_FALSE(ip.reset(bad.data()));
}

TEST(InterpolatorJustin, PassiveJointVelocityLimitHoldsWhenTorsoJointsAdd) {
  // torso_4 = -(torso_2 + torso_3): both moving at their limit in the same
  // direction would drive torso_4 at twice its own.
  const auto m = test::loadShipped("justin");
  const InterpolatorOptions o;
  JointInterpolator ip(*m, o);
  JointVector<double> q{};
  q[m->findJoint("torso_2")] = -0.4;
  q[m->findJoint("torso_3")] = -1.0;
  applyPassiveCouplings(*m, q.data());
  ASSERT_TRUE(ip.reset(q.data()));
  JointVector<double> goal = ip.position();
  goal[m->findJoint("torso_2")] += 1.0;
  goal[m->findJoint("torso_3")] += 1.0;
  applyPassiveCouplings(*m, goal.data());
  ip.setGoal(goal.data());
  const int p = m->findJoint("torso_4");
  TickChecker check(*m, ip, o);
  double fastest = 0;
  for (int k = 0; k < 3000; ++k) {
    ip.step(kDt);
    check.check(k);
    fastest = std::max(fastest, std::abs(ip.velocity()[p]));
  }
  EXPECT_GT(fastest, 0.9 * ip.velocityLimit(p));  // it did move, at the passive joint's limit
  EXPECT_EQ(ip.position(), goal);
}

// The case that once broke the acceleration limit by 400x: one arm driven
// into a limit while the other arm moves fast. Each joint is limited on its
// own; the other arm keeps its speed.
TEST(InterpolatorJustin, ALimitNearOneJointDoesNotJerkAnother) {
  const auto m = test::loadShipped("justin");
  const InterpolatorOptions o;
  JointInterpolator ip(*m, o);
  JointVector<double> q{};
  applyPassiveCouplings(*m, q.data());
  ASSERT_TRUE(ip.reset(q.data()));
  JointVector<double> goal = q;
  const int r6 = m->findJoint("right_arm_joint_6"), l5 = m->findJoint("left_arm_joint_5");
  goal[r6] = m->joints[r6].upper + 1.0;  // beyond its limit: it stops at it
  goal[l5] = m->joints[l5].lower;
  ASSERT_TRUE(ip.setGoal(goal.data()));
  TickChecker check(*m, ip, o);
  for (int k = 0; k < 3000; ++k) ip.step(kDt), check.check(k);
  EXPECT_EQ(ip.position()[r6], m->joints[r6].upper);
  EXPECT_EQ(ip.position()[l5], m->joints[l5].lower);
}

// A joint whose limits move with another (torso_2's over torso_1): driving
// torso_1 toward where torso_2's range shrinks while torso_2 sits at its
// bound keeps torso_2 inside at every tick.
TEST(InterpolatorJustin, VariableLimitIsKeptWhileItsSourceMoves) {
  const auto m = test::loadShipped("justin");
  const InterpolatorOptions o;
  JointInterpolator ip(*m, o);
  const int t1 = m->findJoint("torso_1"), t2 = m->findJoint("torso_2");
  JointVector<double> q{};
  q[t2] = 1.39;  // near its upper bound 1.4 at torso_1 = 0
  applyPassiveCouplings(*m, q.data());
  ASSERT_TRUE(ip.reset(q.data()));
  for (double target : {2.9, -2.9, 0.0}) {
    JointVector<double> goal = ip.position();
    goal[t1] = target;
    goal[t2] = 1.39;  // invalid away from torso_1 = 0: the command stays on the bound
    applyPassiveCouplings(*m, goal.data());
    ASSERT_TRUE(ip.setGoal(goal.data()));
    TickChecker check(*m, ip, o);
    for (int k = 0; k < 8000; ++k) ip.step(kDt), check.check(k);
  }
}

// Goals that slide torso_1 and torso_2 along torso_2's variable limit (its
// upper bound over torso_1, toward torso_1's own limit) while torso_3 moves
// on its own at half its velocity limit. Braking each on its own would take
// torso_2 off that limit, so at some ticks their steps are blended toward
// braking; torso_3, tied to them only through the passive torso_4 far from
// its limits, is not slowed with them: after its start from rest it stays
// on its path (it lagged by 0.2 rad when every coupled joint was blended
// alike).
TEST(InterpolatorJustin, ALimitHoldingSomeCoupledJointsBackDoesNotSlowTheOthers) {
  const auto m = test::loadShipped("justin");
  const InterpolatorOptions o;
  const int t1 = m->findJoint("torso_1"), t2 = m->findJoint("torso_2"), t3 = m->findJoint("torso_3");
  const double period = 0.01;
  const auto goalAt = [&](double t) {
    JointVector<double> g{};
    g[t1] = std::max(-2.9 - 0.2 * t, -2.99);
    g[t2] = 0.0;
    g[t2] = jointLimits(*m, t2, g.data()).upper;  // on the bound
    g[t3] = -1.6 + 0.5 * t;
    applyPassiveCouplings(*m, g.data());
    return g;
  };
  JointInterpolator ip(*m, o);
  ASSERT_TRUE(ip.reset(goalAt(0).data()));
  TickChecker check(*m, ip, o);
  double worst = 0;
  long tick = 0;
  for (int k = 1; k <= 200; ++k) {
    ASSERT_TRUE(ip.followGoal(goalAt(k * period).data(), period));
    for (int i = 0; i < 10; ++i, ++tick) {
      ip.step(kDt);
      check.check(tick);
      if (HasFatalFailure()) return;
      if (tick >= 500) worst = std::max(worst, std::abs(ip.position()[t3] - goalAt((tick + 1) * kDt)[t3]));
    }
  }
  EXPECT_LT(worst, 1e-3);
}

// Tracking: goals 10 ms apart along smooth paths (every kind, joints at up
// to 0.5 rad/s, dwelling at limits), each given by followGoal a period
// before the path gets there. Every tick keeps every limit, and the command
// stays on the path at every tick, every joint at the same time, so the
// TCPs follow the path and not a per-joint lag: at p99 within 1e-4 rad
// (setGoal's per-joint moves lag by 4-10e-3 on the same paths), and at
// most 2e-3 where the path's own velocity jumps (torso_2's limits over
// torso_1 are piecewise linear) beyond what the acceleration limit follows.
TEST_P(Interpolator, FollowsAPathOfGoalsInStepAndWithinEveryLimit) {
  const auto m = test::loadShipped(GetParam());
  const InterpolatorOptions o;
  const double period = 0.01;
  for (workloads::PathKind kind : workloads::kPathKinds) {
    workloads::PathOptions po;
    po.kind = kind;
    po.duration_s = 20;
    po.seed = 3;
    const workloads::JointPath path(*m, po);
    JointInterpolator ip(*m, o);
    ASSERT_TRUE(ip.reset(path.sample(0).data()));
    TickChecker check(*m, ip, o);
    std::vector<double> deviation;
    long tick = 0;
    for (int k = 1; k < path.numSamples(); ++k) {
      ASSERT_TRUE(ip.followGoal(path.sample(k).data(), period));
      for (int i = 0; i < 10; ++i, ++tick) {
        ip.step(kDt);
        check.check(tick);
        if (HasFatalFailure()) return;
        const JointVector<double> there = path.at((tick + 1) * kDt);
        double worst = 0;
        for (int j = 0; j < m->num_joints; ++j) worst = std::max(worst, std::abs(ip.position()[j] - there[j]));
        if (tick >= 500) deviation.push_back(worst);  // after the start from rest
      }
    }
    std::sort(deviation.begin(), deviation.end());
    EXPECT_LT(deviation[deviation.size() * 99 / 100], 1e-4) << toString(kind);
    EXPECT_LT(deviation.back(), 2e-3) << toString(kind);
  }
}

// Goals that move off at a steady speed from where the command rests (every
// arm joint at half its velocity limit): the command falls behind while it
// accelerates, then catches up without passing them and swinging back,
// every tick within every limit, and follows them.
TEST_P(Interpolator, CatchesUpWithMovingGoalsWithoutSwingingAboutThem) {
  const auto m = test::loadShipped(GetParam());
  const InterpolatorOptions o;
  const double period = 0.01;
  std::mt19937_64 rng(11);
  const JointVector<double> start = validConfiguration(*m, rng);
  JointInterpolator ip(*m, o);
  ASSERT_TRUE(ip.reset(start.data()));
  TickChecker check(*m, ip, o);
  // Every arm joint (none is coupled to another) away from its nearer
  // limit; the line stays within the limits for the test's second.
  const JointVector<double> sign = awayFromNearerLimit(*m, start);
  JointVector<double> speed{};
  for (int j = 0; j < m->num_joints; ++j) speed[j] = 0.5 * sign[j] * ip.velocityLimit(j);
  const auto goalAt = [&](double t) {
    JointVector<double> g = start;
    for (int j = 0; j < m->num_joints; ++j) g[j] += speed[j] * t;
    return g;
  };
  JointVector<double> ahead_most{}, behind_most{};  // beyond and behind the goals' line (rad)
  long tick = 0;
  for (int k = 1; k <= 100; ++k) {
    ASSERT_TRUE(ip.followGoal(goalAt(k * period).data(), period));
    for (int i = 0; i < 10; ++i, ++tick) {
      ip.step(kDt);
      check.check(tick);
      if (HasFatalFailure()) return;
      const JointVector<double> line = goalAt((tick + 1) * kDt);
      for (int j = 0; j < m->num_joints; ++j) {
        if (speed[j] == 0.0) continue;
        const double ahead = std::copysign(1.0, speed[j]) * (ip.position()[j] - line[j]);
        ahead_most[j] = std::max(ahead_most[j], ahead);
        behind_most[j] = std::max(behind_most[j], -ahead);
      }
    }
  }
  const JointVector<double> last = goalAt(100 * period);
  for (int j = 0; j < m->num_joints; ++j) {
    if (speed[j] == 0.0) continue;
    const double step = ip.velocityLimit(j) * period;
    EXPECT_GT(behind_most[j], step) << "joint " << j << ": the test needs the command to fall behind";
    EXPECT_LT(ahead_most[j], 0.01 * step) << "joint " << j << " passed the goals";
    EXPECT_LT(std::abs(ip.position()[j] - last[j]), 0.01 * step) << "joint " << j;
  }
}

// A move onto goals that move: the command at rest, goals 0.2 rad ahead on
// every arm joint and moving on at half its velocity limit, a new one every
// 10 ms. Given each by setGoal, the command brakes toward each goal and
// speeds up again when the next comes; by chaseGoal (with the goals' own
// velocity), it comes alongside them: within a hundredth of a step of
// their line, at their speed, to stay, and sooner; every tick within every
// limit either way.
TEST_P(Interpolator, ChasingMovingGoalsComesAlongsideThemSoonerThanStoppingAtEach) {
  const auto m = test::loadShipped(GetParam());
  const InterpolatorOptions o;
  const double period = 0.01;
  std::mt19937_64 rng(11);
  const JointVector<double> start = validConfiguration(*m, rng);
  JointVector<double> speed{}, ahead{};
  JointInterpolator probe(*m, o);
  const JointVector<double> sign = awayFromNearerLimit(*m, start);
  for (int j = 0; j < m->num_joints; ++j) speed[j] = 0.5 * sign[j] * probe.velocityLimit(j), ahead[j] = 0.2 * sign[j];
  const auto goalAt = [&](double t) {
    JointVector<double> g = start;
    for (int j = 0; j < m->num_joints; ++j) g[j] += ahead[j] + speed[j] * t;
    return g;
  };
  // The tick from which every moving joint stays alongside the goals' line.
  const auto alongsideFrom = [&](bool chase) {
    JointInterpolator ip(*m, o);
    EXPECT_TRUE(ip.reset(start.data()));
    TickChecker check(*m, ip, o);
    long tick = 0, from = -1;
    for (int k = 1; k <= 100; ++k) {
      const JointVector<double> g = goalAt(k * period);
      EXPECT_TRUE(chase ? ip.chaseGoal(g.data(), speed.data(), period) : ip.setGoal(g.data()));
      for (int i = 0; i < 10; ++i, ++tick) {
        ip.step(kDt);
        check.check(tick);
        if (::testing::Test::HasFatalFailure()) return -2L;
        const JointVector<double> line = goalAt((tick + 1) * kDt);
        bool alongside = true;
        for (int j = 0; j < m->num_joints; ++j) {
          if (speed[j] == 0.0) continue;
          const double tolerance = 0.01 * ip.velocityLimit(j) * period;
          alongside = alongside && std::abs(ip.position()[j] - line[j]) <= tolerance &&
                      std::abs(ip.velocity()[j] - speed[j]) * period <= tolerance;
        }
        if (!alongside) from = -1;
        else if (from < 0) from = tick;
      }
    }
    return from;
  };
  const long stopping = alongsideFrom(false), chasing = alongsideFrom(true);  // measured: never; 536-674
  ASSERT_GE(chasing, 0) << "the chase never came alongside for good";
  EXPECT_TRUE(stopping < 0 || chasing < stopping) << "setGoal " << stopping << ", chaseGoal " << chasing;
}

INSTANTIATE_TEST_SUITE_P(Models, Interpolator, ::testing::Values("justin", "lwr", "iiwa14"));

}  // namespace
}  // namespace hrik::rt
