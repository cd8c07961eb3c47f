// The whole body's limit restoration (WholeBodyProblem::restoreLimits): from
// a point whose closed-form arms leave a joint a few mrad beyond its limit,
// next to a valid configuration, it returns a point that reaches every TCP
// with every joint within its limits, and that point becomes the solve's
// best; nearly always with no joint moved further than one solve may move it
// (max_step; the change is LM's Gauss-Newton step under the constraints).
#include <gtest/gtest.h>

#include <cstdio>

#include "hrik/criteria/joint_limits.h"
#include "hrik/model/validity.h"
#include "hrik/solve/whole_body_problem.h"
#include "test_support.h"

namespace hrik {
namespace {

// The largest distance beyond a limit of any joint of q (0: all within).
double largestViolation(const Model& m, const JointVector<double>& q) {
  double worst = 0.0;
  for (int j = 0; j < m.num_joints; ++j) {
    const JointRange lim = jointLimits(m, j, q.data());
    worst = std::max(worst, -limitGap(q[j], lim.lower, lim.upper));
  }
  return worst;
}

TEST(WholeBodyLimitRestoration, PutsJointsJustBeyondTheirLimitsBackWithASmallChange) {
  const auto m = test::loadShipped("justin");
  WholeBodyProblem p;
  ASSERT_TRUE(p.configure(*m, WholeBodyProblem::Setup(), Criteria()));
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::array<double, kMaxBodyResiduals> r{};
  int cases = 0, restored = 0, near = 0;
  for (int n = 0; n < 3000; ++n) {
    // A valid configuration with one arm joint within 3 mrad of a limit.
    JointVector<double> q = test::validConfiguration(*m, rng);
    const Arm& arm = m->arms[n % m->num_arms];
    const int j = arm.joint[n % kArmJoints];
    const JointRange lim = jointLimits(*m, j, q.data());
    const double inside = 0.0005 + 0.0025 * unit(rng);
    q[j] = unit(rng) < 0.5 ? lim.lower + inside : lim.upper - inside;
    JointVector<double> moved = q;
    for (int i = 0; i < m->num_joints; ++i) moved[i] += 0.01 * (unit(rng) - 0.5);
    const test::Targets t = test::tcpTargets(*m, q), previous = test::tcpTargets(*m, moved);
    std::array<double, kMaxBodyParameters> x;
    p.prepare(t.ptr.data(), q.data(), q.data(), previous.ptr.data(), x.data());
    // A point near it that leaves a joint up to 10 mrad beyond its limit (what LM leaves).
    for (int i = 0; i < p.numVariables(); ++i) x[i] += 0.01 * (unit(rng) - 0.5);
    if (!p.residuals(x.data(), r.data())) continue;
    const double violation = largestViolation(*m, p.lastPoint().q);
    if (!(violation > 1e-6 && violation < 0.01)) continue;
    ++cases;
    const JointVector<double> before = p.lastPoint().q;
    if (!p.restoreLimits(x.data(), 3)) continue;
    ++restored;
    const JointVector<double> after = p.lastPoint().q;
    EXPECT_EQ(largestViolation(*m, after), 0.0) << "case " << n;
    EXPECT_TRUE(checkValidity(*m, after.data(), t.ptr.data(), ValidityTolerances()).valid) << "case " << n;
    EXPECT_TRUE(p.best().valid()) << "case " << n;
    EXPECT_EQ(p.best().q, after) << "case " << n << ": the first valid point is the best";
    double change = 0.0;
    for (int i = 0; i < m->num_joints; ++i) change = std::max(change, std::abs(after[i] - before[i]));
    near += change < Continuity().max_step;
  }
  std::printf("%d cases beyond a limit, %d restored, %d of them within max_step\n", cases, restored, near);
  EXPECT_GT(cases, 500);
  EXPECT_GE(near, cases * 9 / 10);
}

}  // namespace
}  // namespace hrik
