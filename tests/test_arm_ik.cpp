// Single-arm inverse kinematics: valid from any initial guess, close to a
// nearby initial guess, deterministic, and clear about bad or unreachable
// targets.
#include <gtest/gtest.h>

#include <type_traits>

#include "hrik/solve/arm_ik.h"
#include "test_support.h"

namespace hrik {
namespace {

// A joint vector strictly within the limits (the arm's), and its TCP.
struct Sample {
  JointVector<double> q;
  Pose<double> tcp;
};
Sample reachableSample(const Model& m, const Arm& arm, std::mt19937_64& rng) {
  Sample s;
  s.q = test::randomConfiguration(m, rng);
  LinkFrames<double> f;
  forwardKinematics(m, s.q.data(), f.data());
  s.tcp = f[arm.tcp_link];
  return s;
}

class ArmIk : public ::testing::TestWithParam<const char*> {};

TEST_P(ArmIk, ValidFromAnyInitialGuess) {
  auto m = test::loadShipped(GetParam());
  ArmIkSolver solver(*m, 0);
  std::mt19937_64 rng(61);
  int solved = 0, searched = 0;
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    const Sample s = reachableSample(*m, m->arms[0], rng);
    const JointVector<double> guess = test::randomConfiguration(*m, rng);
    const ArmIkResult& r = solver.solve(s.tcp, guess.data());
    ASSERT_NE(r.status, SolveStatus::kInvalidInput);
    ASSERT_NE(r.status, SolveStatus::kOutOfReach);
    ASSERT_TRUE(r.report.finite);
    // Whatever the status, the TCP is exact: only limits can fail.
    ASSERT_LT(r.report.position_error, 1e-9);
    ASSERT_LT(r.report.rotation_error, 1e-9);
    solved += r.status == SolveStatus::kSolved;
    searched += r.searched;
  }
  std::printf("%s: %d of %d solved from random guesses (%d needed the search)\n", GetParam(), solved, n, searched);
  EXPECT_GE(solved, n - 1);  // every target comes from a joint vector within the limits
}

// With only the motion criterion (c3), the solution from a nearby guess is
// the target's own configuration: the closest point of the self-motion.
TEST_P(ArmIk, MotionCriterionAloneReturnsTheNearestConfiguration) {
  auto m = test::loadShipped(GetParam());
  ArmIkOptions o;
  o.max_iterations = 20;
  Criteria c;
  c.weight_limits = 0.0;
  c.weight_singular = 0.0;
  ArmIkSolver solver(*m, 0, o, c);
  std::mt19937_64 rng(62);
  int exact = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const Sample s = reachableSample(*m, m->arms[0], rng);
    const JointVector<double> guess = test::nearbyGuess(*m, s.q, 0.01, rng);
    const ArmIkResult& r = solver.solve(s.tcp, guess.data());
    ASSERT_EQ(r.status, SolveStatus::kSolved);
    ASSERT_FALSE(r.searched);
    double worst = 0;
    for (int j = 0; j < m->num_joints; ++j) worst = std::max(worst, std::abs(wrapAngle(r.q[j] - s.q[j])));
    exact += worst < 0.05;  // the guess is 0.01 off; the self-motion's nearest point lies within a few of that
  }
  EXPECT_GE(exact, n * 99 / 100);
}

// With the default criteria a nearby guess keeps its branch: the arm only
// moves along its self-motion (to clear limits and singularities).
TEST_P(ArmIk, NearbyGuessKeepsItsBranch) {
  auto m = test::loadShipped(GetParam());
  ArmIkSolver solver(*m, 0);
  std::mt19937_64 rng(64);
  int kept = 0, warm = 0;
  for (int i = 0; i < 1000; ++i) {
    const Sample s = reachableSample(*m, m->arms[0], rng);
    const JointVector<double> guess = test::nearbyGuess(*m, s.q, 0.01, rng);
    const ArmIkResult& r = solver.solve(s.tcp, guess.data());
    ASSERT_EQ(r.status, SolveStatus::kSolved);
    if (r.searched) continue;
    ++warm;
    const auto qa = test::armJoints(m->arms[0], guess);
    kept += r.branch == branchOf(m->arms[0].geometry, ArmAlgorithm::kArmAngle, qa.data());
  }
  EXPECT_EQ(kept, warm);
  EXPECT_GE(warm, 950);
}

TEST_P(ArmIk, DeterministicBitForBit) {
  auto m = test::loadShipped(GetParam());
  ArmIkSolver a(*m, 0), b(*m, 0);
  std::mt19937_64 rng(63);
  for (int i = 0; i < 200; ++i) {
    const Sample s = reachableSample(*m, m->arms[0], rng);
    const JointVector<double> guess = test::randomConfiguration(*m, rng);
    const JointVector<double> qa = a.solve(s.tcp, guess.data()).q;
    b.solve(reachableSample(*m, m->arms[0], rng).tcp, guess.data());  // different history
    const JointVector<double> qb = b.solve(s.tcp, guess.data()).q;
    ASSERT_EQ(0, std::memcmp(qa.data(), qb.data(), sizeof(double) * m->num_joints));
  }
}

TEST_P(ArmIk, BadAndUnreachableTargetsAreReported) {
  auto m = test::loadShipped(GetParam());
  ArmIkSolver solver(*m, 0);
  const JointVector<double> q0{};
  Pose<double> far;
  far.p = Eigen::Vector3d(5.0, 0.0, 0.0);
  EXPECT_EQ(solver.solve(far, q0.data()).status, SolveStatus::kOutOfReach);
  Pose<double> nan_target;
  nan_target.p.x() = std::nan("");
  EXPECT_EQ(solver.solve(nan_target, q0.data()).status, SolveStatus::kInvalidInput);
  Pose<double> skewed;
  skewed.R(0, 1) = 0.1;  // not orthonormal
  EXPECT_EQ(solver.solve(skewed, q0.data()).status, SolveStatus::kInvalidInput);
  JointVector<double> bad_guess{};
  bad_guess[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(solver.solve(Pose<double>(), bad_guess.data()).status, SolveStatus::kInvalidInput);
  // The joints handed back are the initial ones, finite, and the errors
  // reported are theirs (as the whole body's are): not zero, the TCP's
  // distance from the target.
  const ArmIkResult& r = solver.solve(far, q0.data());
  for (int j = 0; j < m->num_joints; ++j) EXPECT_EQ(r.q[j], 0.0);
  LinkFrames<double> f;
  forwardKinematics(*m, r.q.data(), f.data());
  EXPECT_NEAR(r.report.position_error, (f[m->arms[0].tcp_link].p - far.p).norm(), 1e-12);
  EXPECT_FALSE(r.report.valid);
}

INSTANTIATE_TEST_SUITE_P(SingleArms, ArmIk, ::testing::Values("lwr", "iiwa14"));

}  // namespace
}  // namespace hrik

namespace hrik {
namespace {

static_assert(!std::is_copy_constructible_v<ArmIkSolver>, "the LM functions point into the solver");

// Justin's right arm with the torso held: a stale passive joint in the guess
// is recoupled first, so the arm base is the one the final check sees.
TEST(ArmIkOnJustin, StalePassiveJointInTheGuessIsRecoupled) {
  auto m = test::loadShipped("justin");
  const int right = m->findArm("right");
  ArmIkSolver solver(*m, right);
  std::mt19937_64 rng(65);
  int solved = 0;
  for (int i = 0; i < 200; ++i) {
    JointVector<double> q = test::randomConfiguration(*m, rng);
    LinkFrames<double> f;
    forwardKinematics(*m, q.data(), f.data());
    const Pose<double> target = f[m->arms[right].tcp_link];
    JointVector<double> guess = q;
    guess[m->findJoint("torso_4")] += 0.7;  // not what the coupling says
    for (int k = 0; k < kArmJoints; ++k) guess[m->arms[right].joint[k]] = 0.1;
    const ArmIkResult& r = solver.solve(target, guess.data());
    ASSERT_LT(r.report.position_error, 1e-9) << toString(r.status);
    solved += r.status == SolveStatus::kSolved || r.report.limit_violation > 0.0;  // torso limits are the guess's own
  }
  EXPECT_EQ(solved, 200);
}

TEST(ArmIkOnJustin, AnArmIndexTheModelDoesNotHaveIsInvalidInput) {
  auto m = test::loadShipped("justin");
  ArmIkSolver solver(*m, 7);
  const JointVector<double> q{};
  EXPECT_EQ(solver.solve(Pose<double>(), q.data()).status, SolveStatus::kInvalidInput);
}

}  // namespace
}  // namespace hrik
