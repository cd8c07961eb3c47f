// A whole robot planned along a path known ahead
// (hrik/plan/whole_body_path_planner.h): on Justin, where the stream's
// torso jumps, the plan passes with every step within its bound and every
// row a valid configuration for both hands; on a single arm it is the arm's
// plan; a target that is not a pose is held, a path beyond the capacity is
// refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hrik/model/validity.h"
#include "hrik/plan/whole_body_path_planner.h"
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
  std::vector<Pose<double>> targets;  // after the start: row t's arm a at t * num_arms + a
  int n = 0;
};

Path makePath(const Model& m, std::uint64_t seed, PathKind kind = PathKind::kTame) {
  PathOptions o;
  o.kind = kind;
  o.duration_s = kDuration;
  o.seed = seed;
  Path p{JointPath(m, o), {}, 0};
  p.n = p.joints.numSamples() - 1;
  for (int k = 1; k <= p.n; ++k) {
    const auto poses = tcpPoses(m, p.joints.sample(k));
    for (int a = 0; a < m.num_arms; ++a) p.targets.push_back(poses[a]);
  }
  return p;
}

// Steps of the stream beyond the bound (each solve warm from the last, q_init
// the motion continued, from the path's first configuration); with
// placing_only, those that move a placing joint (a torso's) beyond it.
int streamFlagged(const Model& m, Solver& solver, const Path& p, bool placing_only = false) {
  const Continuity& c = solver.settings().continuity;
  JointVector<double> last = p.joints.sample(0), step{}, q_init{};
  int flagged = 0;
  std::array<const Pose<double>*, kMaxArms> now{};
  for (int t = 0; t < p.n; ++t) {
    for (int a = 0; a < m.num_arms; ++a) now[a] = &p.targets[static_cast<std::size_t>(t) * m.num_arms + a];
    continueMotion(m, last.data(), step.data(), now.data(), q_init.data());
    const SolveResult& r = solver.solve(now.data(), q_init.data(), last.data());
    if (!isValid(r.status)) continue;
    flagged += r.status == SolveStatus::kReconfiguration &&
               (!placing_only || !withinStepBound(placement_detail::placingStep(m, c, last.data(), r.q.data())));
    for (int j = 0; j < m.num_joints; ++j) step[j] = r.q[j] - last[j];
    last = r.q;
  }
  return flagged;
}

// The first tame path (seeds 1-60) whose stream flags a step (with
// placing_only, one that moves the torso beyond its bound), or 0.
std::uint64_t firstSeedWhereTheStreamFlags(const Model& m, Solver& solver, bool placing_only) {
  for (std::uint64_t seed = 1; seed <= 60; ++seed)
    if (streamFlagged(m, solver, makePath(m, seed), placing_only) > 0) return seed;
  return 0;
}

// Every row valid for its targets, each step (the first from start) within
// the bound: measured here, not taken from the result.
void expectValidAndWithinBound(const Model& m, const Continuity& c, const JointVector<double>& start, const Path& p,
                               const std::vector<double>& rows) {
  std::array<const Pose<double>*, kMaxArms> now{};
  for (int t = 0; t < p.n; ++t) {
    const double* q = &rows[static_cast<std::size_t>(t) * m.num_joints];
    for (int a = 0; a < m.num_arms; ++a) now[a] = &p.targets[static_cast<std::size_t>(t) * m.num_arms + a];
    const ValidityReport v = checkValidity(m, q, now.data());
    ASSERT_TRUE(v.valid) << "row " << t << ": " << v.position_error << " m, " << v.rotation_error << " rad, limits "
                         << v.limit_violation << ", coupling " << v.coupling_error;
    const double step = largestStep(m, q, t == 0 ? start.data() : q - m.num_joints, c);
    ASSERT_TRUE(withinStepBound(step)) << "row " << t << ": step " << step;
  }
}

TEST(WholeBodyPathPlanner, PassesWhereTheStreamFlagsAStep) {
  auto m = test::loadShipped("justin");
  ASSERT_TRUE(m);
  Solver solver(*m, SolverSettings());
  const Continuity& c = solver.settings().continuity;
  const std::uint64_t seed = firstSeedWhereTheStreamFlags(*m, solver, false);
  ASSERT_NE(seed, 0u) << "no tame path of these where the stream flags a step";
  const Path p = makePath(*m, seed);
  const JointVector<double> start = p.joints.sample(0);

  WholeBodyPathPlanner planner(*m, SolverSettings(), p.n);
  std::vector<double> rows(static_cast<std::size_t>(p.n) * m->num_joints);
  const WholeBodyPathPlanResult r = planner.plan(start.data(), true, p.targets.data(), p.n, rows.data());
  EXPECT_EQ(r.flagged, 0) << "seed " << seed;
  EXPECT_EQ(r.held, 0) << "seed " << seed;
  EXPECT_LE(r.largest_step, 1.0);
  expectValidAndWithinBound(*m, c, start, p, rows);
}

// Where the stream's torso jumps, the retries (the rest of the path placed
// again, kept only where that costs less) leave fewer steps beyond the
// bound than the first placement alone.
TEST(WholeBodyPathPlanner, RetriesLeaveFewerFlaggedSteps) {
  auto m = test::loadShipped("justin");
  ASSERT_TRUE(m);
  Solver solver(*m, SolverSettings());
  const Continuity& c = solver.settings().continuity;
  const std::uint64_t seed = firstSeedWhereTheStreamFlags(*m, solver, true);
  ASSERT_NE(seed, 0u) << "no tame path of these where the stream's torso jumps";
  const Path p = makePath(*m, seed);
  const JointVector<double> start = p.joints.sample(0);
  WholeBodyPathPlanOptions once;
  once.retries = 0;
  WholeBodyPathPlanner planner(*m, SolverSettings(), p.n), first_stream_only(*m, SolverSettings(), p.n, once);
  std::vector<double> rows(static_cast<std::size_t>(p.n) * m->num_joints), rows_once(rows.size());
  const WholeBodyPathPlanResult r = planner.plan(start.data(), true, p.targets.data(), p.n, rows.data());
  const WholeBodyPathPlanResult r_once = first_stream_only.plan(start.data(), true, p.targets.data(), p.n, rows_once.data());
  EXPECT_GT(r.retries_kept, 0) << "seed " << seed;
  EXPECT_LT(r.flagged, r_once.flagged) << "seed " << seed;
  EXPECT_EQ(r_once.retries, 0);
  // The counts are the rows' own.
  int flagged = 0;
  for (int t = 0; t < p.n; ++t) {
    const double* q = &rows[static_cast<std::size_t>(t) * m->num_joints];
    flagged += !withinStepBound(largestStep(*m, q, t == 0 ? start.data() : q - m->num_joints, c));
  }
  EXPECT_EQ(flagged, r.flagged);
}

TEST(WholeBodyPathPlanner, OnASingleArmIsTheArmsPlan) {
  auto m = test::loadShipped("lwr");
  ASSERT_TRUE(m);
  const Path p = makePath(*m, 3);
  const JointVector<double> start = p.joints.sample(0);
  WholeBodyPathPlanner planner(*m, SolverSettings(), p.n);
  std::vector<double> rows(static_cast<std::size_t>(p.n) * m->num_joints);
  const WholeBodyPathPlanResult r = planner.plan(start.data(), true, p.targets.data(), p.n, rows.data());
  EXPECT_EQ(r.stream_held, 0);
  EXPECT_EQ(r.placement.gaps, 0);

  ArmPathPlanner arm(p.n);
  std::vector<ArmJoints> plan(p.n);
  const ArmPathPlanResult a =
      arm.plan(*m, 0, SolverSettings().continuity, start.data(), true, p.targets.data(), p.n, plan.data());
  EXPECT_EQ(r.flagged, a.flagged);
  EXPECT_EQ(r.held, a.unreachable);
  for (int t = 0; t < p.n; ++t)
    for (int k = 0; k < kArmJoints; ++k)
      ASSERT_EQ(rows[static_cast<std::size_t>(t) * m->num_joints + m->arms[0].joint[k]], plan[t][k]) << t;
  expectValidAndWithinBound(*m, SolverSettings().continuity, start, p, rows);
}

TEST(WholeBodyPathPlanner, HoldsATargetThatIsNotAPose) {
  auto m = test::loadShipped("justin");
  ASSERT_TRUE(m);
  Path p = makePath(*m, 2);
  p.n = 100;
  p.targets.resize(static_cast<std::size_t>(p.n) * m->num_arms);
  for (int t = 40; t < 45; ++t) p.targets[static_cast<std::size_t>(t) * m->num_arms].p.x() = std::numeric_limits<double>::quiet_NaN();
  const JointVector<double> start = p.joints.sample(0);
  WholeBodyPathPlanner planner(*m, SolverSettings(), p.n);
  std::vector<double> rows(static_cast<std::size_t>(p.n) * m->num_joints);
  const WholeBodyPathPlanResult r = planner.plan(start.data(), true, p.targets.data(), p.n, rows.data());
  EXPECT_GE(r.held, 5);
  EXPECT_EQ(r.flagged, 0);
  for (double x : rows) ASSERT_TRUE(std::isfinite(x));
  // The other targets are reached.
  std::array<const Pose<double>*, kMaxArms> now{};
  for (int t = 0; t < p.n; ++t) {
    if (t >= 40 && t < 45) continue;
    for (int a = 0; a < m->num_arms; ++a) now[a] = &p.targets[static_cast<std::size_t>(t) * m->num_arms + a];
    EXPECT_TRUE(checkValidity(*m, &rows[static_cast<std::size_t>(t) * m->num_joints], now.data()).valid) << "row " << t;
  }
}

// Targets no configuration reaches, planned without a start: every arm
// target held, the rows q_start's (finite), nothing flagged.
TEST(WholeBodyPathPlanner, HoldsEveryTargetOfAPathOutOfReach) {
  auto m = test::loadShipped("justin");
  ASSERT_TRUE(m);
  Path p = makePath(*m, 2);
  p.n = 30;
  p.targets.resize(static_cast<std::size_t>(p.n) * m->num_arms);
  for (Pose<double>& target : p.targets) target.p.x() += 10.0;  // 10 m away
  const JointVector<double> start = p.joints.sample(0);
  WholeBodyPathPlanner planner(*m, SolverSettings(), p.n);
  std::vector<double> rows(static_cast<std::size_t>(p.n) * m->num_joints);
  for (const bool from_start : {false, true}) {
    const WholeBodyPathPlanResult r = planner.plan(start.data(), from_start, p.targets.data(), p.n, rows.data());
    EXPECT_EQ(r.held, p.n * m->num_arms);
    EXPECT_EQ(r.flagged, 0);
    EXPECT_EQ(r.stream_held, p.n);
    for (int t = 0; t < p.n; ++t)
      for (int j = 0; j < m->num_joints; ++j)
        ASSERT_EQ(rows[static_cast<std::size_t>(t) * m->num_joints + j], start[j]) << "row " << t << " joint " << j;
  }
}

TEST(WholeBodyPathPlanner, RefusesAPathBeyondItsCapacity) {
  auto m = test::loadShipped("justin");
  ASSERT_TRUE(m);
  const Path p = makePath(*m, 2);
  const JointVector<double> start = p.joints.sample(0);
  WholeBodyPathPlanner planner(*m, SolverSettings(), 10);
  std::vector<double> rows(static_cast<std::size_t>(p.n) * m->num_joints, 7.0);
  const WholeBodyPathPlanResult r = planner.plan(start.data(), true, p.targets.data(), 11, rows.data());
  EXPECT_EQ(r.held, 11 * m->num_arms);
  for (double x : rows) ASSERT_EQ(x, 7.0);
}

}  // namespace
}  // namespace hrik
