// Choice of closed form and branch from an initial configuration: the chosen
// algorithm reproduces the configuration and is the one farthest from its
// own singularities and feasibility boundary.
#include <gtest/gtest.h>

#include "hrik/srs/analysis.h"
#include "test_support.h"

namespace hrik {
namespace {

TEST(ArmChoice, ChosenAlgorithmAndBranchReproduceTheConfiguration) {
  auto m = test::loadShipped("justin");
  const Arm& arm = m->arms[0];
  const SrsGeometry& g = arm.geometry;
  std::mt19937_64 rng(31);
  int counts[kNumArmAlgorithms] = {};
  for (int n = 0; n < 5000; ++n) {
    const auto q = test::armJoints(arm, test::randomConfiguration(*m, rng));
    const Pose<double> tcp = armForwardKinematics(g, q.data());
    const ArmChoice c = chooseArmAlgorithm(g, q.data());
    ++counts[static_cast<int>(c.algorithm)];
    // Best of all: no single algorithm scores higher.
    for (ArmAlgorithm alg : kAllArmAlgorithms) ASSERT_GE(c.score, chooseArmAlgorithm(g, q.data(), &alg, 1).score);
    const ArmSolution<double> s = solveArm(g, Pose<double>(), tcp, c.algorithm, c.value, c.branch);
    ASSERT_TRUE(reachesTarget(s.status));
    if (c.score < 0.01) continue;  // every algorithm near a singularity: joints ill-determined
    for (int k = 0; k < kArmJoints; ++k) ASSERT_NEAR(wrapAngle(s.q[k] - q[k]), 0.0, 1e-9) << "joint " << k;
  }
  for (int a = 0; a < kNumArmAlgorithms; ++a)
    std::printf("%s chosen %d times\n", toString(kAllArmAlgorithms[a]), counts[a]);
  EXPECT_GT(counts[static_cast<int>(ArmAlgorithm::kArmAngle)], 0);
}

TEST(ArmChoice, AvoidsTheArmAngleAtItsShoulderSingularity) {
  auto m = test::loadShipped("lwr");
  const SrsGeometry& g = m->arms[0].geometry;
  // q2 = 0 lines axes 1 and 3 up: the arm-angle shoulder subproblem
  // degenerates, while fixing joint 3 keeps a well-defined solution.
  const std::array<double, kArmJoints> q{0.4, 0.0, 0.7, 1.1, 0.3, 0.9, -0.2};
  const ArmAlgorithm arm_angle = ArmAlgorithm::kArmAngle;
  EXPECT_LT(chooseArmAlgorithm(g, q.data(), &arm_angle, 1).score, 1e-6);
  const ArmChoice c = chooseArmAlgorithm(g, q.data());
  EXPECT_NE(c.algorithm, ArmAlgorithm::kArmAngle);
  EXPECT_GT(c.score, 0.1);
}

TEST(ArmChoice, AvoidsAFixedJointAtTheEdgeOfItsFeasibleRange) {
  auto m = test::loadShipped("lwr");
  const SrsGeometry& g = m->arms[0].geometry;
  // A configuration whose joint 3 is limited over the self-motion (the
  // wrist near the direction of axis 1), found by a seeded search.
  std::mt19937_64 rng(32);
  std::array<double, kArmJoints> q;
  Pose<double> tcp;
  ArmBranch b;
  FeasibleSet set;
  int tries = 0;
  do {
    ASSERT_LT(++tries, 100000) << "no configuration with a limited joint 3 found";
    q = test::armJoints(m->arms[0], test::randomConfiguration(*m, rng));
    tcp = armForwardKinematics(g, q.data());
    b = branchOf(g, ArmAlgorithm::kFixedJoint3, q.data());
    set = feasibleSet(g, prepareArmTarget(g, Pose<double>(), tcp), b.elbow, ArmAlgorithm::kFixedJoint3);
  } while (set.full() || set.count == 0 || set.interval[0].half_width < 0.3);
  // Move q3 to the edge of its feasible set: the fixed-3 solution at the edge
  // value has the same TCP.
  const double edge = set.interval[0].centre + set.interval[0].half_width - 1e-4;
  const ArmSolution<double> s = solveArm(g, Pose<double>(), tcp, ArmAlgorithm::kFixedJoint3, edge, b);
  ASSERT_TRUE(reachesTarget(s.status));
  const ArmAlgorithm fixed3 = ArmAlgorithm::kFixedJoint3;
  EXPECT_LT(chooseArmAlgorithm(g, s.q.data(), &fixed3, 1).score, 0.02);
  EXPECT_NE(chooseArmAlgorithm(g, s.q.data()).algorithm, ArmAlgorithm::kFixedJoint3);
}

}  // namespace
}  // namespace hrik
