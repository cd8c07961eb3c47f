// The criteria module: every penalty's slope is the derivative of its value
// (central differences away from its kinks), it acts exactly where it says,
// and every number of Criteria has one configuration key whose range holds
// its default. A new criterion adds its case here.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <string>

#include "hrik/criteria/elbow.h"
#include "hrik/criteria/joint_limits.h"
#include "hrik/criteria/motion.h"
#include "hrik/criteria/reach.h"
#include "hrik/criteria/singularity.h"
#include "hrik/criteria/step.h"
#include "hrik/criteria/tilt.h"
#include "hrik/solve/arm_ik.h"
#include "test_support.h"

namespace hrik {
namespace {

// The penalty's slope against central differences of its value over [lo, hi],
// skipping points within h of a kink.
void expectSlopeMatches(const char* name, const std::function<Penalty<double>(double)>& f, double lo, double hi,
                        std::initializer_list<double> kinks) {
  const double h = 1e-6;
  int compared = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double x = lo + (hi - lo) * i / 1000.0;
    bool near_kink = false;
    for (double k : kinks) near_kink = near_kink || std::abs(x - k) < 2 * h;
    if (near_kink) continue;
    const double numeric = (f(x + h).value - f(x - h).value) / (2 * h);
    ASSERT_NEAR(f(x).slope, numeric, 1e-6 * (1.0 + std::abs(numeric))) << name << " at " << x;
    ++compared;
  }
  EXPECT_GT(compared, 900) << name;
}

TEST(Criteria, EverySlopeIsTheDerivativeOfItsValue) {
  const Criteria c;
  expectSlopeMatches(
      "c2 limits", [&](double gap) { return limitPenalty(gap, c); }, -0.5, 1.0, {0.0, c.limit_margin});
  expectSlopeMatches(
      "c2 limits, flat beyond", [&](double gap) { return limitPenalty(gap, c, BeyondLimit::kFlat); }, -0.5, 1.0,
      {c.limit_margin});
  expectSlopeMatches(
      "c3 motion", [&](double q) { return motionPenalty(q, 0.4, 0.3); }, -6.0, 6.0, {});
  expectSlopeMatches(
      "c5 singularity", [&](double s) { return singularityPenalty(s, c); }, 0.0, 1.0, {c.singular_margin});
  expectSlopeMatches(
      "reach", [&](double excess) { return reachPenalty(excess, c); }, -0.01, 0.01, {-c.reach_margin});
}

TEST(Criteria, EachActsWhereItSays) {
  Criteria c;
  EXPECT_FALSE(limitPenalty(c.limit_margin + 1e-9, c).active);
  EXPECT_TRUE(limitPenalty(c.limit_margin - 1e-9, c).active);
  EXPECT_EQ(limitPenalty(c.limit_margin + 1e-9, c).value, 0.0);
  // Beyond the limit the steep term adds weight_beyond_limit per radian.
  EXPECT_NEAR(limitPenalty(-0.1, c).value - limitPenalty(-0.1, c, BeyondLimit::kFlat).value,
              0.1 * c.weight_beyond_limit, 1e-12);
  EXPECT_TRUE(singularityPenalty(0.1, c).active);
  EXPECT_FALSE(singularityPenalty(0.3, c).active);
  EXPECT_FALSE(reachPenalty(-1e-3, c).active);
  EXPECT_TRUE(reachPenalty(0.0, c).active);  // aimed reach_margin inside the reach
  EXPECT_FALSE(elbowActs(c));                 // off unless weighted
  c.weight_elbow = 2.0;
  c.elbow_points[1] = Eigen::Vector3d(1.0, 2.0, 3.0);
  EXPECT_TRUE(elbowActs(c));
  EXPECT_EQ(elbowResidual(Eigen::Vector3d(1.5, 2.0, 2.0), 1, c), Eigen::Vector3d(1.0, 0.0, -2.0));
  EXPECT_EQ(elbowSlope(c), 2.0);
  c.weight_singular = 0.0;
  EXPECT_FALSE(singularityPenalty(0.1, c).active);
  EXPECT_EQ(singularityPenalty(0.1, c).value, 0.0);
}

// c5 while tracking acts below the last command's tilt (or the margin, the
// lesser) with the margin's slope: never above it, so it does not push an
// arm away from a singularity, only resists moving nearer.
TEST(Criteria, ATiltActsOnlyBelowTheLastCommandsOwn) {
  const Criteria c;
  for (double floor : {c.tilt_margin, 0.2, 0.01}) {
    expectSlopeMatches(
        "c5 tilt", [&](double s) { return tiltPenalty(s, floor, c, TiltWeight::kArm); }, 0.0, 1.0, {floor});
    EXPECT_FALSE(tiltPenalty(floor, floor, c, TiltWeight::kArm).active) << floor;
    EXPECT_FALSE(tiltPenalty(floor + 0.1, floor, c, TiltWeight::kArm).active) << floor;
    const Penalty<double> below = tiltPenalty(floor - 0.005, floor, c, TiltWeight::kWholeBody);
    EXPECT_TRUE(below.active) << floor;
    EXPECT_NEAR(below.value, c.weight_tilt_body * 0.005 / c.tilt_margin, 1e-12) << floor;
  }
  // The floors of a configuration: its own tilts where they are below the
  // margin (joint 2 near 0 tilts the shoulder, joint 6 the wrist).
  const auto model = test::loadShipped("lwr");
  const SrsGeometry& g = model->arms[0].geometry;
  const double bent[kArmJoints] = {0.3, 1.0, -0.2, 1.1, 0.4, 0.9, 0.1};
  EXPECT_EQ(tiltFloors(g, bent, c), (TiltFloors{c.tilt_margin, c.tilt_margin}));
  const double near_singular[kArmJoints] = {0.3, 0.02, -0.2, 1.1, 0.4, -0.05, 0.1};
  const TiltFloors f = tiltFloors(g, near_singular, c);
  EXPECT_NEAR(f[0], std::sin(0.02), 1e-9);
  EXPECT_NEAR(f[1], std::sin(0.05), 1e-9);
}

// c6 acts beyond its solver's margin of the step bound, linearly, with the
// slope of its value: the single arm's step_margin, the whole body's
// step_margin_body (in its motion rows).
TEST(Criteria, TheStepCriterionActsBeyondItsSolversMargin) {
  Criteria c;
  c.step_margin = 0.2;
  c.step_margin_body = 0.8;
  const double bound = 0.02, inv_bound = 1.0 / bound;
  const double half = 2.0 * std::asin(0.25 * bound);  // a chord of half the bound
  for (double margin : {c.step_margin, c.step_margin_body}) {
    const double kink = 2.0 * std::asin(0.5 * margin * bound);
    expectSlopeMatches(
        "c6 step", [&](double q) { return stepPenalty(q, 0.1, inv_bound, margin, c); }, 0.1 - 2 * bound,
        0.1 + 2 * bound, {0.1 - kink, 0.1, 0.1 + kink});
    const Penalty<double> p = stepPenalty(0.1 + half, 0.1, inv_bound, margin, c);
    EXPECT_EQ(p.active, margin < 0.5) << margin;
    if (p.active) {
      EXPECT_NEAR(p.value, c.weight_step * (0.5 - margin), 1e-9);
    }
  }
  // The whole body's motion row: c3 alone at half the bound (below its margin), c6 added beyond.
  const double w = 0.3;
  EXPECT_NEAR(trackingMotionPenalty(0.1 + half, 0.1, w, inv_bound, c).value,
              motionPenalty(0.1 + half, 0.1, trackingMotionWeight(c, w, inv_bound)).value, 1e-12);
  c.step_margin_body = 0.2;
  EXPECT_GT(trackingMotionPenalty(0.1 + half, 0.1, w, inv_bound, c).value,
            motionPenalty(0.1 + half, 0.1, trackingMotionWeight(c, w, inv_bound)).value + 1.0);
  // The single arm's step row, with its own margin.
  const auto model = test::loadShipped("lwr");
  c.step_margin = 0.8;
  ArmAngleCriteria arm;
  arm.geometry = &model->arms[0].geometry;
  arm.criteria = &c;
  arm.tracking = true;
  arm.tilt_floor = {0.0, 0.0};
  for (int k = 0; k < kArmJoints; ++k) {
    arm.reference[k] = 0.1;
    arm.inv_step_bound[k] = inv_bound;
    arm.limits.lower[k] = -3.0, arm.limits.upper[k] = 3.0;
  }
  ArmSolution<double> s{};
  s.q.fill(0.1);
  s.q[2] = 0.1 + half;
  double r[ArmAngleCriteria::kResiduals];
  arm.residualsOf(s, r);
  EXPECT_EQ(r[ArmLayout::step(2)], 0.0) << "the whole body's margin, not the arm's";
  c.step_margin = 0.2;
  arm.residualsOf(s, r);
  EXPECT_NEAR(r[ArmLayout::step(2)], c.weight_step * 0.3, 1e-9);
}

TEST(Criteria, TheMotionWeightRisesWhileTheTargetsStandStill) {
  const Criteria c;
  Pose<double> a, b;
  b.p.x() = 0.05;
  const Pose<double>* targets[kMaxArms] = {&a};
  const Pose<double>* still[kMaxArms] = {&a};
  const Pose<double>* moved[kMaxArms] = {&b};
  EXPECT_EQ(motionWeight(c, targets, nullptr, 1), c.weight_motion);  // no previous targets: c3 alone
  EXPECT_EQ(motionWeight(c, targets, still, 1), c.weight_motion + c.weight_motion_still);
  EXPECT_NEAR(motionWeight(c, targets, moved, 1), c.weight_motion + c.weight_motion_still / 6.0, 1e-15);
}

TEST(Criteria, EveryNumberHasOneKeyWhoseRangeHoldsItsDefault) {
  const Criteria defaults;
  std::set<std::string> keys;
  std::set<const void*> members;
  for (const CriteriaKey& k : kCriteriaKeys) {
    EXPECT_TRUE(keys.insert(std::string(k.weight ? "weights." : "") + k.key).second) << k.key;
    EXPECT_TRUE(members.insert(&(defaults.*(k.member))).second) << k.key;
    const double v = k.degrees ? defaults.*(k.member) * 180.0 / kPi : defaults.*(k.member);
    EXPECT_TRUE(k.lower_inclusive ? v >= k.lower : v > k.lower) << k.key;
    EXPECT_LE(v, k.upper) << k.key;
  }
  // Every double of Criteria but the elbow points (read per arm name).
  EXPECT_EQ(static_cast<int>(members.size() * sizeof(double)),
            static_cast<int>(sizeof(Criteria) - sizeof(Criteria::elbow_points)));
}

}  // namespace
}  // namespace hrik
