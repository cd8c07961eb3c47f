// Closed forms at and beyond their limits: out of reach, infeasible fixed
// values, the closed-form feasible set against a sampled k, never NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hrik/srs/analysis.h"
#include "test_support.h"

namespace hrik {
namespace {

bool allFinite(const ArmSolution<double>& s) {
  for (double q : s.q)
    if (!std::isfinite(q)) return false;
  return std::isfinite(s.reach_excess) && std::isfinite(s.feasibility) && std::isfinite(s.wrist_feasibility) &&
         std::isfinite(s.singularity_distance);
}

// A random TCP target of the arm, in its base frame, and the joints behind it.
struct ArmSample {
  std::array<double, kArmJoints> q;
  Pose<double> tcp;
};
ArmSample randomArmSample(const Model& m, const Arm& arm, std::mt19937_64& rng) {
  ArmSample s;
  s.q = test::armJoints(arm, test::randomConfiguration(m, rng));
  s.tcp = armForwardKinematics(arm.geometry, s.q.data());
  return s;
}

// Moves the TCP so that the wrist centre sits at distance r from the shoulder.
Pose<double> withWristDistance(const SrsGeometry& g, Pose<double> tcp, double r) {
  const Eigen::Vector3d w = tcp * g.wrist_in_tcp;
  const Eigen::Vector3d d = w - g.shoulder;
  tcp.p += d.normalized() * r - d;
  return tcp;
}

TEST(ClosedFormEdges, OutOfReachGivesStatusAndTheDistanceBeyondReach) {
  auto m = test::loadShipped("lwr");
  const SrsGeometry& g = m->arms[0].geometry;
  std::mt19937_64 rng(11);
  const Pose<double> base;
  for (int n = 0; n < 500; ++n) {
    const ArmSample s = randomArmSample(*m, m->arms[0], rng);
    const double beyond = 0.001 + 0.5 * (n % 10) / 10.0;
    for (const double r : {g.max_reach + beyond, std::max(0.0, g.min_reach - beyond / 100.0)}) {
      const Pose<double> far = withWristDistance(g, s.tcp, r);
      for (ArmAlgorithm alg : kAllArmAlgorithms) {
        const ArmSolution<double> sol = solveArm(g, base, far, alg, 0.3, ArmBranch());
        ASSERT_EQ(sol.status, ArmStatus::kOutOfReach) << toString(alg) << " r=" << r;
        ASSERT_TRUE(allFinite(sol));
        const double expected = r > g.max_reach ? r - g.max_reach : g.min_reach - r;
        ASSERT_NEAR(sol.reach_excess, expected, 1e-12);
      }
    }
  }
}

TEST(ClosedFormEdges, ReachExcessIsNegativeMarginInside) {
  auto m = test::loadShipped("lwr");
  const SrsGeometry& g = m->arms[0].geometry;
  const Pose<double> base;
  std::mt19937_64 rng(12);
  const ArmSample s = randomArmSample(*m, m->arms[0], rng);
  const double r = 0.5 * (g.min_reach + g.max_reach);
  const ArmSolution<double> sol = solveArm(g, base, withWristDistance(g, s.tcp, r), ArmAlgorithm::kArmAngle, 0.0, ArmBranch());
  EXPECT_TRUE(reachesTarget(sol.status));
  EXPECT_NEAR(sol.reach_excess, -std::min(r - g.min_reach, g.max_reach - r), 1e-12);
}

// The closed-form feasible set and the sign of k agree everywhere but within
// a hair of the interval edges; outside it the status says so and k < 0.
TEST(ClosedFormEdges, FeasibleSetMatchesTheSignOfK) {
  for (const char* name : {"lwr", "iiwa14", "justin"}) {
    auto m = test::loadShipped(name);
    const Arm& arm = m->arms[0];
    const SrsGeometry& g = arm.geometry;
    const Pose<double> base;
    std::mt19937_64 rng(13);
    int infeasible_seen = 0;
    for (int n = 0; n < 200; ++n) {
      const ArmSample s = randomArmSample(*m, arm, rng);
      const ArmTarget<double> t = prepareArmTarget(g, base, s.tcp);
      for (ArmAlgorithm alg : kAllArmAlgorithms) {
        for (int elbow : {1, -1}) {
          const FeasibleSet set = feasibleSet(g, t, elbow, alg);
          for (int i = 0; i < 360; ++i) {
            const double value = -kPi + (i + 0.5) * (2.0 * kPi / 360.0);
            const ArmSolution<double> sol = solveArm(g, base, s.tcp, alg, value, ArmBranch{1, elbow, 1});
            ASSERT_TRUE(allFinite(sol));
            if (std::abs(set.margin(value)) < 1e-6) continue;  // on an edge: either answer is right
            ASSERT_EQ(set.contains(value), sol.feasibility >= 0.0)
                << name << " " << toString(alg) << " value " << value << " k " << sol.feasibility;
            if (!set.contains(value)) {
              ASSERT_EQ(sol.status, ArmStatus::kFixedJointInfeasible);
              ++infeasible_seen;
            }
          }
        }
      }
    }
    EXPECT_GT(infeasible_seen, 1000) << name;  // the fixed-joint algorithms do have gaps
  }
}

// The feasible set of the configuration's own algorithm contains its value.
TEST(ClosedFormEdges, FeasibleSetContainsTheConfigurationsOwnValue) {
  auto m = test::loadShipped("justin");
  const Arm& arm = m->arms[1];
  const SrsGeometry& g = arm.geometry;
  std::mt19937_64 rng(14);
  for (int n = 0; n < 2000; ++n) {
    const ArmSample s = randomArmSample(*m, arm, rng);
    const ArmTarget<double> t = prepareArmTarget(g, Pose<double>(), s.tcp);
    for (ArmAlgorithm alg : kAllArmAlgorithms) {
      const FeasibleSet set = feasibleSet(g, t, branchOf(g, alg, s.q.data()).elbow, alg);
      ASSERT_GT(set.margin(redundancyValueOf(g, alg, s.q.data())), -1e-7) << toString(alg);
    }
  }
}

TEST(ClosedFormEdges, ArmAngleHasNoGaps) {
  auto m = test::loadShipped("iiwa14");
  const SrsGeometry& g = m->arms[0].geometry;
  std::mt19937_64 rng(15);
  for (int n = 0; n < 200; ++n) {
    const ArmSample s = randomArmSample(*m, m->arms[0], rng);
    for (int i = 0; i < 360; ++i) {
      const double psi = -kPi + i * (2.0 * kPi / 360.0);
      const ArmSolution<double> sol = solveArm(g, Pose<double>(), s.tcp, ArmAlgorithm::kArmAngle, psi, ArmBranch());
      ASSERT_NE(sol.status, ArmStatus::kFixedJointInfeasible);
      ASSERT_NE(sol.status, ArmStatus::kOutOfReach);
    }
  }
}

TEST(ClosedFormEdges, DegenerateInputsStayFinite) {
  auto m = test::loadShipped("lwr");
  const SrsGeometry& g = m->arms[0].geometry;
  const std::array<double, kArmJoints> zero{};
  const Pose<double> stretched = armForwardKinematics(g, zero.data());  // every singularity at once
  for (ArmAlgorithm alg : kAllArmAlgorithms)
    for (int b = 0; b < kNumArmBranches; ++b) {
      const ArmSolution<double> s = solveArm(g, Pose<double>(), stretched, alg, 0.0, ArmBranch::fromIndex(b));
      EXPECT_TRUE(allFinite(s)) << toString(alg);
      // On the boundary itself either answer is right: near-singular or infeasible.
      EXPECT_TRUE(s.status == ArmStatus::kNearSingular || s.status == ArmStatus::kFixedJointInfeasible)
          << toString(alg) << ": " << toString(s.status);
      if (!reachesTarget(s.status)) continue;
      // Exactly on a boundary (k = 0 up to rounding) a rounding error d in k
      // moves the solution by sqrt(d): ~1e-8 m here, not the 1e-12 m of
      // regular targets (the round-trip tests).
      const Pose<double> got = armForwardKinematics(g, s.q.data());
      EXPECT_LT(test::positionError(got, stretched), 1e-7) << toString(alg) << " branch " << b;
    }
  // Target at the shoulder centre itself: out of reach (min reach), finite.
  Pose<double> at_shoulder = stretched;
  at_shoulder.p = g.shoulder - stretched.R * g.wrist_in_tcp;
  for (ArmAlgorithm alg : kAllArmAlgorithms) {
    const ArmSolution<double> s = solveArm(g, Pose<double>(), at_shoulder, alg, 0.0, ArmBranch());
    EXPECT_TRUE(allFinite(s));
    EXPECT_EQ(s.status, ArmStatus::kOutOfReach);
  }
}

}  // namespace
}  // namespace hrik

namespace hrik {
namespace {

// A skewed shoulder (axis 1 tilted 20 deg towards axis 2, still meeting at
// the shoulder centre): the arm angle has existence gaps too, and its
// closed-form feasible set finds them.
TEST(ClosedFormEdges, SkewedShoulderArmAngleGapsMatchTheFeasibleSet) {
  auto m = test::loadShipped("lwr");
  SrsGeometry g = m->arms[0].geometry;
  g.axis[0] = Eigen::AngleAxisd(20.0 * kPi / 180.0, g.axis[0].cross(g.axis[1]).normalized()) * g.axis[0];
  completeSrsGeometry(g);
  std::mt19937_64 rng(16);
  int gaps = 0;
  for (int n = 0; n < 300; ++n) {
    std::array<double, kArmJoints> q;
    for (double& x : q) x = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    const Pose<double> tcp = armForwardKinematics(g, q.data());
    const ArmTarget<double> t = prepareArmTarget(g, Pose<double>(), tcp);
    const FeasibleSet set = feasibleSet(g, t, branchOf(g, ArmAlgorithm::kArmAngle, q.data()).elbow, ArmAlgorithm::kArmAngle);
    ASSERT_TRUE(set.contains(armAngleOf(g, q.data()))) << n;  // its own arm angle is feasible
    for (int i = 0; i < 360; ++i) {
      const double psi = -kPi + (i + 0.5) * (2.0 * kPi / 360.0);
      const ArmBranch b{1, branchOf(g, ArmAlgorithm::kArmAngle, q.data()).elbow, 1};
      const ArmSolution<double> s = solveArm(g, Pose<double>(), tcp, ArmAlgorithm::kArmAngle, psi, b);
      if (std::abs(set.margin(psi)) < 1e-6) continue;
      ASSERT_EQ(set.contains(psi), s.feasibility >= 0.0) << "sample " << n << " psi " << psi;
      gaps += !set.contains(psi);
      if (set.contains(psi) && reachesTarget(s.status)) {
        ASSERT_LT(test::positionError(armForwardKinematics(g, s.q.data()), tcp), 1e-9);
      }
    }
  }
  EXPECT_GT(gaps, 1000);
}

// The elbow straight, to the last bit and nearly: every branch at every arm
// angle reaches the target (the bend direction there is rounding, and a
// frame built on it was not orthonormal: 0.25 mm off at the lwr's zero
// configuration), and the direction taken there is the limit of the bend's
// on the elbow's side.
TEST(ClosedFormEdges, AStraightElbowReachesItsTargetOnEveryBranch) {
  for (const char* name : {"lwr", "iiwa14", "justin"}) {
    SCOPED_TRACE(name);
    auto m = test::loadShipped(name);
    std::mt19937_64 rng(7);
    for (int a = 0; a < m->num_arms; ++a) {
      const SrsGeometry& g = m->arms[a].geometry;
      for (int i = 0; i < 200; ++i) {
        ArmSample s = randomArmSample(*m, m->arms[a], rng);
        const double offset = i % 4 == 0 ? 0.0 : (i % 2 ? 1.0 : -1.0) * std::pow(10.0, -4.0 - i % 10);
        s.q[3] = g.reach_phase + offset;
        s.tcp = armForwardKinematics(g, s.q.data());
        for (int b = 0; b < kNumArmBranches; ++b)
          for (double psi = -3.0; psi < 3.2; psi += 0.5) {
            const ArmSolution<double> sol =
                solveArm(g, Pose<double>(), s.tcp, ArmAlgorithm::kArmAngle, psi, ArmBranch::fromIndex(b));
            ASSERT_TRUE(allFinite(sol));
            if (!reachesTarget(sol.status)) continue;
            const Pose<double> reached = armForwardKinematics(g, sol.q.data());
            EXPECT_LT((reached.p - s.tcp.p).norm(), 1e-9) << "offset " << offset << " branch " << b;
            EXPECT_LT(rotationDistance(reached.R, s.tcp.R), 1e-9) << "offset " << offset << " branch " << b;
          }
        // Just outside the straight zone, the bend's own direction against the limit taken inside it.
        for (double side : {-1.0, 1.0}) {
          const double q4 = g.reach_phase + side * 1e-5;
          const Eigen::Vector3d v = g.e + rotationAbout<double>(g.axis[3], std::cos(q4), std::sin(q4)) * g.u;
          const Eigen::Vector3d vh = v.normalized();
          const Eigen::Vector3d ep = g.e - vh * vh.dot(g.e);
          const Eigen::Vector3d limit = bendDirection<double>(g, vh, ep, 0.0, q4);
          EXPECT_GT(ep.normalized().dot(limit), 1.0 - 1e-6) << side;
        }
      }
    }
  }
}

TEST(ClosedFormEdges, FullFeasibleSetHasNoBoundary) {
  FeasibleSet full;
  full.count = 1, full.interval[0] = {0.0, kPi};
  EXPECT_EQ(full.margin(kPi), kPi);
  EXPECT_EQ(full.margin(-3.1), kPi);
  EXPECT_EQ(FeasibleSet().margin(0.0), -kPi);
}

TEST(ClosedFormEdges, ZeroVectorInTheTwoAxisSubproblemStaysFinite) {
  const Vec3<double> wa = Eigen::Vector3d::UnitZ(), wb = Eigen::Vector3d::UnitY(), zero = Eigen::Vector3d::Zero();
  const TwoAngles<double> r = twoAngles<double>(wa, wb, zero, zero, 1);
  EXPECT_TRUE(std::isfinite(r.a.angle) && std::isfinite(r.b.angle) && std::isfinite(r.k));
  EXPECT_TRUE(std::isfinite(r.b.axis_distance) && std::isfinite(r.singular_distance));
}

// The singularity measures' distance-only subproblem is the full one's
// singular_distance to the bit, on random axes and on nearly degenerate ones
// (wa nearly parallel to wb, p nearly on wb, q where the branches merge).
TEST(ClosedFormEdges, TheTwoAxisDistanceAloneIsTheFullSubproblemsOwn) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  auto unit = [&] { return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized(); };
  std::uniform_real_distribution<double> scale(-12.0, 0.0);
  int compared = 0;
  for (int i = 0; i < 20000; ++i) {
    const double tiny = std::pow(10.0, scale(rng));
    const Vec3<double> wa = unit();
    const Vec3<double> wb = i % 4 == 1 ? Vec3<double>((wa + tiny * unit()).normalized()) : unit();
    const Vec3<double> p = i % 4 == 2 ? Vec3<double>(wb + tiny * unit()) : Vec3<double>(unit() * 0.4);
    // On the circle of p about wb (the subproblem's solvable case) or off it.
    const Vec3<double> q = i % 4 == 3 ? Vec3<double>(Eigen::AngleAxisd(n(rng), wa) * Eigen::AngleAxisd(n(rng), wb) * p)
                                      : Vec3<double>(unit() * p.norm());
    const int sign = i % 2 ? 1 : -1;
    const TwoAnglesCircle<double> circle = twoAnglesCircle(wa, wb, p);
    const double full = twoAngles<double>(wa, wb, p, q, sign).singular_distance;
    ASSERT_EQ(twoAnglesSingularDistance(circle, q, sign), full) << i;
    compared += full > 0.0 && full < 1e-3;
  }
  EXPECT_GT(compared, 1000);  // the nearly degenerate cases were reached
}

}  // namespace
}  // namespace hrik
