// The one validity check: TCPs, passive couplings, static and variable limits.
#include <gtest/gtest.h>

#include "hrik/model/validity.h"
#include "test_support.h"

namespace hrik {
namespace {

class Validity : public ::testing::Test {
 protected:
  void SetUp() override {
    m_ = test::loadShipped("justin");
    // A configuration well inside every limit: zeros with bent elbows.
    q_ = JointVector<double>{};
    for (int a = 0; a < m_->num_arms; ++a) q_[m_->arms[a].joint[3]] = 1.0;
    applyPassiveCouplings(*m_, q_.data());
    LinkFrames<double> f;
    forwardKinematics(*m_, q_.data(), f.data());
    for (int a = 0; a < m_->num_arms; ++a) tcp_[a] = f[m_->arms[a].tcp_link], ptr_[a] = &tcp_[a];
  }
  ValidityReport check(const JointVector<double>& q) const { return checkValidity(*m_, q.data(), ptr_.data()); }
  std::unique_ptr<Model> m_;
  JointVector<double> q_;
  std::array<Pose<double>, kMaxArms> tcp_;
  std::array<const Pose<double>*, kMaxArms> ptr_{};
};

TEST_F(Validity, TheTargetsOwnConfigurationIsValid) {
  const ValidityReport r = check(q_);
  EXPECT_TRUE(r.valid);
  EXPECT_LT(r.position_error, 1e-15);
  EXPECT_EQ(r.limit_violation, 0.0);
}

TEST_F(Validity, AMissedTcpIsInvalid) {
  tcp_[0].p.x() += 2e-6;
  EXPECT_FALSE(check(q_).valid);
  ptr_[0] = nullptr;  // an inactive arm is not checked
  EXPECT_TRUE(check(q_).valid);
}

TEST_F(Validity, APassiveJointOffItsCouplingIsInvalid) {
  JointVector<double> q = q_;
  q[m_->findJoint("torso_4")] += 1e-6;
  ptr_ = {};  // only the coupling is wrong
  const ValidityReport r = check(q);
  EXPECT_FALSE(r.valid);
  EXPECT_NEAR(r.coupling_error, 1e-6, 1e-12);
}

TEST_F(Validity, StaticAndVariableLimits) {
  ptr_ = {};
  JointVector<double> q = q_;
  q[m_->findJoint("right_arm_joint_2")] = 2.2;  // beyond +-120 deg
  EXPECT_FALSE(check(q).valid);
  q = q_;
  // torso_2 = 0.9 is inside its static range [-0.5, 1.4] but beyond the
  // table's upper limit at torso_1 = 2.5: 1.0 + (1 / 1.5) (0.6 - 1.0) = 0.733
  // (rows 1.5 and 3.0 of justin.yaml).
  q[m_->findJoint("torso_1")] = 2.5;
  q[m_->findJoint("torso_2")] = 0.9;
  applyPassiveCouplings(*m_, q.data());
  const ValidityReport r = check(q);
  EXPECT_FALSE(r.valid);
  EXPECT_NEAR(r.limit_violation, 0.9 - (1.0 + (2.5 - 1.5) / 1.5 * (0.6 - 1.0)), 1e-12);
}

TEST_F(Validity, NonFiniteJointsAreInvalid) {
  JointVector<double> q = q_;
  q[0] = std::nan("");
  const ValidityReport r = check(q);
  EXPECT_FALSE(r.finite);
  EXPECT_FALSE(r.valid);
}

}  // namespace
}  // namespace hrik
