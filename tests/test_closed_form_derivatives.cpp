// The closed forms under forward-mode automatic differentiation (ceres::Jet):
// derivatives agree with central differences where the solution is regular,
// and stay finite at and beyond every feasibility boundary.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "hrik/srs/analysis.h"
#include "test_support.h"

namespace hrik {
namespace {

// Derivatives with respect to: the redundancy value, and the arm base
// position (x, y, z): what the whole-body solver differentiates through.
using J4 = ceres::Jet<double, 4>;

ArmSolution<J4> solveWithJets(const SrsGeometry& g, const Pose<double>& target, ArmAlgorithm alg, double value,
                              ArmBranch b) {
  Pose<J4> base;
  for (int i = 0; i < 3; ++i) base.p(i) = J4(0.0, i + 1);
  return solveArm(g, base, target.cast<J4>(), alg, J4(value, 0), b);
}

ArmSolution<double> solvePlain(const SrsGeometry& g, const Pose<double>& target, ArmAlgorithm alg, double value,
                               ArmBranch b, int wrt, double h) {
  Pose<double> base;
  if (wrt == 0) value += h;
  if (wrt > 0) base.p(wrt - 1) += h;
  return solveArm(g, base, target, alg, value, b);
}

bool allFinite(const ArmSolution<J4>& s) {
  for (const J4& q : s.q)
    if (!isFinite(q)) return false;
  return isFinite(s.reach_excess) && isFinite(s.feasibility) && isFinite(s.singularity_distance);
}

TEST(ClosedFormDerivatives, JetsMatchCentralDifferencesWhereRegular) {
  auto m = test::loadShipped("justin");
  const Arm& arm = m->arms[0];
  const SrsGeometry& g = arm.geometry;
  std::mt19937_64 rng(21);
  int compared = 0;
  for (int n = 0; n < 300; ++n) {
    const auto q = test::armJoints(arm, test::randomConfiguration(*m, rng));
    const Pose<double> tcp = armForwardKinematics(g, q.data());
    for (ArmAlgorithm alg : kAllArmAlgorithms) {
      const double value = redundancyValueOf(g, alg, q.data());
      const ArmBranch b = branchOf(g, alg, q.data());
      const ArmSolution<J4> sj = solveWithJets(g, tcp, alg, value, b);
      ASSERT_TRUE(allFinite(sj));
      if (sj.status != ArmStatus::kSolved || valueOf(sj.singularity_distance) < 0.05) continue;
      // Richardson-extrapolated central differences: error O(h^4).
      const double h = 2e-6;
      for (int wrt = 0; wrt < 4; ++wrt) {
        auto central = [&](int k, double step) {
          const ArmSolution<double> plus = solvePlain(g, tcp, alg, value, b, wrt, step);
          const ArmSolution<double> minus = solvePlain(g, tcp, alg, value, b, wrt, -step);
          return wrapAngle(plus.q[k] - minus.q[k]) / (2 * step);
        };
        for (int k = 0; k < kArmJoints; ++k) {
          const double numeric = (4.0 * central(k, h / 2) - central(k, h)) / 3.0;
          ASSERT_NEAR(sj.q[k].v[wrt], numeric, 1e-7 + 1e-5 * std::abs(numeric))
              << toString(alg) << " joint " << k << " wrt " << wrt;
        }
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 600);
}

// At the edge of a fixed joint's feasible interval and beyond it, and beyond
// the reach, every derivative is finite (no 0 * inf from a clamped sqrt).
TEST(ClosedFormDerivatives, FiniteAtAndBeyondTheBoundaries) {
  for (const char* name : {"lwr", "iiwa14"}) {
    auto m = test::loadShipped(name);
    const SrsGeometry& g = m->arms[0].geometry;
    std::mt19937_64 rng(22);
    int edges = 0;
    for (int n = 0; n < 300; ++n) {
      const auto q = test::armJoints(m->arms[0], test::randomConfiguration(*m, rng));
      const Pose<double> tcp = armForwardKinematics(g, q.data());
      const ArmTarget<double> t = prepareArmTarget(g, Pose<double>(), tcp);
      for (ArmAlgorithm alg : {ArmAlgorithm::kFixedJoint1, ArmAlgorithm::kFixedJoint2, ArmAlgorithm::kFixedJoint3}) {
        const FeasibleSet set = feasibleSet(g, t, 1, alg);
        for (int i = 0; i < set.count && !set.full(); ++i) {
          const AngleInterval& iv = set.interval[i];
          for (double offset : {0.0, 1e-12, -1e-12, 1e-6, 0.1, 1.0}) {
            const double edge = iv.centre + iv.half_width + offset;
            for (int b = 0; b < kNumArmBranches; ++b) {
              const ArmSolution<J4> s = solveWithJets(g, tcp, alg, edge, ArmBranch::fromIndex(b));
              ASSERT_TRUE(allFinite(s)) << name << " " << toString(alg) << " offset " << offset;
            }
          }
          ++edges;
        }
      }
      // Beyond the reach: finite, and the reach excess still has a slope that
      // points back (d excess / d base position is the unit wrist direction).
      Pose<double> far = tcp;
      const Eigen::Vector3d d = tcp * g.wrist_in_tcp - g.shoulder;
      far.p += d.normalized() * (g.max_reach - d.norm() + 0.2);
      for (ArmAlgorithm alg : kAllArmAlgorithms) {
        const ArmSolution<J4> s = solveWithJets(g, far, alg, 0.2, ArmBranch());
        ASSERT_EQ(s.status, ArmStatus::kOutOfReach);
        ASSERT_TRUE(allFinite(s));
        ASSERT_NEAR(s.reach_excess.v.tail<3>().norm(), 1.0, 1e-9);
      }
    }
    EXPECT_GT(edges, 100) << name;
  }
}

// Exactly singular inputs (stretched arm, target on axis 1) stay finite too.
TEST(ClosedFormDerivatives, FiniteAtExactSingularities) {
  auto m = test::loadShipped("lwr");
  const SrsGeometry& g = m->arms[0].geometry;
  std::array<double, kArmJoints> q{};
  for (double q4 : {0.0, 0.5}) {
    q[3] = q4;
    const Pose<double> tcp = armForwardKinematics(g, q.data());
    for (ArmAlgorithm alg : kAllArmAlgorithms)
      for (int b = 0; b < kNumArmBranches; ++b)
        EXPECT_TRUE(allFinite(solveWithJets(g, tcp, alg, 0.0, ArmBranch::fromIndex(b)))) << toString(alg);
  }
}

}  // namespace
}  // namespace hrik
