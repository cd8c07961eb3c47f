// The shipped models load, and what the loader derives from them matches the
// dimensions they were generated from (tools/models/generate_models.py and
// the sidecars), written out here by hand.
#include <gtest/gtest.h>

#include "hrik/model/kinematics.h"
#include "hrik/loader/model_loader.h"
#include "test_support.h"

namespace hrik {
namespace {

using test::modelPath;

void expectVector(const Eigen::Vector3d& v, double x, double y, double z, const char* what) {
  EXPECT_NEAR(v.x(), x, 1e-12) << what;
  EXPECT_NEAR(v.y(), y, 1e-12) << what;
  EXPECT_NEAR(v.z(), z, 1e-12) << what;
}

TEST(ShippedModels, Load) {
  for (const char* name : {"justin", "lwr", "iiwa14"}) {
    LoadError err;
    auto m = loadModel(modelPath(name), &err);
    ASSERT_TRUE(m) << err.what();
    EXPECT_EQ(m->name.view(), name);
  }
}

// Invariants the kinematics rely on: parents before children, link <-> joint
// cross references consistent, unit axes.
TEST(ShippedModels, TreeIsConsistent) {
  for (const char* name : {"justin", "lwr", "iiwa14"}) {
    SCOPED_TRACE(name);
    const auto m = test::loadShipped(name);
    ASSERT_TRUE(m);
    EXPECT_EQ(m->links[0].parent, -1);
    for (int l = 1; l < m->num_links; ++l) {
      EXPECT_GE(m->links[l].parent, 0);
      EXPECT_LT(m->links[l].parent, l) << m->links[l].name.c_str();
      if (m->links[l].kind == JointKind::kRevolute) {
        EXPECT_EQ(m->joints[m->links[l].joint].link, l);
        EXPECT_NEAR(m->links[l].axis.norm(), 1.0, 1e-15);
      }
    }
    for (int j = 0; j < m->num_joints; ++j) EXPECT_EQ(m->links[m->joints[j].link].joint, j);
  }
}

TEST(ShippedModels, JustinStructure) {
  const auto m = test::loadShipped("justin");
  ASSERT_TRUE(m);
  // base + 4 torso links + 2 x (arm base, 7 links, flange, tcp).
  EXPECT_EQ(m->num_links, 25);
  EXPECT_EQ(m->num_joints, 18);
  EXPECT_EQ(m->num_passive, 1);
  EXPECT_EQ(m->numActiveJoints(), 17);

  const int t1 = m->findJoint("torso_1"), t2 = m->findJoint("torso_2"), t3 = m->findJoint("torso_3"),
            t4 = m->findJoint("torso_4");
  ASSERT_TRUE(t1 >= 0 && t2 >= 0 && t3 >= 0 && t4 >= 0);
  EXPECT_TRUE(m->joints[t4].passive);
  for (int j : {t1, t2, t3}) EXPECT_FALSE(m->joints[j].passive);
  const PassiveCoupling& c = m->passive[0];
  EXPECT_EQ(c.joint, t4);
  ASSERT_EQ(c.num_terms, 2);
  EXPECT_EQ(c.source[0], t2);
  EXPECT_EQ(c.source[1], t3);
  EXPECT_EQ(c.coeff[0], -1.0);
  EXPECT_EQ(c.coeff[1], -1.0);
  EXPECT_EQ(c.offset, 0.0);
  EXPECT_EQ(c.function, nullptr);

  ASSERT_EQ(m->num_variable_limits, 1);
  const VariableLimit& v = m->variable_limits[0];
  EXPECT_EQ(v.joint, t2);
  EXPECT_EQ(v.depends_on, t1);
  ASSERT_EQ(v.num_points, 5);
  const double x[] = {-3.0, -1.5, 0.0, 1.5, 3.0}, lo[] = {-0.2, -0.4, -0.5, -0.4, -0.2}, hi[] = {0.6, 1.0, 1.4, 1.0, 0.6};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(v.x[i], x[i]);
    EXPECT_EQ(v.lower[i], lo[i]);
    EXPECT_EQ(v.upper[i], hi[i]);
  }

  // Static limits and velocities from the URDF.
  EXPECT_EQ(m->joints[t2].lower, -0.5);
  EXPECT_EQ(m->joints[t2].upper, 1.4);
  EXPECT_EQ(m->joints[t4].velocity, 2.0);

  ASSERT_EQ(m->num_arms, 2);
  for (const char* side : {"right", "left"}) {
    SCOPED_TRACE(side);
    const int a = m->findArm(side);
    ASSERT_GE(a, 0);
    const Arm& arm = m->arms[a];
    const std::string prefix = std::string(side) + "_arm_";
    EXPECT_EQ(arm.base_link, m->findLink(prefix + "base"));
    EXPECT_EQ(arm.tcp_link, m->findLink(prefix + "tcp"));
    for (int k = 0; k < kArmJoints; ++k) {
      EXPECT_EQ(arm.joint[k], m->findJoint(prefix + "joint_" + std::to_string(k + 1)));
      EXPECT_EQ(arm.joint_link[k], m->findLink(prefix + "link_" + std::to_string(k + 1)));
    }
  }
  EXPECT_EQ(m->findArm("middle"), -1);
}

// lwr and each Justin arm: shoulder 0.31 above the arm base, upper arm 0.40,
// forearm 0.39, TCP 0.178 beyond the wrist; axes z y z y z y z.
TEST(ShippedModels, LwrArmGeometry) {
  for (const auto& [model, arm_name] : {std::pair{"lwr", "arm"}, {"justin", "right"}, {"justin", "left"}}) {
    SCOPED_TRACE(std::string(model) + " " + arm_name);
    const auto m = test::loadShipped(model);
    ASSERT_TRUE(m);
    const SrsGeometry& g = m->arms[m->findArm(arm_name)].geometry;
    expectVector(g.shoulder, 0, 0, 0.31, "shoulder");
    expectVector(g.elbow, 0, 0, 0.71, "elbow");
    expectVector(g.wrist, 0, 0, 1.10, "wrist");
    expectVector(g.tcp0.p, 0, 0, 1.278, "tcp");
    EXPECT_LT(rotationDistance(g.tcp0.R, Eigen::Matrix3d::Identity()), 1e-12);
    expectVector(g.wrist_in_tcp, 0, 0, -0.178, "wrist in tcp");
    for (int k = 0; k < kArmJoints; ++k) {
      const Eigen::Vector3d expected = k % 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
      EXPECT_LT((g.axis[k] - expected).norm(), 1e-12) << "axis " << k + 1;
    }
    EXPECT_NEAR(g.max_reach, 0.79, 1e-12);  // stretched: 0.40 + 0.39
    EXPECT_NEAR(g.min_reach, 0.01, 1e-9);   // folded back: 0.40 - 0.39
  }
}

// KUKA LBR iiwa 14 R820: 0.36 base-shoulder, 0.42, 0.40, flange 0.126.
TEST(ShippedModels, Iiwa14ArmGeometry) {
  const auto m = test::loadShipped("iiwa14");
  ASSERT_TRUE(m);
  ASSERT_EQ(m->num_arms, 1);
  const SrsGeometry& g = m->arms[0].geometry;
  expectVector(g.shoulder, 0, 0, 0.36, "shoulder");
  expectVector(g.elbow, 0, 0, 0.78, "elbow");
  expectVector(g.wrist, 0, 0, 1.18, "wrist");
  expectVector(g.tcp0.p, 0, 0, 1.306, "flange");
  expectVector(g.e, 0, 0, 0.42, "e");
  expectVector(g.u, 0, 0, 0.40, "u");
  EXPECT_NEAR(g.max_reach, 0.82, 1e-12);
  EXPECT_NEAR(g.min_reach, 0.02, 1e-9);
  EXPECT_EQ(m->arms[0].tcp_link, m->findLink("flange"));
  EXPECT_NEAR(m->joints[m->findJoint("joint_7")].upper, 175.0 * kPi / 180.0, 1e-9);
}

// Justin's arm bases at q = 0: torso column 0.9 high, mounts 0.2 to either
// side and 0.15 up, rolled by -+120 degrees about x.
TEST(ShippedModels, JustinArmBasesAtZero) {
  const auto m = test::loadShipped("justin");
  ASSERT_TRUE(m);
  LinkFrames<double> f;
  const JointVector<double> q{};
  forwardKinematics(*m, q.data(), f.data());
  for (const auto& [side, sign] : {std::pair{"right", -1.0}, {"left", 1.0}}) {
    SCOPED_TRACE(side);
    const Pose<double>& base = f[m->arms[m->findArm(side)].base_link];
    expectVector(base.p, 0, 0.2 * sign, 1.05, "base");
    const Eigen::Matrix3d R = Eigen::AngleAxisd(-sign * 2.0 * kPi / 3.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
    EXPECT_LT(rotationDistance(base.R, R), 1e-12);
  }
}

}  // namespace
}  // namespace hrik
