// One arm planned along a whole path known ahead (hrik/plan/arm_path_planner.h):
// where the stream's solves (each warm from the last) run into dead ends,
// the plan passes with every step within its bound; every planned
// configuration reaches its target exactly within the limits; a start off
// the path is one flagged step, an unreachable target is held.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "hrik/plan/arm_path_planner.h"
#include "hrik/solve/continuity.h"
#include "hrik/solve/solver.h"
#include "hrik/workloads/tracking_paths.h"
#include "test_support.h"

namespace hrik {
namespace {

using workloads::JointPath;
using workloads::PathKind;
using workloads::PathOptions;
using workloads::tcpPoses;

constexpr double kDuration = 3.0;  // seconds of path: 300 targets after the start

struct Path {
  JointPath joints;
  std::vector<Pose<double>> targets;  // one per sample, the start's included
};

Path makePath(const Model& m, std::uint64_t seed) {
  PathOptions o;
  o.kind = PathKind::kTame;
  o.duration_s = kDuration;
  o.seed = seed;
  Path p{JointPath(m, o), {}};
  for (int k = 0; k < p.joints.numSamples(); ++k) p.targets.push_back(tcpPoses(m, p.joints.sample(k))[0]);
  return p;
}

// Flagged steps of the stream: each target solved warm from the last
// command (q_init its motion continued), from the path's first configuration.
int streamFlagged(const Model& m, Solver& solver, const Path& p) {
  JointVector<double> last = p.joints.sample(0), step{}, q_init{};
  int flagged = 0;
  for (std::size_t k = 1; k < p.targets.size(); ++k) {
    const Pose<double>* now[1] = {&p.targets[k]};
    const Pose<double>* before[1] = {&p.targets[k - 1]};
    continueMotion(m, last.data(), step.data(), now, q_init.data());
    const SolveResult& r = solver.solve(now, q_init.data(), last.data(), before);
    if (!isValid(r.status)) continue;
    flagged += r.status == SolveStatus::kReconfiguration;
    for (int j = 0; j < m.num_joints; ++j) step[j] = r.q[j] - last[j];
    last = r.q;
  }
  return flagged;
}

JointVector<double> withArm(const Model& m, JointVector<double> q, const ArmJoints& a) {
  for (int k = 0; k < kArmJoints; ++k) q[m.arms[0].joint[k]] = a[k];
  return q;
}

// Every planned configuration reaches its target within the limits.
void expectExactWithinLimits(const Model& m, const JointVector<double>& context, const std::vector<Pose<double>>& targets,
                             const std::vector<ArmJoints>& plan) {
  for (std::size_t t = 0; t < plan.size(); ++t) {
    const JointVector<double> q = withArm(m, context, plan[t]);
    const Pose<double> tcp = tcpPoses(m, q)[0];
    ASSERT_LT((tcp.p - targets[t].p).norm(), 1e-9) << "target " << t;
    ASSERT_LT((tcp.R - targets[t].R).norm(), 1e-9) << "target " << t;
    for (int k = 0; k < kArmJoints; ++k) {
      const JointRange r = jointLimits(m, m.arms[0].joint[k], q.data());
      ASSERT_TRUE(plan[t][k] >= r.lower && plan[t][k] <= r.upper) << "target " << t << " joint " << k;
    }
  }
}

// The largest step of the plan, the first from `start`, each measured here;
// from step `first` on, every one within its bound.
double expectStepsWithinBound(const Model& m, const Continuity& c, const JointVector<double>& start,
                              const std::vector<ArmJoints>& plan, int first) {
  double largest = 0;
  for (std::size_t t = 0; t < plan.size(); ++t) {
    const JointVector<double> before = t == 0 ? start : withArm(m, start, plan[t - 1]);
    const double step = largestStep(m, withArm(m, start, plan[t]).data(), before.data(), c);
    if (static_cast<int>(t) >= first) EXPECT_TRUE(withinStepBound(step)) << "step " << t << ": " << step;
    largest = std::max(largest, step);
  }
  return largest;
}

class ArmPathPlannerOn : public ::testing::TestWithParam<const char*> {};

TEST_P(ArmPathPlannerOn, PassesWhereTheStreamRunsIntoADeadEnd) {
  auto m = test::loadShipped(GetParam());
  ASSERT_TRUE(m);
  Solver solver(*m, SolverSettings());
  const Continuity& c = solver.settings().continuity;
  // The first tame path whose stream flags a step: a dead end for a solver
  // that sees one target at a time.
  std::uint64_t seed = 1;
  for (; seed <= 40; ++seed)
    if (streamFlagged(*m, solver, makePath(*m, seed)) > 0) break;
  ASSERT_LE(seed, 40u) << "no tame path of these where the stream flags a step";
  const Path p = makePath(*m, seed);
  const int n = static_cast<int>(p.targets.size()) - 1;
  const JointVector<double> start = p.joints.sample(0);
  const std::vector<Pose<double>> ahead(p.targets.begin() + 1, p.targets.end());

  ArmPathPlanner planner(n);
  std::vector<ArmJoints> plan(n);
  const ArmPathPlanResult r = planner.plan(*m, 0, c, start.data(), true, ahead.data(), n, plan.data());
  EXPECT_EQ(r.unreachable, 0);
  EXPECT_EQ(r.flagged, 0) << "seed " << seed;
  // The step bound, measured here on every step, the first from the start.
  EXPECT_DOUBLE_EQ(r.largest_step, expectStepsWithinBound(*m, c, start, plan, 0)) << "seed " << seed;
  expectExactWithinLimits(*m, start, ahead, plan);
}

TEST_P(ArmPathPlannerOn, AStartOffThePathIsOneFlaggedStep) {
  auto m = test::loadShipped(GetParam());
  ASSERT_TRUE(m);
  const Continuity c;
  const Path p = makePath(*m, 3);
  const int n = static_cast<int>(p.targets.size()) - 1;
  const std::vector<Pose<double>> ahead(p.targets.begin() + 1, p.targets.end());
  JointVector<double> home = p.joints.sample(0);
  for (int k = 0; k < kArmJoints; ++k) home[m->arms[0].joint[k]] = 0.0;  // stretched, far from the path
  ArmPathPlanner planner(n);
  std::vector<ArmJoints> plan(n);
  const ArmPathPlanResult r = planner.plan(*m, 0, c, home.data(), true, ahead.data(), n, plan.data());
  EXPECT_EQ(r.flagged, 1);
  EXPECT_GT(r.largest_step, 1.0);
  EXPECT_FALSE(withinStepBound(largestStep(*m, withArm(*m, home, plan[0]).data(), home.data(), c)));
  expectStepsWithinBound(*m, c, home, plan, 1);
  expectExactWithinLimits(*m, home, ahead, plan);

  // Without a start, the plan starts wherever suits the path: no step flagged.
  const ArmPathPlanResult free = planner.plan(*m, 0, c, home.data(), false, ahead.data(), n, plan.data());
  EXPECT_EQ(free.flagged, 0);
  expectExactWithinLimits(*m, home, ahead, plan);
}

TEST_P(ArmPathPlannerOn, AnUnreachableTargetIsHeld) {
  auto m = test::loadShipped(GetParam());
  ASSERT_TRUE(m);
  const Continuity c;
  const Path p = makePath(*m, 5);
  const int n = static_cast<int>(p.targets.size()) - 1;
  std::vector<Pose<double>> ahead(p.targets.begin() + 1, p.targets.end());
  const int far = n / 2;
  ahead[far].p += Vec3<double>(10.0, 0.0, 0.0);  // 10 m away: beyond any arm's reach
  const JointVector<double> start = p.joints.sample(0);
  ArmPathPlanner planner(n);
  std::vector<ArmJoints> plan(n);
  const ArmPathPlanResult r = planner.plan(*m, 0, c, start.data(), true, ahead.data(), n, plan.data());
  EXPECT_EQ(r.unreachable, 1);
  EXPECT_EQ(r.flagged, 0);
  EXPECT_EQ(plan[far], plan[far - 1]);
  std::vector<Pose<double>> reached = ahead;
  reached[far] = ahead[far - 1];
  expectExactWithinLimits(*m, start, reached, plan);
}

INSTANTIATE_TEST_SUITE_P(SingleArms, ArmPathPlannerOn, ::testing::Values("lwr", "iiwa14"));

// On a torso (justin), each arm planned along a given torso path: every
// planned configuration, with that target's torso, reaches its target
// within the limits, every step within its bound.
TEST(ArmPathPlanner, PlansEachArmAlongAGivenTorsoPath) {
  auto m = test::loadShipped("justin");
  ASSERT_TRUE(m);
  const Continuity c;
  PathOptions o;
  o.kind = PathKind::kTame;
  o.duration_s = 1.0;
  o.seed = 2;
  const JointPath path(*m, o);
  const int n = path.numSamples() - 1;
  std::vector<double> torso(static_cast<std::size_t>(n) * m->num_joints);
  for (int t = 0; t < n; ++t) {
    JointVector<double> q = path.sample(t + 1);
    for (int a = 0; a < m->num_arms; ++a)  // the arms' columns are not read
      for (int k = 0; k < kArmJoints; ++k) q[m->arms[a].joint[k]] = std::numeric_limits<double>::quiet_NaN();
    std::copy(q.begin(), q.begin() + m->num_joints, &torso[static_cast<std::size_t>(t) * m->num_joints]);
  }
  const JointVector<double> start = path.sample(0);
  ArmPathPlanner planner(n);
  std::vector<ArmJoints> plan(n);
  std::vector<Pose<double>> targets(n);
  for (int a = 0; a < m->num_arms; ++a) {
    const Arm& arm = m->arms[a];
    for (int t = 0; t < n; ++t) targets[t] = tcpPoses(*m, path.sample(t + 1))[a];
    const ArmPathPlanResult r = planner.plan(*m, a, c, start.data(), true, targets.data(), n, plan.data(), torso.data());
    EXPECT_EQ(r.flagged, 0) << arm.name.c_str();
    EXPECT_EQ(r.unreachable, 0) << arm.name.c_str();
    for (int t = 0; t < n; ++t) {
      JointVector<double> q = path.sample(t + 1);
      for (int k = 0; k < kArmJoints; ++k) q[arm.joint[k]] = plan[t][k];
      const Pose<double> tcp = tcpPoses(*m, q)[a];
      ASSERT_LT((tcp.p - targets[t].p).norm(), 1e-9) << arm.name.c_str() << " target " << t;
      ASSERT_LT((tcp.R - targets[t].R).norm(), 1e-9) << arm.name.c_str() << " target " << t;
      for (int k = 0; k < kArmJoints; ++k) {
        const JointRange lim = jointLimits(*m, arm.joint[k], q.data());
        ASSERT_TRUE(plan[t][k] >= lim.lower && plan[t][k] <= lim.upper) << arm.name.c_str() << " target " << t;
        const double before = t == 0 ? start[arm.joint[k]] : plan[t - 1][k];
        ASSERT_LE(std::abs(plan[t][k] - before), stepBound(*m, arm.joint[k], c) * (1 + 1e-9))
            << arm.name.c_str() << " target " << t << " joint " << k;
      }
    }
    // The plan used the path's torso, not the start's: with the start's,
    // the last planned arm joints put the TCP elsewhere.
    JointVector<double> at_start = start;
    for (int k = 0; k < kArmJoints; ++k) at_start[arm.joint[k]] = plan[n - 1][k];
    EXPECT_GT((tcpPoses(*m, at_start)[a].p - targets[n - 1].p).norm(), 1e-3) << arm.name.c_str();
  }
}

// Held targets at the ends and everywhere: the first target held is the
// start (or, without one, the first planned configuration); a path of
// nothing but held targets is the start throughout; no targets, nothing;
// a rotation that is not one is held like an unreachable target.
TEST(ArmPathPlanner, HeldTargetsAtTheStartAndThroughout) {
  auto m = test::loadShipped("lwr");
  ASSERT_TRUE(m);
  const Continuity c;
  const Path p = makePath(*m, 2);
  const int n = static_cast<int>(p.targets.size()) - 1;
  std::vector<Pose<double>> ahead(p.targets.begin() + 1, p.targets.end());
  ahead[0].p += Vec3<double>(10.0, 0.0, 0.0);
  ahead[1].R(0, 0) += 0.5;  // not a rotation
  const JointVector<double> start = p.joints.sample(0);
  const ArmJoints start_arm = test::armJoints(m->arms[0], start);
  ArmPathPlanner planner(n);
  std::vector<ArmJoints> plan(n);
  ArmPathPlanResult r = planner.plan(*m, 0, c, start.data(), true, ahead.data(), n, plan.data());
  EXPECT_EQ(r.unreachable, 2);
  EXPECT_EQ(r.flagged, 0);
  EXPECT_EQ(plan[0], start_arm);
  EXPECT_EQ(plan[1], start_arm);
  r = planner.plan(*m, 0, c, start.data(), false, ahead.data(), n, plan.data());
  EXPECT_EQ(r.unreachable, 2);
  EXPECT_EQ(plan[0], plan[2]);
  EXPECT_EQ(plan[1], plan[2]);

  std::vector<Pose<double>> far(3, ahead[0]);
  r = planner.plan(*m, 0, c, start.data(), true, far.data(), 3, plan.data());
  EXPECT_EQ(r.unreachable, 3);
  for (int t = 0; t < 3; ++t) EXPECT_EQ(plan[t], start_arm);
  r = planner.plan(*m, 0, c, start.data(), true, far.data(), 0, plan.data());
  EXPECT_EQ(r.unreachable, 0);
  EXPECT_EQ(r.flagged, 0);
}

// A target whose wrist centre lies on joint 1's axis, inside a path: the arm
// angle's closed form can return joints that miss it, and the plan never
// outputs those: each planned configuration reaches its target, or repeats
// the one before (held).
TEST(ArmPathPlanner, NeverOutputsAConfigurationThatMissesItsTarget) {
  auto m = test::loadShipped("lwr");
  ASSERT_TRUE(m);
  const Path p = makePath(*m, 4);
  const int n = 30;
  const JointVector<double> start = p.joints.sample(0);
  ArmPathPlanner planner(n);
  std::vector<ArmJoints> plan(n);
  for (const int on_axis : {7, 8, 9}) {
    std::vector<Pose<double>> ahead(p.targets.begin() + 1, p.targets.begin() + 1 + n);
    ahead[on_axis] = Pose<double>{Mat3<double>::Identity(), Vec3<double>(0.0, 0.0, 1.1)};
    planner.plan(*m, 0, Continuity(), start.data(), true, ahead.data(), n, plan.data());
    for (int t = 0; t < n; ++t) {
      const Pose<double> tcp = tcpPoses(*m, withArm(*m, start, plan[t]))[0];
      const bool reached = (tcp.p - ahead[t].p).norm() < 1e-9 && (tcp.R - ahead[t].R).norm() < 1e-9;
      EXPECT_TRUE(reached || plan[t] == (t == 0 ? test::armJoints(m->arms[0], start) : plan[t - 1]))
          << "target " << on_axis << " on the axis: planned target " << t << " missed by "
          << (tcp.p - ahead[t].p).norm() << " m";
    }
  }
}

// The refinement reports a target whose added arm angles ran out before
// every neighbour was within half a bound: not at the default share on a
// path along the singularities, but with a share of 16.
TEST(ArmPathPlanner, SaysWhereTheRefinementRanOut) {
  auto m = test::loadShipped("lwr");
  ASSERT_TRUE(m);
  PathOptions o;
  o.kind = PathKind::kSingular;
  o.duration_s = 0.5;
  const JointPath path(*m, o);
  std::vector<Pose<double>> targets;
  for (int k = 1; k < path.numSamples(); ++k) targets.push_back(tcpPoses(*m, path.sample(k))[0]);
  const int n = static_cast<int>(targets.size());
  const JointVector<double> start = path.sample(0);
  std::vector<ArmJoints> plan(n);
  for (const int added : {ArmPathPlanOptions().refined_arm_angles, 16}) {
    ArmPathPlanOptions po;
    po.refined_arm_angles = added;
    ArmPathPlanner planner(n, po);
    const ArmPathPlanResult r = planner.plan(*m, 0, Continuity(), start.data(), true, targets.data(), n, plan.data());
    if (added == 16)
      EXPECT_GT(r.refinement_saturated, 0);
    else
      EXPECT_EQ(r.refinement_saturated, 0);
  }
}

TEST(ArmPathPlanner, MoreTargetsThanItsCapacityPlanNothing) {
  auto m = test::loadShipped("lwr");
  ASSERT_TRUE(m);
  const Path p = makePath(*m, 1);
  const JointVector<double> start = p.joints.sample(0);
  ArmPathPlanner planner(10);
  std::vector<ArmJoints> plan(11);
  const ArmPathPlanResult r = planner.plan(*m, 0, Continuity(), start.data(), true, p.targets.data(), 11, plan.data());
  EXPECT_EQ(r.unreachable, 11);
  EXPECT_EQ(r.flagged, 0);
  EXPECT_EQ(planner.plan(*m, 1, Continuity(), start.data(), true, p.targets.data(), 10, plan.data()).unreachable, 10)
      << "an arm the model does not have";
}

}  // namespace
}  // namespace hrik
