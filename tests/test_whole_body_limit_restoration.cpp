// The whole body's limit restoration (WholeBodyProblem::restoreLimits): from
// a point whose closed-form arms leave a joint a few mrad beyond its limit,
// next to a valid configuration, it returns a point that reaches every TCP
// with every joint within its limits and its step bound, and that point
// becomes the solve's best; where it finds none, the best point is as it was.
#include <gtest/gtest.h>

#include <cstdio>

#include "hrik/model/kinematics.h"
#include "hrik/model/validity.h"
#include "hrik/solve/whole_body_problem.h"
#include "hrik/solve/whole_body_solver.h"
#include "hrik/workloads/tracking_paths.h"
#include "test_support.h"

namespace hrik {
namespace {

TEST(WholeBodyLimitRestoration, PutsJointsJustBeyondTheirLimitsBackWithinTheStepBound) {
  const auto m = test::loadShipped("justin");
  WholeBodyProblem p;
  ASSERT_TRUE(p.configure(*m, WholeBodyProblem::Setup(), Criteria()));
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::array<double, kMaxBodyResiduals> r{};
  int cases = 0, restored = 0;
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
    const double violation = limitViolation(*m, p.lastPoint().q.data());
    if (!(violation > 1e-6 && violation < 0.01)) continue;
    ++cases;
    const JointVector<double> best_before = p.best().q;
    if (!p.restoreLimits(x.data(), 3)) {
      EXPECT_EQ(p.best().q, best_before) << "case " << n << ": no continuation, the best point as it was";
      continue;
    }
    ++restored;
    const JointVector<double> after = p.lastPoint().q;
    EXPECT_LE(largestStep(*m, after.data(), q.data(), Continuity()), 1.0 + 1e-9) << "case " << n;
    EXPECT_EQ(limitViolation(*m, after.data()), 0.0) << "case " << n;
    EXPECT_TRUE(checkValidity(*m, after.data(), t.ptr.data(), ValidityTolerances()).valid) << "case " << n;
    EXPECT_TRUE(p.best().valid()) << "case " << n;
    EXPECT_EQ(p.best().q, after) << "case " << n << ": the first valid point is the best";
  }
  std::printf("%d cases beyond a limit, %d restored within the step bound\n", cases, restored);
  EXPECT_GT(cases, 500);
  EXPECT_GE(restored, cases * 3 / 4);
}

// In the solver: along full-range paths (joints dwelling next to their
// limits), each tracking solve given the same inputs with and without the
// restoration; with it, fewer end without a valid continuation.
TEST(WholeBodyLimitRestoration, LeavesFewerTrackingSolvesUnsolvedAlongFullRangePaths) {
  const auto m = test::loadShipped("justin");
  WholeBodyOptions without;
  without.restoration_rounds = 0;
  WholeBodySolver with_restoration(*m), without_restoration(*m, without);
  int unsolved_with = 0, unsolved_without = 0, solves = 0;
  for (int seed = 1; seed <= 4; ++seed) {
    workloads::PathOptions o;
    o.kind = workloads::PathKind::kFullRange;
    o.duration_s = 10;
    o.seed = seed;
    const workloads::JointPath path(*m, o);
    JointVector<double> command = path.sample(0), last_step{}, q_init{};
    test::Targets previous = test::tcpTargets(*m, command);
    for (int k = 1; k < path.numSamples(); ++k) {
      const test::Targets t = test::tcpTargets(*m, path.sample(k));
      continueMotion(*m, command.data(), last_step.data(), t.ptr.data(), q_init.data());
      const SolveResult& a = with_restoration.solve(t.ptr.data(), q_init.data(), command.data(), previous.ptr.data());
      const SolveResult& b =
          without_restoration.solve(t.ptr.data(), q_init.data(), command.data(), previous.ptr.data());
      ++solves;
      unsolved_with += a.status != SolveStatus::kSolved;
      unsolved_without += b.status != SolveStatus::kSolved;
      // Go on with the restoring solver's answer, or from the path itself after a miss.
      const bool solved = a.status == SolveStatus::kSolved;
      const JointVector<double> next = solved ? a.q : path.sample(k);
      for (int j = 0; j < m->num_joints; ++j) last_step[j] = solved ? next[j] - command[j] : 0.0;
      command = next;
      previous = t;
    }
  }
  std::printf("%d tracking solves: %d unsolved with the restoration, %d without\n", solves, unsolved_with,
              unsolved_without);
  EXPECT_GT(unsolved_without, 0);
  EXPECT_LT(unsolved_with, unsolved_without);
}

}  // namespace
}  // namespace hrik
