// The nonlinear baseline (plain LM over all joints) on Justin: its analytic
// Jacobian against central differences, validity from nearby guesses, held
// arms, determinism and bad or unreachable input.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <memory>

#include "hrik/solve/nonlinear_solver.h"
#include "hrik/math/rotation_error.h"
#include "test_support.h"

namespace hrik {
namespace {

using test::Targets;
using test::tcpTargets;
using test::validConfiguration;

TEST(NonlinearRotationError, LogMapAndItsRate) {
  std::mt19937_64 rng(80);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const double angle = i < 10 ? 1e-9 * i : (i < 20 ? kPi - 1e-3 * (i - 9) : 3.1 * std::abs(u(rng)));
    const Eigen::Matrix3d Rt = Eigen::AngleAxisd(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
                                   .toRotationMatrix();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * Rt;
    const Eigen::Vector3d phi = rotationErrorVector(R, Rt);
    ASSERT_LT((phi - angle * axis).norm(), 1e-12 + 1e-12 * angle) << i;
    ASSERT_NEAR(phi.norm(), rotationDistance(R, Rt), 1e-12);
    if (angle > kPi - 0.02) continue;  // the log map jumps at pi
    // d phi / dt for R(t) = Rot(omega t) R against central differences.
    const Eigen::Vector3d omega(u(rng), u(rng), u(rng));
    const double h = 1e-6;
    const Eigen::Vector3d dphi = (rotationErrorVector(Eigen::AngleAxisd(h * omega.norm(), omega.normalized()) * R, Rt) -
                                  rotationErrorVector(Eigen::AngleAxisd(-h * omega.norm(), omega.normalized()) * R, Rt)) /
                                 (2.0 * h);
    ASSERT_LT((rotationErrorRate(phi) * omega - dphi).norm(), 1e-7) << i;
  }
}

// The analytic Jacobian of every row block against central differences, at
// configurations near and beyond limits and singular margins, with large
// orientation errors, both arms active and one held.
TEST(NonlinearJacobian, MatchesCentralDifferences) {
  auto m = test::loadShipped("justin");
  const NonlinearOptions o;
  const Criteria c;
  NonlinearProblem problem(*m, o, c);
  using R = Eigen::Matrix<double, kNonlinearResiduals, 1>;
  using J = Eigen::Matrix<double, kNonlinearResiduals, kNonlinearParameters>;
  std::mt19937_64 rng(81);
  int nonzero_limit_slopes = 0, nonzero_singular_slopes = 0, variable_limit_slopes = 0;
  const int torso_1 = m->findJoint("torso_1"), torso_2 = m->findJoint("torso_2");
  double worst = 0;
  for (int i = 0; i < 200; ++i) {
    const JointVector<double> q_target = validConfiguration(*m, rng);
    Targets t = tcpTargets(*m, q_target);
    if (i % 4 == 3) t.ptr[1] = nullptr;  // left arm held
    const JointVector<double> held = test::nearbyGuess(*m, q_target, 0.5, rng);
    const JointVector<double> reference = test::nearbyGuess(*m, q_target, 0.5, rng);
    problem.prepare(t.ptr.data(), held.data(), reference.data());
    // Off the coupling and partly beyond limits: every row block is active.
    const JointVector<double> q = test::nearbyGuess(*m, q_target, 0.6, rng);
    Eigen::Matrix<double, kNonlinearParameters, 1> x = Eigen::Matrix<double, kNonlinearParameters, 1>::Zero();
    for (int j = 0; j < m->num_joints; ++j) x(j) = q[j];
    R r0, rp, rm;
    J analytic;
    ASSERT_TRUE(problem(x.data(), r0.data(), analytic.data()));
    const double h = 1e-6;
    for (int c = 0; c < kNonlinearParameters; ++c) {
      Eigen::Matrix<double, kNonlinearParameters, 1> xp = x, xm = x;
      xp(c) += h, xm(c) -= h;
      problem(xp.data(), rp.data(), nullptr);
      problem(xm.data(), rm.data(), nullptr);
      const R numeric = (rp - rm) / (2.0 * h);
      for (int k = 0; k < kNonlinearResiduals; ++k) {
        // Differences lose eps |r| / h to rounding (weighted residuals reach
        // 1e4), hence the second term.
        const double tolerance = 1e-6 * (1.0 + std::abs(numeric(k))) + 1e-9 * std::abs(r0(k));
        const double err = std::abs(analytic(k, c) - numeric(k)) / tolerance;
        worst = std::max(worst, err);
        ASSERT_LT(err, 1.0) << "sample " << i << " row " << k << " column " << c << ": analytic " << analytic(k, c)
                            << ", differences " << numeric(k);
      }
      if (!problem.isFree(c)) {
        ASSERT_EQ(analytic.col(c).norm(), 0.0);
      }
    }
    // Rows by block.
    const NonlinearLayout L = nonlinearLayoutOf(*m);
    const int limits = L.limit(0), singular = L.singular(0);
    nonzero_limit_slopes += (analytic.middleRows(limits, m->num_joints).array() != 0.0).count();
    variable_limit_slopes += analytic(limits + torso_2, torso_1) != 0.0;
    nonzero_singular_slopes += (analytic.middleRows(singular, 2 * m->num_arms).array() != 0.0).count();
  }
  std::printf("worst Jacobian difference %.2g of its tolerance; slopes seen: %d limit, %d variable-limit, %d singular\n", worst,
              nonzero_limit_slopes, variable_limit_slopes, nonzero_singular_slopes);
  EXPECT_GT(nonzero_limit_slopes, 200);
  EXPECT_GT(variable_limit_slopes, 10);
  EXPECT_GT(nonzero_singular_slopes, 20);
}

TEST(Nonlinear, CoversJustinNotBeyondItsSizes) {
  auto m = test::loadShipped("justin");
  EXPECT_TRUE(NonlinearSolver(*m).valid());
  auto big = std::make_unique<Model>(*m);
  big->num_joints = kNonlinearParameters + 1;  // only the count matters to valid()
  NonlinearSolver beyond(*big);
  EXPECT_FALSE(beyond.valid());
  const Targets t = tcpTargets(*m, JointVector<double>{});
  const JointVector<double> zero{};
  EXPECT_EQ(beyond.solve(t.ptr.data(), zero.data()).status, SolveStatus::kInvalidInput);
}

TEST(Nonlinear, NearbyGuessMostlyValid) {
  auto m = test::loadShipped("justin");
  NonlinearSolver solver(*m);
  std::mt19937_64 rng(82);
  int valid = 0, iterations = 0;
  double worst_coupling = 0;
  const int n = 1000;
  const int passive = m->passive[0].joint;
  for (int i = 0; i < n; ++i) {
    const JointVector<double> q = validConfiguration(*m, rng);
    const Targets t = tcpTargets(*m, q);
    const JointVector<double> guess = test::nearbyGuess(*m, q, 0.05, rng);
    const SolveResult& r = solver.solve(t.ptr.data(), guess.data());
    ASSERT_TRUE(r.report.finite);
    // The status is the shared check of the returned (recoupled) joints.
    const ValidityReport check = checkValidity(*m, r.q.data(), t.ptr.data());
    ASSERT_EQ(check.valid, r.status == SolveStatus::kSolved);
    ASSERT_EQ(check.coupling_error, 0.0);
    valid += check.valid;
    iterations += r.iterations;
    JointVector<double> coupled = solver.iterate();
    applyPassiveCouplings(*m, coupled.data());
    worst_coupling = std::max(worst_coupling, std::abs(solver.iterate()[passive] - coupled[passive]));
  }
  std::printf("%d of %d valid from guesses within 0.05 rad; %.1f iterations on average; worst |q_p - g(q)| of LM %.2g\n",
              valid, n, double(iterations) / n, worst_coupling);
  EXPECT_GE(valid, n * 90 / 100);  // 981 measured
}

TEST(Nonlinear, InactiveArmHoldsItsJoints) {
  auto m = test::loadShipped("justin");
  NonlinearSolver solver(*m);
  std::mt19937_64 rng(83);
  const int left = m->findArm("left");
  int valid = 0;
  for (int i = 0; i < 100; ++i) {
    const JointVector<double> q = validConfiguration(*m, rng);
    Targets t = tcpTargets(*m, q);
    t.ptr[left] = nullptr;
    const JointVector<double> guess = test::nearbyGuess(*m, q, 0.05, rng);
    const SolveResult& r = solver.solve(t.ptr.data(), guess.data());
    for (int k = 0; k < kArmJoints; ++k) ASSERT_EQ(r.q[m->arms[left].joint[k]], guess[m->arms[left].joint[k]]);
    valid += r.status == SolveStatus::kSolved;
  }
  EXPECT_GE(valid, 80);  // the right arm still reaches its target
}

TEST(Nonlinear, DeterministicWhateverCameBefore) {
  auto m = test::loadShipped("justin");
  NonlinearSolver a(*m), b(*m);
  std::mt19937_64 rng(84);
  for (int i = 0; i < 100; ++i) {
    const JointVector<double> q = validConfiguration(*m, rng);
    const Targets t = tcpTargets(*m, q);
    const JointVector<double> guess = test::nearbyGuess(*m, q, 0.3, rng);
    const JointVector<double> qa = a.solve(t.ptr.data(), guess.data()).q;
    b.solve(t.ptr.data(), validConfiguration(*m, rng).data());  // different history
    const JointVector<double> qb = b.solve(t.ptr.data(), guess.data()).q;
    ASSERT_EQ(0, std::memcmp(qa.data(), qb.data(), sizeof(double) * m->num_joints)) << i;
    const JointVector<double> qa2 = a.solve(t.ptr.data(), guess.data()).q;
    ASSERT_EQ(0, std::memcmp(qa.data(), qa2.data(), sizeof(double) * m->num_joints)) << i;
  }
}

TEST(Nonlinear, RejectsBadInputWithoutSolving) {
  auto m = test::loadShipped("justin");
  NonlinearSolver solver(*m);
  std::mt19937_64 rng(85);
  const JointVector<double> q = validConfiguration(*m, rng);
  Targets t = tcpTargets(*m, q);
  t.pose[0].p.x() = std::nan("");
  const SolveResult& r = solver.solve(t.ptr.data(), q.data());
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(0, std::memcmp(r.q.data(), q.data(), sizeof(double) * m->num_joints));
  Targets skewed = tcpTargets(*m, q);
  skewed.pose[1].R(0, 0) += 0.1;  // not a rotation
  EXPECT_EQ(solver.solve(skewed.ptr.data(), q.data()).status, SolveStatus::kInvalidInput);
  const Targets good = tcpTargets(*m, q);
  JointVector<double> bad = q;
  bad[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(solver.solve(good.ptr.data(), bad.data()).status, SolveStatus::kInvalidInput);
  EXPECT_EQ(solver.solve(good.ptr.data(), q.data(), bad.data()).status, SolveStatus::kInvalidInput);
  EXPECT_EQ(solver.solve(good.ptr.data(), q.data()).status, SolveStatus::kSolved);  // and the solver still works
}

TEST(Nonlinear, UnreachableTargetsGiveFiniteJoints) {
  auto m = test::loadShipped("justin");
  NonlinearSolver solver(*m);
  std::mt19937_64 rng(86);
  for (int i = 0; i < 50; ++i) {
    const JointVector<double> q = validConfiguration(*m, rng);
    Targets t = tcpTargets(*m, q);
    t.pose[i % 2].p += 5.0 * Eigen::Vector3d(1.0, -0.5, 0.3).normalized();  // 5 m away
    const SolveResult& r = solver.solve(t.ptr.data(), test::nearbyGuess(*m, q, 0.05, rng).data());
    EXPECT_EQ(r.status, SolveStatus::kNoValidSolution);
    ASSERT_TRUE(r.report.finite);
    for (int j = 0; j < m->num_joints; ++j) ASSERT_TRUE(std::isfinite(r.q[j])) << i;
    ASSERT_GT(r.report.position_error, 1.0);
  }
}

}  // namespace
}  // namespace hrik
