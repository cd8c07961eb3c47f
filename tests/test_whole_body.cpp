// Whole-body solver on Justin: closed-form arms inside LM over torso and arm
// angles. Every result reaches both TCPs exactly while tracking smooth
// paths; nearby guesses give valid solutions; an inactive arm holds.
#include <gtest/gtest.h>

#include <cstring>

#include "hrik/solve/whole_body_solver.h"
#include <random>
#include "hrik/solve/solver.h"
#include "hrik/workloads/tracking_paths.h"
#include "test_support.h"

namespace hrik {
namespace {

using test::Targets;
using test::tcpTargets;
using test::validConfiguration;

TEST(WholeBody, CoversJustinWithFiveVariables) {
  auto m = test::loadShipped("justin");
  WholeBodySolver solver(*m);
  ASSERT_TRUE(solver.valid());
  EXPECT_EQ(solver.numVariables(), 5);  // torso q1..q3 and two arm angles
  EXPECT_EQ(solver.lmParameters(), 5);  // TinySolver at the model's size
  EXPECT_EQ(solver.lmResiduals(), 48);
}

// The criteria reported with a result are those of the returned joints:
// recomputed here from q alone for c2 (static and variable limits) and c3.
TEST(WholeBody, ReportsEachCriterionOfTheResult) {
  auto m = test::loadShipped("justin");
  const Criteria o;
  WholeBodySolver solver(*m, WholeBodyOptions(), o);
  std::mt19937_64 rng(72);
  int with_limits = 0, solved = 0;
  for (int n = 0; n < 200; ++n) {
    const JointVector<double> q = validConfiguration(*m, rng);
    const JointVector<double> guess = test::nearbyGuess(*m, q, 0.05, rng);
    const Targets t = tcpTargets(*m, q);
    const SolveResult& r = solver.solve(t.ptr.data(), guess.data());
    if (r.status != SolveStatus::kSolved) continue;
    ++solved;
    JointVector<double> recoupled = guess;
    applyPassiveCouplings(*m, recoupled.data());
    double limits = 0, motion = 0;
    for (int j = 0; j < m->num_joints; ++j) {
      const JointRange lim = jointLimits(*m, j, r.q.data());
      const double gap = std::min(r.q[j] - lim.lower, lim.upper - r.q[j]);
      if (gap < o.limit_margin) limits += std::pow(o.weight_limits * (o.limit_margin - gap) / o.limit_margin, 2);
      if (!m->joints[j].passive) motion += std::pow(2.0 * o.weight_motion * std::sin(0.5 * (r.q[j] - recoupled[j])), 2);
    }
    EXPECT_NEAR(r.criteria.limits, limits, 1e-12 + 1e-9 * limits) << n;
    EXPECT_NEAR(r.criteria.motion, motion, 1e-12 + 1e-9 * motion) << n;
    EXPECT_EQ(r.criteria.elbow, 0.0);  // c1 off by default
    EXPECT_GE(r.criteria.singular, 0.0);
    with_limits += limits > 0;
  }
  EXPECT_GT(solved, 150);
  EXPECT_GT(with_limits, 50);  // c2 acted in many of them
}

TEST(WholeBody, TracksSmoothTwoArmPathsExactly) {
  auto m = test::loadShipped("justin");
  WholeBodySolver solver(*m);
  std::mt19937_64 rng(71);
  int solves = 0, valid = 0;
  double worst_p = 0, worst_r = 0;
  for (int path = 0; path < 10; ++path) {
    // A smooth joint-space path inside the limits; its TCPs are the targets.
    test::trackPath(
        *m, test::smoothPath(*m, rng), 500,
        [&](const Targets& t, const JointVector<double>& command, const Targets& previous) -> const SolveResult& {
          return solver.solve(t.ptr.data(), command.data(), command.data(), previous.ptr.data());
        },
        [&](int step, const SolveResult& r) {
          ASSERT_NE(r.status, SolveStatus::kInvalidInput);
          ASSERT_TRUE(r.report.finite);
          worst_p = std::max(worst_p, r.report.position_error);
          worst_r = std::max(worst_r, r.report.rotation_error);
          ASSERT_LT(r.report.position_error, 1e-9) << "path " << path << " step " << step;
          ASSERT_LT(r.report.rotation_error, 1e-9) << "path " << path << " step " << step;
          valid += isValid(r.status);  // a reconfiguration reaches the TCPs too (its steps: test_tracking.cpp)
          ++solves;
        });
  }
  std::printf("%d of %d tracking solves valid; worst TCP error %.2g m, %.2g rad\n", valid, solves, worst_p, worst_r);
  EXPECT_GE(valid, solves * 99 / 100);
}

TEST(WholeBody, NearbyGuessGivesAValidSolution) {
  auto m = test::loadShipped("justin");
  WholeBodySolver solver(*m);
  std::mt19937_64 rng(72);
  int valid = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const JointVector<double> q = validConfiguration(*m, rng);
    const Targets t = tcpTargets(*m, q);
    const JointVector<double> guess = test::nearbyGuess(*m, q, 0.05, rng);
    const SolveResult& r = solver.solve(t.ptr.data(), guess.data());
    ASSERT_TRUE(r.report.finite);
    valid += r.status == SolveStatus::kSolved;
  }
  std::printf("%d of %d valid from guesses within 0.05 rad\n", valid, n);
  EXPECT_GE(valid, n * 95 / 100);
}

TEST(WholeBody, InactiveArmHoldsItsJoints) {
  auto m = test::loadShipped("justin");
  WholeBodySolver solver(*m);
  std::mt19937_64 rng(73);
  const int left = m->findArm("left");
  for (int i = 0; i < 100; ++i) {
    const JointVector<double> q = validConfiguration(*m, rng);
    Targets t = tcpTargets(*m, q);
    t.ptr[left] = nullptr;
    const JointVector<double> guess = test::nearbyGuess(*m, q, 0.05, rng);
    const SolveResult& r = solver.solve(t.ptr.data(), guess.data());
    for (int k = 0; k < kArmJoints; ++k) ASSERT_EQ(r.q[m->arms[left].joint[k]], guess[m->arms[left].joint[k]]);
    ASSERT_LT(r.report.position_error, 1e-9);  // the right arm still exact
  }
}

TEST(WholeBody, DeterministicAndRejectsBadInput) {
  auto m = test::loadShipped("justin");
  WholeBodySolver a(*m), b(*m);
  std::mt19937_64 rng(74);
  for (int i = 0; i < 100; ++i) {
    const JointVector<double> q = validConfiguration(*m, rng);
    const Targets t = tcpTargets(*m, q);
    const JointVector<double> guess = validConfiguration(*m, rng);
    const JointVector<double> qa = a.solve(t.ptr.data(), guess.data()).q;
    b.solve(t.ptr.data(), q.data());  // different history
    const JointVector<double> qb = b.solve(t.ptr.data(), guess.data()).q;
    ASSERT_EQ(0, std::memcmp(qa.data(), qb.data(), sizeof(double) * m->num_joints));
  }
  Targets t = tcpTargets(*m, JointVector<double>{});
  t.pose[0].p.x() = std::nan("");
  const JointVector<double> zero{};
  EXPECT_EQ(a.solve(t.ptr.data(), zero.data()).status, SolveStatus::kInvalidInput);
}

}  // namespace
}  // namespace hrik

namespace hrik {
namespace {

// The restart variant finds valid solutions from uniformly random guesses,
// deterministically; the plain variant is what it improves on.
TEST(WholeBodyIterative, RandomGuessesMostlySolvedAndDeterministic) {
  auto m = test::loadShipped("justin");
  WholeBodyOptions o;
  o.restarts = 1000;
  WholeBodySolver iterative(*m, o), again(*m, o), plain(*m);
  std::mt19937_64 rng(75);
  int valid_iterative = 0, valid_plain = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const JointVector<double> q = validConfiguration(*m, rng);
    const Targets t = tcpTargets(*m, q);
    const JointVector<double> guess = test::randomConfiguration(*m, rng);
    const SolveResult& r = iterative.solve(t.ptr.data(), guess.data());
    ASSERT_TRUE(r.report.finite);
    if (r.status == SolveStatus::kSolved) {
      ++valid_iterative;
      ASSERT_LT(r.report.position_error, 1e-9);
    }
    const JointVector<double> q1 = r.q;
    const JointVector<double> q2 = again.solve(t.ptr.data(), guess.data()).q;
    ASSERT_EQ(0, std::memcmp(q1.data(), q2.data(), sizeof(double) * m->num_joints));
    valid_plain += plain.solve(t.ptr.data(), guess.data()).status == SolveStatus::kSolved;
  }
  std::printf("random guesses: %d of %d valid with restarts, %d without\n", valid_iterative, n, valid_plain);
  EXPECT_GE(valid_iterative, n * 995 / 1000);  // 99.96 % measured on 5,000 (docs/benchmarks.md)
  EXPECT_GT(valid_iterative, valid_plain + n / 4);
}

// A target message may lower the budget, never raise it: no restarts where
// none are configured, no more iterations than configured.
TEST(WholeBodyIterative, BudgetCanOnlyBeLowered) {
  auto m = test::loadShipped("justin");
  WholeBodyOptions o;
  o.restarts = 0;
  o.max_iterations = 3;
  o.max_recovery_rounds = 0;
  WholeBodySolver s(*m, o);
  s.setBudget(SolveBudget{30000, 30000});
  std::mt19937_64 rng(81);
  for (int i = 0; i < 50; ++i) {
    const Targets t = tcpTargets(*m, validConfiguration(*m, rng));
    const JointVector<double> guess = test::randomConfiguration(*m, rng);
    const SolveResult& r = s.solve(t.ptr.data(), guess.data());
    EXPECT_EQ(r.restarts, 0);
    EXPECT_LE(r.iterations, 3);
  }
  WholeBodyOptions iterative;
  iterative.restarts = 50;
  WholeBodySolver it(*m, iterative);
  it.setBudget(SolveBudget{0, 2});
  int most = 0;
  for (int i = 0; i < 50; ++i) {
    const Targets t = tcpTargets(*m, validConfiguration(*m, rng));
    const JointVector<double> guess = test::randomConfiguration(*m, rng);
    most = std::max(most, it.solve(t.ptr.data(), guess.data()).restarts);
  }
  EXPECT_LE(most, 2);
  EXPECT_GT(most, 0);  // some of 50 random guesses need a restart (60 % do without them)
}

// A cold solve's recovery rounds (further LM runs while nothing valid was
// found) stop at the deadline after the first: with zero tolerances and the
// largest configured counts, a deadline passed from its first check leaves
// at most the first run and one round, where the same solves without one
// run more.
TEST(WholeBody, RecoveryRoundsStopAtTheDeadline) {
  auto m = test::loadShipped("justin");
  SolverSettings settings;
  settings.whole_body.max_iterations = 100;
  settings.whole_body.max_recovery_rounds = 100;
  settings.whole_body.cost_change_tolerance = 0.0;
  settings.whole_body.step_tolerance = 0.0;
  Solver solver(*m, settings);
  ASSERT_TRUE(solver.valid());
  std::mt19937_64 rng(11);
  const JointVector<double> home = workloads::validConfiguration(*m, rng);
  int longer = 0;
  for (int n = 0; n < 40; ++n) {
    const JointVector<double> q = workloads::validConfiguration(*m, rng);
    const auto poses = workloads::tcpPoses(*m, q);
    const Pose<double>* t[kMaxArms] = {};
    for (int a = 0; a < m->num_arms; ++a) t[a] = &poses[a];
    const test::CountedDeadline passed(0);
    solver.setBudget(SolveBudget{0, 0, &passed, false});
    const SolveResult& cut = solver.solve(t, home.data());
    EXPECT_LE(cut.iterations, 2 * settings.whole_body.max_iterations) << "case " << n;
    const int cut_iterations = cut.iterations;
    const test::CountedDeadline never;
    solver.setBudget(SolveBudget{0, 0, &never, false});
    longer += solver.solve(t, home.data()).iterations > std::max(cut_iterations, 2 * settings.whole_body.max_iterations);
  }
  std::printf("%d of 40 cold solves ran more than two LM runs without a deadline\n", longer);
  EXPECT_GT(longer, 0) << "no case needed recovery rounds: the test shows nothing";
}

}  // namespace
}  // namespace hrik
