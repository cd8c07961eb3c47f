// Closed-form S-R-S solutions: round trips from random configurations, every
// branch reproducing the TCP, infeasible and out-of-reach inputs.
#include <gtest/gtest.h>

#include <cstring>

#include <Eigen/SVD>

#include "hrik/model/jacobian.h"
#include "hrik/srs/analysis.h"
#include "test_support.h"

namespace hrik {
namespace {

using test::armJoints;

struct ArmCase {
  const char* model;
  int arm;
};

class ClosedForm : public ::testing::TestWithParam<ArmCase> {
 protected:
  void SetUp() override {
    model_ = test::loadShipped(GetParam().model);
    ASSERT_TRUE(model_);
    arm_ = &model_->arms[GetParam().arm];
  }
  // TCP and arm base frame of q by the tree forward kinematics.
  void frames(const JointVector<double>& q, Pose<double>& base, Pose<double>& tcp) const {
    LinkFrames<double> f;
    forwardKinematics(*model_, q.data(), f.data());
    base = f[arm_->base_link];
    tcp = f[arm_->tcp_link];
  }
  std::unique_ptr<Model> model_;
  const Arm* arm_ = nullptr;
};

TEST_P(ClosedForm, ProductOfExponentialsMatchesTreeKinematics) {
  std::mt19937_64 rng(1);
  for (int n = 0; n < 2000; ++n) {
    const JointVector<double> q = test::randomConfiguration(*model_, rng);
    Pose<double> base, tcp;
    frames(q, base, tcp);
    const auto qa = armJoints(*arm_, q);
    const Pose<double> poe = base * armForwardKinematics(arm_->geometry, qa.data());
    ASSERT_LT(test::positionError(poe, tcp), 1e-12);
    ASSERT_LT(test::rotationError(poe, tcp), 1e-12);
  }
}

// Smallest singular value of the arm's 6 x 6 Jacobian minor without the
// fixed joint (all seven columns for the arm angle): how well the joints are
// determined by the TCP. Joint errors grow like 1e-16 / sigma^2 near zero.
double subchainConditioning(const Model& m, const Arm& arm, const JointVector<double>& q, ArmAlgorithm alg) {
  LinkFrames<double> f;
  forwardKinematics(m, q.data(), f.data());
  Jacobian J;
  linkJacobian(m, f.data(), arm.tcp_link, Eigen::Vector3d::Zero(), J);
  Eigen::Matrix<double, 6, kArmJoints> Ja;
  for (int k = 0; k < kArmJoints; ++k) Ja.col(k) = J.col(arm.joint[k]);
  const int fixed = fixedJointIndex(alg);
  if (fixed < 0) return Eigen::JacobiSVD<Eigen::MatrixXd>(Ja).singularValues().minCoeff();
  Eigen::Matrix<double, 6, 6> Jm;
  for (int k = 0, c = 0; k < kArmJoints; ++k)
    if (k != fixed) Jm.col(c++) = Ja.col(k);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(Jm).singularValues().minCoeff();
}

TEST_P(ClosedForm, RoundTripReturnsTheJointsForEveryAlgorithm) {
  const SrsGeometry& g = arm_->geometry;
  constexpr double kWellConditioned = 1e-3;
  for (ArmAlgorithm alg : kAllArmAlgorithms) {
    std::mt19937_64 rng(2);
    int ill_conditioned = 0, near_singular = 0;
    double worst = 0.0;
    for (int n = 0; n < 10000; ++n) {
      const JointVector<double> q = test::randomConfiguration(*model_, rng);
      Pose<double> base, tcp;
      frames(q, base, tcp);
      const auto qa = armJoints(*arm_, q);
      const ArmSolution<double> s =
          solveArm(g, base, tcp, alg, redundancyValueOf(g, alg, qa.data()), branchOf(g, alg, qa.data()));
      ASSERT_TRUE(reachesTarget(s.status)) << toString(alg) << " sample " << n << ": " << toString(s.status);
      near_singular += s.status == ArmStatus::kNearSingular;
      if (subchainConditioning(*model_, *arm_, q, alg) < kWellConditioned) {
        ++ill_conditioned;  // the joints are not determined to 1e-9 there; the TCP still is (next test)
        continue;
      }
      for (int k = 0; k < kArmJoints; ++k) worst = std::max(worst, std::abs(wrapAngle(s.q[k] - qa[k])));
    }
    EXPECT_LT(worst, 1e-9) << toString(alg);
    // Holding a joint fixed adds algorithmic singularities (measured: 6-7 % of
    // random configurations for joints 1 and 2, 1 % for joint 3, 0.5 % for the
    // arm angle); a jump here means a singular set we do not expect.
    EXPECT_LE(ill_conditioned, 1000) << toString(alg);
    std::printf("%s %s: worst joint error %.3g rad; %d ill-conditioned, %d flagged near-singular\n",
                GetParam().model, toString(alg), worst, ill_conditioned, near_singular);
  }
}

TEST_P(ClosedForm, EveryExistingBranchReachesTheTcp) {
  const SrsGeometry& g = arm_->geometry;
  std::mt19937_64 rng(3);
  int existing = 0, total = 0;
  double worst_p = 0, worst_r = 0;
  for (int n = 0; n < 10000; ++n) {
    const JointVector<double> q = test::randomConfiguration(*model_, rng);
    Pose<double> base, tcp;
    frames(q, base, tcp);
    const auto qa = armJoints(*arm_, q);
    for (ArmAlgorithm alg : kAllArmAlgorithms) {
      std::array<ArmSolution<double>, kNumArmBranches> all;
      solveArmAllBranches(g, base, tcp, alg, redundancyValueOf(g, alg, qa.data()), all);
      for (const auto& s : all) {
        ++total;
        if (!reachesTarget(s.status)) continue;
        ++existing;
        const Pose<double> got = base * armForwardKinematics(g, s.q.data());
        worst_p = std::max(worst_p, test::positionError(got, tcp));
        worst_r = std::max(worst_r, test::rotationError(got, tcp));
      }
    }
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_r, 1e-9);
  EXPECT_GT(existing, total / 4);  // the branch of q always exists; most others too
  std::printf("%d of %d branch solutions exist; worst %.3g m, %.3g rad\n", existing, total, worst_p, worst_r);
}

// A search solves one target at many arm angles from its prepared stages; it
// must get what solving each arm angle on its own gets, to the bit, next to
// every singularity too (its results are compared and kept by their steps).
// The routes share their stages' code: this checks how they are put
// together (which elbow's stages, which frame, which rotation each branch
// takes), not the stages themselves (the round trips above do).
TEST_P(ClosedForm, APreparedTargetSolvesEveryArmAngleAsASolveOnItsOwnDoes) {
  const SrsGeometry& g = arm_->geometry;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  // Bit for bit: a NaN equals itself, -0 and +0 differ.
  const auto bitwiseEqual = [](const ArmSolution<double>& a, const ArmSolution<double>& b) {
    const auto same = [](const double& x, const double& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
    for (int k = 0; k < kArmJoints; ++k)
      if (!same(a.q[k], b.q[k]) || !same(a.cos_q[k], b.cos_q[k]) || !same(a.sin_q[k], b.sin_q[k])) return false;
    return a.status == b.status && same(a.reach_excess, b.reach_excess) && same(a.feasibility, b.feasibility) &&
           same(a.wrist_feasibility, b.wrist_feasibility) && same(a.singularity_distance, b.singularity_distance);
  };
  for (int n = 0; n < 3000; ++n) {
    JointVector<double> q = test::randomConfiguration(*model_, rng);
    // A third of them on or next to a shoulder, elbow or wrist singularity.
    const int singular = n % 9;
    const double tilt = n % 2 ? 0.0 : 1e-7;
    if (singular == 1) q[arm_->joint[1]] = tilt;
    if (singular == 2) q[arm_->joint[3]] = g.reach_phase + tilt;
    if (singular == 3) q[arm_->joint[5]] = tilt;
    Pose<double> base, tcp;
    frames(q, base, tcp);
    const ArmAngleTarget<double> at = prepareArmAngleTarget(g, base, tcp);
    // The configuration's own arm angle (where its wrist singularity lies),
    // 0 and pi (where a shoulder singularity lies), two at random.
    const auto qa = armJoints(*arm_, q);
    const double own_psi = armAngleOf(g, qa.data());
    for (int i = 0; i < 5; ++i) {
      const double psi = i == 0 ? own_psi : i == 1 ? 0.0 : i == 2 ? kPi : angle(rng);
      std::array<ArmSolution<double>, kNumArmBranches> all, prepared_all;
      solveArmAllBranches(g, base, tcp, ArmAlgorithm::kArmAngle, psi, all);
      solveArmAtAngleAllBranches(g, at, psi, prepared_all);
      for (int b = 0; b < kNumArmBranches; ++b) {
        const ArmBranch branch = ArmBranch::fromIndex(b);
        const ArmSolution<double> own = solveArm(g, base, tcp, ArmAlgorithm::kArmAngle, psi, branch);
        ASSERT_TRUE(bitwiseEqual(own, solveArmAtAngle(g, at, psi, branch))) << "sample " << n << " branch " << b;
        ASSERT_TRUE(bitwiseEqual(own, prepared_all[b])) << "sample " << n << " branch " << b;
        ASSERT_TRUE(bitwiseEqual(own, all[b])) << "sample " << n << " branch " << b;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedArms, ClosedForm,
                         ::testing::Values(ArmCase{"lwr", 0}, ArmCase{"iiwa14", 0}, ArmCase{"justin", 0},
                                           ArmCase{"justin", 1}),
                         [](const auto& info) {
                           return std::string(info.param.model) + "_" + std::to_string(info.param.arm);
                         });

}  // namespace
}  // namespace hrik
