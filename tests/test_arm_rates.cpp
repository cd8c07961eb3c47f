// Joint rates of the arm-angle closed form from the implicit function theorem
// (arm_rates.h) against central differences of the closed form itself: for
// a change of the arm angle and for every direction of motion of the arm
// base (what a torso joint does to the arm), on every shipped arm.
#include <gtest/gtest.h>

#include "hrik/srs/arm_rates.h"
#include "hrik/srs/analysis.h"
#include "test_support.h"

namespace hrik {
namespace {

// The closed form's joints when the base moves by the body twist h * (v, w)
// and the arm angle by h * psi_rate.
std::array<double, kArmJoints> solveMoved(const SrsGeometry& g, const Pose<double>& target, double psi, ArmBranch b,
                                          const Eigen::Vector3d& v, const Eigen::Vector3d& w, double psi_rate,
                                          double h) {
  Pose<double> base;
  base.p = h * v;
  if (w.norm() > 0) base.R = Eigen::AngleAxisd(h * w.norm(), w.normalized()).toRotationMatrix();
  return solveArm(g, base, target, ArmAlgorithm::kArmAngle, psi + h * psi_rate, b).q;
}

TEST(ArmRates, MatchCentralDifferencesOfTheClosedForm) {
  for (const char* name : {"justin", "lwr", "iiwa14"}) {
    auto m = test::loadShipped(name);
    const SrsGeometry& g = m->arms[0].geometry;
    std::mt19937_64 rng(31);
    int compared = 0, refused = 0;
    for (int n = 0; n < 1000; ++n) {
      const auto q = test::armJoints(m->arms[0], test::randomConfiguration(*m, rng));
      const Pose<double> target = armForwardKinematics(g, q.data());
      const double psi = armAngleOf(g, q.data());
      const ArmBranch b = branchOf(g, ArmAlgorithm::kArmAngle, q.data());
      const ArmSolution<double> s = solveArm(g, Pose<double>(), target, ArmAlgorithm::kArmAngle, psi, b);
      if (s.status != ArmStatus::kSolved || s.singularity_distance < 0.05) continue;
      ArmRates rates;
      if (!prepareArmRates(g, s.q.data(), rates)) {
        ++refused;
        continue;
      }
      const Eigen::Vector3d wrist = g.shoulder + rates.d;
      // Seven directions: the arm angle, three base translations, three rotations.
      for (int dir = 0; dir < 7; ++dir) {
        Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
        const double psi_rate = dir == 0 ? 1.0 : 0.0;
        if (dir >= 1 && dir <= 3) v(dir - 1) = 1.0;
        if (dir >= 4) w(dir - 4) = 1.0;
        double dq[kArmJoints];
        armJointRates(rates, -(v + w.cross(wrist)), -w, psi_rate, dq);
        auto central = [&](int k, double h) {
          const auto plus = solveMoved(g, target, psi, b, v, w, psi_rate, h);
          const auto minus = solveMoved(g, target, psi, b, v, w, psi_rate, -h);
          return wrapAngle(plus[k] - minus[k]) / (2 * h);
        };
        const double h = 2e-6;
        for (int k = 0; k < kArmJoints; ++k) {
          const double numeric = (4.0 * central(k, h / 2) - central(k, h)) / 3.0;  // Richardson: O(h^4)
          ASSERT_NEAR(dq[k], numeric, 1e-6 + 1e-5 * std::abs(numeric))
              << name << " sample " << n << " direction " << dir << " joint " << k;
        }
      }
      ++compared;
    }
    EXPECT_GT(compared, 500) << name;
    EXPECT_LT(refused, compared / 50 + 1) << name;  // regular solutions are rarely refused
  }
}

// Where the closed form itself degenerates (shoulder or wrist aligned), the
// rates are refused rather than returned as huge or NaN numbers.
TEST(ArmRates, RefusedAtSingularities) {
  auto m = test::loadShipped("lwr");
  const SrsGeometry& g = m->arms[0].geometry;
  double q[kArmJoints] = {0.3, 0.0, 0.2, 1.0, 0.1, 0.4, 0.0};  // q2 = 0: axes 1 and 3 aligned
  ArmRates rates;
  EXPECT_FALSE(prepareArmRates(g, q, rates));
  q[1] = 0.5;
  EXPECT_TRUE(prepareArmRates(g, q, rates));
  q[5] = 0.0;  // q6 = 0: axes 5 and 7 aligned
  EXPECT_FALSE(prepareArmRates(g, q, rates));
  q[5] = std::nan("");
  EXPECT_FALSE(prepareArmRates(g, q, rates));
}

// The singularity distance rebuilt from the joints is the closed form's own,
// on every branch, at random configurations; so are the cosines and sines.
TEST(ArmRates, SingularityDistanceFromTheJointsIsTheClosedFormsOwn) {
  for (const char* name : {"justin", "lwr", "iiwa14"}) {
    auto m = test::loadShipped(name);
    const SrsGeometry& g = m->arms[0].geometry;
    std::mt19937_64 rng(32);
    int compared = 0, near = 0;
    for (int n = 0; n < 2000; ++n) {
      const auto q = test::armJoints(m->arms[0], test::randomConfiguration(*m, rng));
      const Pose<double> target = armForwardKinematics(g, q.data());
      const double psi = armAngleOf(g, q.data());
      const ArmBranch b = branchOf(g, ArmAlgorithm::kArmAngle, q.data());
      const ArmSolution<double> s = solveArm(g, Pose<double>(), target, ArmAlgorithm::kArmAngle, psi, b);
      if (!reachesTarget(s.status)) continue;
      EXPECT_NEAR(armAngleSingularityDistance(g, s.q.data(), b), s.singularity_distance, 1e-9) << name << " " << n;
      for (int k = 0; k < kArmJoints; ++k) {  // the cosines and sines the closed form hands on
        EXPECT_NEAR(s.cos_q[k], std::cos(s.q[k]), 1e-12) << name << " " << n << " joint " << k;
        EXPECT_NEAR(s.sin_q[k], std::sin(s.q[k]), 1e-12) << name << " " << n << " joint " << k;
      }
      ++compared;
      near += s.singularity_distance < 0.26;
    }
    EXPECT_GT(compared, 1900) << name;
    EXPECT_GT(near, 100) << name;  // c5's range is well covered
  }
}

}  // namespace
}  // namespace hrik
