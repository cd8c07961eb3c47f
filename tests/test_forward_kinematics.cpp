// Tree forward kinematics, geometric Jacobians, passive couplings, variable
// limits and the arms' elbow / wrist points, each against a reference that
// does not share the code under test: Orocos KDL, central finite differences
// of the forward kinematics, the limit table as written in justin.yaml, and
// the geometric definition of the S-R-S points.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/treefksolverpos_recursive.hpp>

#include <ceres/jet.h>

#include "hrik/model/jacobian.h"
#include "hrik/model/kinematics.h"
#include "kdl_from_model.h"
#include "test_support.h"

namespace hrik {
namespace {

const char* const kShippedModels[] = {"justin", "lwr", "iiwa14"};

std::string modelName(const ::testing::TestParamInfo<const char*>& info) { return info.param; }

LinkFrames<double> fk(const Model& m, const JointVector<double>& q) {
  LinkFrames<double> f;
  forwardKinematics(m, q.data(), f.data());
  return f;
}

// Distance of point x from the line through p with direction w (unit).
double distanceToLine(const Eigen::Vector3d& x, const Eigen::Vector3d& p, const Eigen::Vector3d& w) {
  const Eigen::Vector3d r = x - p;
  return (r - w * w.dot(r)).norm();
}

// Axis of the joint that moves `link`, in the root frame.
Eigen::Vector3d jointAxis(const Model& m, const LinkFrames<double>& f, int link) {
  return f[link].R * m.links[link].axis;
}

// Rotation vector of R (axis * angle).
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd a(R);
  return a.angle() * a.axis();
}

// Central differences of the pose of a point fixed in `link`: rows 0-2 its
// velocity, rows 3-5 the angular velocity from the rotation difference
// R(q+h) R(q-h)^T, both in the root frame. move(q, j, step) changes joint j
// (and whatever follows from it); columns it leaves alone stay zero.
template <class Move>
Jacobian finiteDifferenceJacobian(const Model& m, const JointVector<double>& q, int link,
                                  const Eigen::Vector3d& point, Move move) {
  constexpr double h = 1e-6;
  Jacobian J = Jacobian::Zero();
  for (int j = 0; j < m.num_joints; ++j) {
    JointVector<double> qp = q, qm = q;
    if (!move(qp, j, h) || !move(qm, j, -h)) continue;
    const LinkFrames<double> fp = fk(m, qp), fm = fk(m, qm);
    J.col(j).head<3>() = (fp[link] * point - fm[link] * point) / (2 * h);
    J.col(j).tail<3>() = rotationVector(fp[link].R * fm[link].R.transpose()) / (2 * h);
  }
  return J;
}

// Every joint on its own, passive ones included (the unfolded Jacobian).
bool moveOne(JointVector<double>& q, int j, double step) {
  q[j] += step;
  return true;
}

class ShippedModel : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    model_ = test::loadShipped(GetParam());
    ASSERT_TRUE(model_);
  }
  std::unique_ptr<Model> model_;
};

// ------------------------------------------------------- (a) FK vs KDL tree

using ForwardKinematics = ShippedModel;

TEST_P(ForwardKinematics, EveryLinkMatchesKdlTree) {
  const Model& m = *model_;
  const KDL::Tree tree = kdlTree(m);
  ASSERT_EQ(static_cast<int>(tree.getNrOfSegments()), m.num_links - 1);
  ASSERT_EQ(static_cast<int>(tree.getNrOfJoints()), m.num_joints);
  // KDL numbers the tree's joints itself; map them to ours by name. Careful:
  // TreeFkSolverPos_recursive keeps a *copy* of the tree, and copying a
  // KDL::Tree renumbers its joints depth-first, so read the numbering from a
  // copy too (the original's q_nr follow insertion order, which need not
  // be depth-first).
  const KDL::Tree numbered(tree);
  std::vector<int> ours(m.num_joints, -1);
  for (const auto& entry : numbered.getSegments()) {
    const KDL::Joint& joint = GetTreeElementSegment(entry.second).getJoint();
    if (joint.getType() == KDL::Joint::None) continue;
    ours.at(GetTreeElementQNr(entry.second)) = m.findJoint(joint.getName());
  }
  for (int j : ours) ASSERT_GE(j, 0);

  KDL::TreeFkSolverPos_recursive solver(tree);
  KDL::JntArray qk(m.num_joints);
  KDL::Frame frame;
  std::mt19937_64 rng(11);
  double worst_p = 0, worst_r = 0;
  for (int n = 0; n < 5000; ++n) {
    const JointVector<double> q = test::randomConfiguration(m, rng);
    for (int i = 0; i < m.num_joints; ++i) qk(i) = q[ours[i]];
    const LinkFrames<double> f = fk(m, q);
    for (int l = 1; l < m.num_links; ++l) {
      ASSERT_GE(solver.JntToCart(qk, frame, m.links[l].name.c_str()), 0) << m.links[l].name.c_str();
      const Pose<double> ref = fromKdl(frame);
      worst_p = std::max(worst_p, test::positionError(f[l], ref));
      worst_r = std::max(worst_r, test::rotationError(f[l], ref));
    }
  }
  EXPECT_LT(worst_p, 1e-12);
  EXPECT_LT(worst_r, 1e-12);
}

// The reference must itself depend on q: moving any joint moves its link
// (guards the comparison above against comparing two constant frames).
TEST_P(ForwardKinematics, EveryJointMovesItsLink) {
  const Model& m = *model_;
  const JointVector<double> q0{};
  const LinkFrames<double> f0 = fk(m, q0);
  for (int j = 0; j < m.num_joints; ++j) {
    JointVector<double> q = q0;
    q[j] = 0.5;
    const LinkFrames<double> f = fk(m, q);
    EXPECT_NEAR(test::rotationError(f[m.joints[j].link], f0[m.joints[j].link]), 0.5, 1e-12) << j;
  }
}

// ------------------------------------ (e) elbow and wrist points from the FK

// The elbow and wrist centre computed from the link frames are the S-R-S
// points: W on axes 5-7 and fixed in the TCP frame, S on axes 1-3, E on axis
// 4 at the foot of the perpendicular from S, with |E - S| = |e|, |W - E| = |u|
// and the shoulder-wrist distance given by the reach constants.
TEST_P(ForwardKinematics, ElbowAndWristAreTheGeometricPoints) {
  const Model& m = *model_;
  std::mt19937_64 rng(12);
  for (int n = 0; n < 1000; ++n) {
    const JointVector<double> q = test::randomConfiguration(m, rng);
    const LinkFrames<double> f = fk(m, q);
    for (int a = 0; a < m.num_arms; ++a) {
      const Arm& arm = m.arms[a];
      const SrsGeometry& g = arm.geometry;
      const Eigen::Vector3d S = f[arm.base_link] * g.shoulder;
      const Eigen::Vector3d E = elbowPoint(arm, f.data());
      const Eigen::Vector3d W = wristCentre(arm, f.data());
      ASSERT_LT((W - f[arm.tcp_link] * g.wrist_in_tcp).norm(), 1e-12);
      for (int k = 0; k < kArmJoints; ++k) {
        if (k == 3) continue;
        const int l = arm.joint_link[k];
        ASSERT_LT(distanceToLine(k < 3 ? S : W, f[l].p, jointAxis(m, f, l)), 1e-12) << "axis " << k + 1;
      }
      const int l4 = arm.joint_link[3];
      const Eigen::Vector3d w4 = jointAxis(m, f, l4);
      ASSERT_LT(distanceToLine(E, f[l4].p, w4), 1e-12);
      ASSERT_NEAR((E - S).dot(w4), 0.0, 1e-12);
      ASSERT_NEAR((E - S).norm(), g.e.norm(), 1e-12);
      ASSERT_NEAR((W - E).norm(), g.u.norm(), 1e-12);
      const double q4 = q[arm.joint[3]];
      ASSERT_NEAR((W - S).squaredNorm(), g.reach_k0 + g.reach_kc * std::cos(q4) + g.reach_ks * std::sin(q4), 1e-12);
      ASSERT_GE((W - S).norm(), g.min_reach - 1e-12);
      ASSERT_LE((W - S).norm(), g.max_reach + 1e-12);
    }
  }
}

// At q = 0 the points are the stored zero-configuration ones.
TEST_P(ForwardKinematics, ElbowAndWristAtZero) {
  const Model& m = *model_;
  const LinkFrames<double> f = fk(m, JointVector<double>{});
  for (int a = 0; a < m.num_arms; ++a) {
    const Arm& arm = m.arms[a];
    EXPECT_LT((elbowPoint(arm, f.data()) - f[arm.base_link] * arm.geometry.elbow).norm(), 1e-12);
    EXPECT_LT((wristCentre(arm, f.data()) - f[arm.base_link] * arm.geometry.wrist).norm(), 1e-12);
    const Pose<double> tcp = f[arm.base_link] * arm.geometry.tcp0;
    EXPECT_LT(test::positionError(tcp, f[arm.tcp_link]), 1e-12);
    EXPECT_LT(test::rotationError(tcp, f[arm.tcp_link]), 1e-12);
  }
}

// linkFrame's short path (axis along +-x, y or z; origin without rotation)
// against its general Rodrigues form on the same links, with every other
// axis flipped so that both signs are covered.
TEST_P(ForwardKinematics, ShortPathMatchesGeneralRodrigues) {
  auto short_path = std::make_unique<Model>(*model_);
  int principal = 0, unrotated = 0;
  for (int l = 1; l < short_path->num_links; ++l) {
    Link& link = short_path->links[l];
    if (link.kind == JointKind::kRevolute && link.joint % 2 == 1) link.axis = -link.axis;
    completeLink(link);
    principal += link.principal_axis >= 0;
    unrotated += !link.origin_rotates;
  }
  ASSERT_GT(principal, 0);  // the shipped models take the short path
  ASSERT_GT(unrotated, 0);
  auto general = std::make_unique<Model>(*short_path);
  for (int l = 1; l < general->num_links; ++l) general->links[l].principal_axis = -1, general->links[l].origin_rotates = true;
  std::mt19937_64 rng(13);
  double worst = 0;
  for (int n = 0; n < 2000; ++n) {
    const JointVector<double> q = test::randomConfiguration(*model_, rng);
    const LinkFrames<double> a = fk(*short_path, q), b = fk(*general, q);
    for (int l = 1; l < model_->num_links; ++l)
      worst = std::max({worst, test::positionError(a[l], b[l]), test::rotationError(a[l], b[l])});
  }
  EXPECT_LT(worst, 1e-14);
}

INSTANTIATE_TEST_SUITE_P(Forward, ForwardKinematics, ::testing::ValuesIn(kShippedModels), modelName);

// --------------------------------------------------- (b) geometric Jacobian

using JacobianCheck = ShippedModel;

// Against central differences of the FK, at the TCP origin and at a point
// off it (which exercises the lever arm), over the full joint vector.
TEST_P(JacobianCheck, MatchesFiniteDifferencesAtTcp) {
  const Model& m = *model_;
  std::mt19937_64 rng(21);
  for (int n = 0; n < 100; ++n) {
    const JointVector<double> q = test::randomConfiguration(m, rng);
    const LinkFrames<double> f = fk(m, q);
    for (int a = 0; a < m.num_arms; ++a)
      for (const Eigen::Vector3d& point : {Eigen::Vector3d::Zero().eval(), Eigen::Vector3d(0.05, -0.1, 0.2)}) {
        Jacobian J;
        linkJacobian(m, f.data(), m.arms[a].tcp_link, point, J);
        const Jacobian Jfd = finiteDifferenceJacobian(m, q, m.arms[a].tcp_link, point, moveOne);
        ASSERT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-8) << "arm " << a << "\n" << J << "\n\n" << Jfd;
      }
  }
}

// Against KDL's ChainJntToJacSolver on the chains root -> TCP and arm base ->
// TCP. KDL's Jacobian is expressed in the chain's base frame with the chain
// tip as reference point; changeRefPoint moves it to the offset point.
TEST_P(JacobianCheck, MatchesKdlOnArmChains) {
  const Model& m = *model_;
  std::mt19937_64 rng(22);
  const Eigen::Vector3d point(-0.03, 0.07, 0.11);  // in the TCP frame
  for (int a = 0; a < m.num_arms; ++a) {
    const Arm& arm = m.arms[a];
    for (int root : {0, arm.base_link}) {
      std::vector<int> index;
      const KDL::Chain chain = kdlChain(m, root, arm.tcp_link, &index);
      ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), static_cast<int>(index.size()));
      ASSERT_GE(static_cast<int>(index.size()), kArmJoints);
      KDL::ChainJntToJacSolver solver(chain);
      KDL::JntArray qk(chain.getNrOfJoints());
      KDL::Jacobian jac(chain.getNrOfJoints());
      for (int n = 0; n < 500; ++n) {
        const JointVector<double> q = test::randomConfiguration(m, rng);
        const LinkFrames<double> f = fk(m, q);
        for (size_t i = 0; i < index.size(); ++i) qk(i) = q[index[i]];
        ASSERT_GE(solver.JntToJac(qk, jac), 0);
        const Eigen::Matrix3d Rb = f[root].R;  // KDL's base frame in the root frame
        jac.changeRefPoint(toKdl(Pose<double>{Rb.transpose() * f[arm.tcp_link].R, Eigen::Vector3d::Zero()}) *
                           KDL::Vector(point.x(), point.y(), point.z()));
        Jacobian J;
        linkJacobian(m, f.data(), arm.tcp_link, point, J);
        for (size_t i = 0; i < index.size(); ++i) {
          Eigen::Matrix<double, 6, 1> ref;
          for (int r = 0; r < 6; ++r) ref(r) = jac(r, i);
          ref.head<3>() = Rb * ref.head<3>().eval();
          ref.tail<3>() = Rb * ref.tail<3>().eval();
          ASSERT_LT((J.col(index[i]) - ref).cwiseAbs().maxCoeff(), 1e-12) << "arm " << a << " joint " << index[i];
        }
        // Joints off the chain have zero columns.
        for (int j = 0; j < m.num_joints; ++j)
          if (std::find(index.begin(), index.end(), j) == index.end() && root == 0) {
            ASSERT_EQ(J.col(j).cwiseAbs().maxCoeff(), 0.0) << j;
          }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Jacobian, JacobianCheck, ::testing::ValuesIn(kShippedModels), modelName);

// ------------------------------------------------- (c) passive coupling

class ForwardKinematicsPassive : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = test::loadShipped("justin");
    ASSERT_TRUE(model_);
    t1_ = model_->findJoint("torso_1"), t2_ = model_->findJoint("torso_2");
    t3_ = model_->findJoint("torso_3"), t4_ = model_->findJoint("torso_4");
    ASSERT_TRUE(t1_ >= 0 && t2_ >= 0 && t3_ >= 0 && t4_ >= 0);
  }
  // Uniform in [-2, 2] for every joint, the passive one garbage.
  JointVector<double> uncoupled(std::mt19937_64& rng) const {
    JointVector<double> q{};
    for (int j = 0; j < model_->num_joints; ++j) q[j] = std::uniform_real_distribution<double>(-2, 2)(rng);
    q[t4_] = 1e3;
    return q;
  }
  // Moves active joint j and re-derives the passive ones; passive joints
  // have no column of their own.
  bool moveActive(JointVector<double>& q, int j, double step) const {
    if (model_->joints[j].passive) return false;
    q[j] += step;
    applyPassiveCouplings(*model_, q.data());
    return true;
  }
  std::unique_ptr<Model> model_;
  int t1_, t2_, t3_, t4_;
};

TEST_F(ForwardKinematicsPassive, TorsoCouplingKeepsShoulderPlateLevel) {
  const Model& m = *model_;
  ASSERT_EQ(m.num_passive, 1);
  std::mt19937_64 rng(31);
  for (int n = 0; n < 1000; ++n) {
    const JointVector<double> q0 = uncoupled(rng);
    JointVector<double> q = q0;
    applyPassiveCouplings(m, q.data());
    ASSERT_NEAR(q[t4_], -(q0[t2_] + q0[t3_]), 1e-15);
    for (int j = 0; j < m.num_joints; ++j)
      if (j != t4_) {
        ASSERT_EQ(q[j], q0[j]) << "active joint " << j << " changed";
      }
    // The point of the coupling: torso_link_4 only turns about the vertical.
    const LinkFrames<double> f = fk(m, q);
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(q[t1_], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    ASSERT_LT(rotationDistance(f[m.joints[t4_].link].R, Rz), 1e-12);
  }
}

// A user coupling function (value and gradient) replaces the linear one:
// applyPassiveCouplings evaluates it, and carries its gradient into Jets
// (the whole body's Jacobian takes it too: test_whole_body_jacobian.cpp).

TEST_F(ForwardKinematicsPassive, UserCouplingFunction) {
  auto m = std::make_unique<Model>(*model_);
  const test::WavyTorsoCoupling wavy(*m);
  wavy.install(*m);
  std::mt19937_64 rng(33);
  for (int n = 0; n < 50; ++n) {
    JointVector<double> q = uncoupled(rng);
    const double expected = 0.3 * std::sin(q[t1_]) - q[t2_] - q[t3_] - 0.2 * q[t2_] * q[t3_];
    // Jets seeded on torso_1..3: the passive joint's derivatives are the gradient.
    using J3 = ceres::Jet<double, 3>;
    JointVector<J3> qj;
    for (int j = 0; j < m->num_joints; ++j) qj[j] = J3(q[j]);
    qj[t1_] = J3(q[t1_], 0), qj[t2_] = J3(q[t2_], 1), qj[t3_] = J3(q[t3_], 2);
    applyPassiveCouplings(*m, q.data());
    applyPassiveCouplings(*m, qj.data());
    ASSERT_NEAR(q[t4_], expected, 1e-15);
    ASSERT_EQ(qj[t4_].a, q[t4_]);
    EXPECT_NEAR(qj[t4_].v[0], 0.3 * std::cos(q[t1_]), 1e-15);
    EXPECT_NEAR(qj[t4_].v[1], -1.0 - 0.2 * q[t3_], 1e-15);
    EXPECT_NEAR(qj[t4_].v[2], -1.0 - 0.2 * q[t2_], 1e-15);
  }
}

// --------------------------------------------------- (d) variable limits

class ForwardKinematicsLimits : public ForwardKinematicsPassive {
 protected:
  JointRange torso2At(double torso_1) const {
    JointVector<double> q{};
    q[t1_] = torso_1;
    return jointLimits(*model_, t2_, q.data());
  }
};

// The table of justin.yaml, rows [torso_1, lower, upper]; the static URDF
// limits of torso_2 ([-0.5, 1.4]) do not narrow it anywhere.
struct LimitRow {
  double x, lower, upper;
};
constexpr LimitRow kTorso2Table[] = {{-3.0, -0.2, 0.6}, {-1.5, -0.4, 1.0}, {0.0, -0.5, 1.4}, {1.5, -0.4, 1.0}, {3.0, -0.2, 0.6}};

TEST_F(ForwardKinematicsLimits, Torso2AtTablePointsAndMidpoints) {
  for (const LimitRow& r : kTorso2Table) {
    const JointRange j = torso2At(r.x);
    EXPECT_NEAR(j.lower, r.lower, 1e-12) << r.x;
    EXPECT_NEAR(j.upper, r.upper, 1e-12) << r.x;
  }
  for (size_t i = 0; i + 1 < std::size(kTorso2Table); ++i) {
    const LimitRow &a = kTorso2Table[i], &b = kTorso2Table[i + 1];
    for (double t : {0.5, 0.2}) {  // midpoint and off-centre
      const JointRange j = torso2At(a.x + t * (b.x - a.x));
      EXPECT_NEAR(j.lower, a.lower + t * (b.lower - a.lower), 1e-12) << a.x << " t " << t;
      EXPECT_NEAR(j.upper, a.upper + t * (b.upper - a.upper), 1e-12) << a.x << " t " << t;
    }
  }
}

TEST_F(ForwardKinematicsLimits, ConstantBeyondTheEnds) {
  for (double x : {-3.0001, -4.0, -100.0}) {
    EXPECT_NEAR(torso2At(x).lower, -0.2, 1e-12);
    EXPECT_NEAR(torso2At(x).upper, 0.6, 1e-12);
  }
  for (double x : {3.0001, 4.0, 100.0}) {
    EXPECT_NEAR(torso2At(x).lower, -0.2, 1e-12);
    EXPECT_NEAR(torso2At(x).upper, 0.6, 1e-12);
  }
}

// Joints without a table keep their static URDF limits, whatever torso_1 is.
TEST_F(ForwardKinematicsLimits, OtherJointsKeepStaticLimits) {
  JointVector<double> q{};
  q[t1_] = 2.0;
  const JointRange r = jointLimits(*model_, t3_, q.data());
  EXPECT_DOUBLE_EQ(r.lower, -2.3);
  EXPECT_DOUBLE_EQ(r.upper, 0.3);
  const int a1 = model_->findJoint("right_arm_joint_1");
  EXPECT_NEAR(jointLimits(*model_, a1, q.data()).upper, 170.0 * kPi / 180.0, 1e-9);
}

TEST_F(ForwardKinematicsLimits, LimitViolation) {
  const Model& m = *model_;
  auto violation = [&](double torso_1, double torso_2) {
    JointVector<double> q{};
    q[t1_] = torso_1, q[t2_] = torso_2;
    applyPassiveCouplings(m, q.data());
    return limitViolation(m, q.data());
  };
  EXPECT_EQ(violation(0.0, 0.0), 0.0);
  EXPECT_EQ(violation(0.0, 1.39), 0.0);
  // At torso_1 = 2.25 the table allows [-0.3, 0.8] although the URDF allows 1.4.
  EXPECT_EQ(violation(2.25, 0.79), 0.0);
  EXPECT_NEAR(violation(2.25, 0.9), 0.1, 1e-12);
  EXPECT_NEAR(violation(2.25, -0.35), 0.05, 1e-12);
  EXPECT_NEAR(violation(-3.0, 0.7), 0.1, 1e-12);  // the table's end row
  // Static limits still count, and the worst violation is reported.
  JointVector<double> q{};
  q[m.findJoint("left_arm_joint_2")] = 2.2;
  q[m.findJoint("right_arm_joint_7")] = -3.0;
  EXPECT_NEAR(limitViolation(m, q.data()), 2.2 - 120.0 * kPi / 180.0, 1e-9);
  // Skipped joints do not count (the whole body's local search skips the
  // arm joints its closed forms rewrite).
  std::array<bool, kMaxJoints> skip{};
  skip[m.findJoint("left_arm_joint_2")] = true;
  EXPECT_NEAR(limitViolation(m, q.data(), skip.data()), 3.0 - 170.0 * kPi / 180.0, 1e-9);
  skip[m.findJoint("right_arm_joint_7")] = true;
  EXPECT_EQ(limitViolation(m, q.data(), skip.data()), 0.0);
}

}  // namespace
}  // namespace hrik
