// The 1 kHz command: whatever the goals, never a position or velocity limit
// broken (passive joint and variable q2 limits included), never NaN, the
// passive coupling exact, and a valid goal is reached.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../test_support.h"
#include "hrik_rt/joint_interpolator.h"

namespace hrik::rt {
namespace {

void expectSafe(const Model& m, const JointInterpolator& ip, const JointVector<double>& before, double dt) {
  const JointVector<double>& q = ip.position();
  ASSERT_LE(limitViolation(m, q.data()), 0.0);
  JointVector<double> coupled = q;
  applyPassiveCouplings(m, coupled.data());
  for (int j = 0; j < m.num_joints; ++j) {
    ASSERT_TRUE(std::isfinite(q[j]) && std::isfinite(ip.velocity()[j]));
    ASSERT_EQ(q[j], coupled[j]) << "coupling, joint " << j;
    ASSERT_LE(std::abs(q[j] - before[j]), ip.velocityLimit(j) * dt * (1 + 1e-9)) << "joint " << j;
    ASSERT_LE(std::abs(ip.velocity()[j]), ip.velocityLimit(j) * (1 + 1e-9)) << "joint " << j;
  }
}

class Interpolator : public ::testing::TestWithParam<const char*> {};

using test::validConfiguration;

TEST_P(Interpolator, RandomGoalsNeverBreakALimit) {
  const auto m = test::loadShipped(GetParam());
  JointInterpolator ip(*m, InterpolatorOptions{});
  std::mt19937_64 rng(17);
  ASSERT_TRUE(ip.reset(validConfiguration(*m, rng).data()));
  const double dt = 1e-3;
  for (int goal = 0; goal < 200; ++goal) {
    // Valid goals, goals beyond the limits and wild ones: the command stays safe.
    JointVector<double> g = test::randomConfiguration(*m, rng);
    if (goal % 3 == 1)
      for (int j = 0; j < m->num_joints; ++j) g[j] *= 1.5;
    if (goal % 7 == 3) g[0] = 1e6;
    ASSERT_TRUE(ip.setGoal(g.data()));
    for (int k = 0; k < 50; ++k) {
      const JointVector<double> before = ip.position();
      ip.step(dt);
      expectSafe(*m, ip, before, dt);
    }
  }
}

TEST_P(Interpolator, ReachesAValidGoalAndStopsThere) {
  const auto m = test::loadShipped(GetParam());
  JointInterpolator ip(*m, InterpolatorOptions{});
  std::mt19937_64 rng(23);
  JointVector<double> start, goal;
  do start = test::randomConfiguration(*m, rng);
  while (limitViolation(*m, start.data()) > 0);
  // A nearby valid goal (a straight joint-space path between valid points).
  do {
    goal = start;
    for (int j = 0; j < m->num_joints; ++j) goal[j] += std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    applyPassiveCouplings(*m, goal.data());
  } while (limitViolation(*m, goal.data()) > 0);
  ASSERT_TRUE(ip.reset(start.data()));
  ASSERT_TRUE(ip.setGoal(goal.data()));
  for (int k = 0; k < 5000; ++k) {
    const JointVector<double> before = ip.position();
    ip.step(1e-3);
    expectSafe(*m, ip, before, 1e-3);
  }
  for (int j = 0; j < m->num_joints; ++j) {
    EXPECT_NEAR(ip.position()[j], goal[j], 1e-9) << j;
    EXPECT_NEAR(ip.velocity()[j], 0.0, 1e-6) << j;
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
  EXPECT_EQ(ip.goal(), goal);
  ip.step(1e-3);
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
  JointInterpolator ip(*m, InterpolatorOptions{});
  JointVector<double> q{};
  applyPassiveCouplings(*m, q.data());
  ip.reset(q.data());
  JointVector<double> goal = ip.position();
  goal[m->findJoint("torso_2")] += 0.8;
  goal[m->findJoint("torso_3")] += 0.8;
  applyPassiveCouplings(*m, goal.data());
  ip.setGoal(goal.data());
  const int p = m->findJoint("torso_4");
  double fastest = 0;
  for (int k = 0; k < 3000; ++k) {
    const JointVector<double> before = ip.position();
    ip.step(1e-3);
    expectSafe(*m, ip, before, 1e-3);
    fastest = std::max(fastest, std::abs(ip.velocity()[p]));
  }
  EXPECT_GT(fastest, 0.5 * ip.velocityLimit(p));  // it did move, at the passive joint's limit
}

INSTANTIATE_TEST_SUITE_P(Models, Interpolator, ::testing::Values("justin", "lwr", "iiwa14"));

}  // namespace
}  // namespace hrik::rt
