// Where tracking starts: each arm's solution with the most room to its joint
// limits (hrik/srs/arm_acquisition.h), and the acquisitions that take it
// (SolveBudget::acquire: the single arm's, the whole body's).
#include <gtest/gtest.h>

#include <cmath>

#include "hrik/solve/arm_ik.h"
#include "hrik/solve/solver.h"
#include "hrik/solve/limit_room.h"
#include "hrik/srs/arm_acquisition.h"
#include "hrik/workloads/tracking_paths.h"
#include "test_support.h"

namespace hrik {
namespace {

ArmLimits limitsOf(const Model& m, const Arm& arm, const JointVector<double>& q) {
  ArmLimits l;
  for (int k = 0; k < kArmJoints; ++k) {
    const JointRange r = jointLimits(m, arm.joint[k], q.data());
    l.lower[k] = r.lower, l.upper[k] = r.upper;
  }
  return l;
}

ArmSolution<double> asSolution(const std::array<double, kArmJoints>& q) {
  ArmSolution<double> s;
  s.q = q;
  return s;
}

// A dense scan: every branch at 2^12 arm angles, the most room any of them has.
double denseRoom(const SrsGeometry& g, const Pose<double>& target, const ArmLimits& limits) {
  const ArmAngleTarget<double> at = prepareArmAngleTarget(g, Pose<double>::Identity(), target);
  double best = -1e300;
  std::array<ArmSolution<double>, kNumArmBranches> all;
  for (int j = 0; j < 4096; ++j) {
    solveArmAtAngleAllBranches(g, at, -kPi + 2.0 * kPi * j / 4096, all);
    for (ArmSolution<double>& s : all)
      if (fitArmToLimits(s, limits)) best = std::max(best, armLimitRoom(s, limits));
  }
  return best;
}

// The same coarse samples as roomiestArmSolution at `levels`, every branch,
// without its bound: the most room any of them has.
double coarseRoom(const SrsGeometry& g, const Pose<double>& target, const ArmLimits& limits, int levels) {
  const ArmAngleTarget<double> at = prepareArmAngleTarget(g, Pose<double>::Identity(), target);
  double best = -1e300;
  std::array<ArmSolution<double>, kNumArmBranches> all;
  for (int j = 0; j < (1 << levels); ++j) {
    solveArmAtAngleAllBranches(g, at, wrapAngle(-kPi + 2.0 * kPi * j / (1 << levels)), all);
    for (ArmSolution<double>& s : all)
      if (fitArmToLimits(s, limits)) best = std::max(best, armLimitRoom(s, limits));
  }
  return best;
}

TEST(ArmLimitRoom, IsTheLeastShareOfItsRangeAnyJointHasToItsNearerLimit) {
  ArmLimits l;
  for (int k = 0; k < kArmJoints; ++k) l.lower[k] = -1.0, l.upper[k] = 1.0;
  l.lower[6] = -INFINITY, l.upper[6] = INFINITY;  // does not count
  std::array<double, kArmJoints> q{};
  EXPECT_DOUBLE_EQ(armLimitRoom(asSolution(q), l), 0.5);
  q[2] = 0.8;  // 0.2 of a range of 2
  q[6] = 1e6;
  EXPECT_DOUBLE_EQ(armLimitRoom(asSolution(q), l), 0.1);
  q[4] = -1.5;  // beyond
  EXPECT_DOUBLE_EQ(armLimitRoom(asSolution(q), l), -0.25);
  q[1] = NAN;
  EXPECT_EQ(armLimitRoom(asSolution(q), l), -INFINITY);
  for (int k = 0; k < kArmJoints; ++k) l.lower[k] = -INFINITY, l.upper[k] = INFINITY;
  EXPECT_EQ(armLimitRoom(asSolution(q), l), INFINITY);
}

// Targets of random configurations within the limits: the roomiest solution
// reaches the target within the limits, with the room it reports, has at
// least the room of every coarse sample its bound let it skip (exactly), and
// as much as the configuration the target came from and as a dense scan
// finds (every fifth case), up to its sampling (measured: within 0.005 of
// both in every case but one in 2000).
TEST(RoomiestArmSolution, ReachesTheTargetWithTheMostRoomAnyOfItsSolutionsHas) {
  for (const char* name : {"lwr", "iiwa14"}) {
    const auto model = test::loadShipped(name);
    const Model& m = *model;
    const Arm& arm = m.arms[0];
    const SrsGeometry& g = arm.geometry;
    std::mt19937_64 rng(91);
    const int n = 1000;
    int as_own = 0, as_dense = 0, dense = 0;
    double worst_own = 0;
    for (int i = 0; i < n; ++i) {
      const JointVector<double> q = test::randomConfiguration(m, rng);
      const ArmLimits limits = limitsOf(m, arm, q);
      const std::array<double, kArmJoints> qa = test::armJoints(arm, q);
      const Pose<double> target = armForwardKinematics(g, qa.data());
      const ArmRoomiest r = roomiestArmSolution(g, Pose<double>::Identity(), target, limits, 8);
      ASSERT_TRUE(r.result.found) << name;
      ArmSolution<double> s = r.result.solution;
      ASSERT_TRUE(fitArmToLimits(s, limits)) << name;
      const Pose<double> reached = armForwardKinematics(g, s.q.data());
      ASSERT_LT((reached.p - target.p).norm(), 1e-9) << name;
      ASSERT_LT(rotationDistance(reached.R, target.R), 1e-9) << name;
      ASSERT_DOUBLE_EQ(r.room, armLimitRoom(s, limits)) << name;
      const ArmSolution<double> at_psi = solveArm(g, Pose<double>::Identity(), target, ArmAlgorithm::kArmAngle,
                                                  r.result.psi, r.result.branch);
      for (int k = 0; k < kArmJoints; ++k) ASSERT_NEAR(std::abs(wrapAngle(at_psi.q[k] - s.q[k])), 0.0, 1e-9) << name;
      ASSERT_GE(r.room, coarseRoom(g, target, limits, 8)) << name;
      const double own = armLimitRoom(asSolution(qa), limits);
      worst_own = std::max(worst_own, own - r.room);
      as_own += r.room >= own - 0.005;
      if (i % 5 != 0) continue;  // the dense scan is slow
      ++dense;
      as_dense += r.room >= denseRoom(g, target, limits) - 0.005;
    }
    std::printf("%s: the roomiest solution as roomy as the target's own configuration in %d of %d cases "
                "(at worst %.4f less), as a dense scan in %d of %d\n", name, as_own, n, worst_own, as_dense, dense);
    EXPECT_GE(as_own, 0.99 * n) << name;
    EXPECT_GE(as_dense, 0.99 * dense) << name;
  }
}

// A joint without limits does not count, and one whose range is a whole
// turn fits at any angle: the bound and the scan agree with armLimitRoom
// there too.
TEST(RoomiestArmSolution, CountsJointsWithoutLimitsAndWholeTurnRangesAsArmLimitRoomDoes) {
  const auto model = test::loadShipped("iiwa14");
  const Model& m = *model;
  const SrsGeometry& g = m.arms[0].geometry;
  std::mt19937_64 rng(95);
  for (int i = 0; i < 300; ++i) {
    const JointVector<double> q = test::randomConfiguration(m, rng);
    ArmLimits limits = limitsOf(m, m.arms[0], q);
    limits.lower[6] = -INFINITY, limits.upper[6] = INFINITY;  // joint 7: none
    limits.lower[i % 3] = 0.0, limits.upper[i % 3] = 2.0 * kPi;  // a shoulder joint: a whole turn
    const std::array<double, kArmJoints> qa = test::armJoints(m.arms[0], q);
    const Pose<double> target = armForwardKinematics(g, qa.data());
    const ArmRoomiest r = roomiestArmSolution(g, Pose<double>::Identity(), target, limits, 8);
    ASSERT_TRUE(r.result.found);
    ArmSolution<double> s = r.result.solution;
    ASSERT_TRUE(fitArmToLimits(s, limits));
    ASSERT_EQ(s.q, r.result.solution.q);  // already fitted
    ASSERT_DOUBLE_EQ(r.room, armLimitRoom(s, limits));
    ASSERT_GE(r.room, coarseRoom(g, target, limits, 8));
  }
}

TEST(RoomiestArmSolution, FindsNothingOutOfReachAndStopsAtAPassedDeadline) {
  const auto model = test::loadShipped("lwr");
  const Model& m = *model;
  const SrsGeometry& g = m.arms[0].geometry;
  const JointVector<double> q{};
  const ArmLimits limits = limitsOf(m, m.arms[0], q);
  Pose<double> far = Pose<double>::Identity();
  far.p = Vec3<double>(5.0, 0.0, 0.0);
  EXPECT_FALSE(roomiestArmSolution(g, Pose<double>::Identity(), far, limits, 8).result.found);

  struct Passed final : Deadline {
    bool passed() const override { return true; }
  } passed;
  std::mt19937_64 rng(92);
  const std::array<double, kArmJoints> qa = test::armJoints(m.arms[0], test::randomConfiguration(m, rng));
  const Pose<double> target = armForwardKinematics(g, qa.data());
  const ArmRoomiest full = roomiestArmSolution(g, Pose<double>::Identity(), target, limits, 8);
  const ArmRoomiest cut = roomiestArmSolution(g, Pose<double>::Identity(), target, limits, 8, &passed);
  EXPECT_EQ(full.result.samples, 256 + ArmRoomiest::kRefineSamples);
  EXPECT_FALSE(cut.result.found);
  EXPECT_EQ(cut.result.samples, 0);
  // A deadline that passes after some arm angles: the best of those, spread
  // over the whole circle.
  struct After final : Deadline {
    mutable int left = 0;
    bool passed() const override { return left-- <= 0; }
  } after;
  after.left = 64;
  const ArmRoomiest part = roomiestArmSolution(g, Pose<double>::Identity(), target, limits, 8, &after);
  EXPECT_EQ(part.result.samples, 64);
  EXPECT_TRUE(part.result.found);
  EXPECT_LE(part.room, full.room);
  EXPECT_GT(part.room, full.room - 0.05);
}

// An acquisition (SolveBudget::acquire) from any guess is valid and has at
// least the room the cold solve from the same guess has, more in most cases;
// with acquisition_levels 0, or a deadline passed before its scan, it is
// that cold solve, bit for bit; a tracking solve under the same budget is
// not changed by it.
TEST(ArmIkAcquisition, StartsWithAtLeastTheRoomTheColdSolveHas) {
  for (const char* name : {"lwr", "iiwa14"}) {
    const auto model = test::loadShipped(name);
    const Model& m = *model;
    const Arm& arm = m.arms[0];
    ArmIkOptions off;
    off.acquisition_levels = 0;
    ArmIkSolver cold(m, 0), acquiring(m, 0), acquiring_off(m, 0, off);
    SolveBudget acquire;
    acquire.acquire = true;
    acquiring.setBudget(acquire);
    acquiring_off.setBudget(acquire);
    struct Passed final : Deadline {
      bool passed() const override { return true; }
    } passed;
    SolveBudget passed_acquire = acquire;
    passed_acquire.deadline = &passed;
    ArmIkSolver passed_solver(m, 0), passed_off(m, 0, off);
    std::mt19937_64 rng(93);
    const int n = 1000;
    int roomier = 0;
    for (int i = 0; i < n; ++i) {
      const JointVector<double> q = test::randomConfiguration(m, rng);
      LinkFrames<double> f;
      forwardKinematics(m, q.data(), f.data());
      const Pose<double> target = f[arm.tcp_link];
      const JointVector<double> guess = test::randomConfiguration(m, rng);
      const ArmIkResult c = cold.solve(target, guess.data());
      const ArmIkResult a = acquiring.solve(target, guess.data());
      const ArmIkResult o = acquiring_off.solve(target, guess.data());
      ASSERT_EQ(o.q, c.q) << name;
      ASSERT_EQ(a.status, SolveStatus::kSolved) << name;
      ASSERT_TRUE(a.report.valid) << name;
      const ArmLimits limits = limitsOf(m, arm, q);
      const double room_cold = armLimitRoom(asSolution(test::armJoints(arm, c.q)), limits);
      const double room = armLimitRoom(asSolution(test::armJoints(arm, a.q)), limits);
      ASSERT_GE(room, room_cold) << name;
      roomier += room > room_cold + 0.01;
      // Tracking on from the acquisition to a target a little way off, the
      // same budget: as without it.
      JointVector<double> nudged = a.q;
      for (int k = 0; k < kArmJoints; ++k) nudged[arm.joint[k]] += 0.01 * (k % 2 ? 1 : -1);
      forwardKinematics(m, nudged.data(), f.data());
      const Pose<double> next = f[arm.tcp_link];
      const ArmIkResult t_cold = cold.solve(next, a.q.data(), a.q.data(), &target);
      const ArmIkResult t = acquiring.solve(next, a.q.data(), a.q.data(), &target);
      ASSERT_EQ(t.q, t_cold.q) << name;
      // A deadline passed before the acquisition's scan: the cold solve's own
      // answer, said to be cut short.
      passed_solver.setBudget(passed_acquire);
      passed_off.setBudget(passed_acquire);
      const ArmIkResult p = passed_solver.solve(target, guess.data());
      const ArmIkResult p_off = passed_off.solve(target, guess.data());
      ASSERT_EQ(p.q, p_off.q) << name;
      ASSERT_TRUE(p.cut_short) << name;
    }
    std::printf("%s: the acquisition roomier than the cold solve by more than 0.01 in %d of %d cases\n", name,
                roomier, n);
    EXPECT_GE(roomier, n / 2) << name;
  }
}

// The whole body (Justin, both arms), no other torso poses tried: an
// acquisition is the same cold solve with each arm moved, the torso where it
// found it, to a solution with at least the room that arm had (more in most
// cases), valid whenever the cold solve is; a tracking solve under the same
// budget is not changed by it.
TEST(WholeBodyAcquisition, KeepsTheTorsoAndGivesEachArmAtLeastItsRoom) {
  const auto model = test::loadShipped("justin");
  const Model& m = *model;
  SolverSettings off_settings, torso_kept;
  off_settings.whole_body.acquisition_levels = 0;
  torso_kept.whole_body.acquisition_torsos = 0;
  Solver acquiring(m, torso_kept), acquiring_off(m, off_settings);
  SolveBudget acquire;
  acquire.acquire = true;
  acquiring.setBudget(acquire);
  acquiring_off.setBudget(acquire);
  std::array<bool, kMaxJoints> in_arm{};
  for (int a = 0; a < m.num_arms; ++a)
    for (int k = 0; k < kArmJoints; ++k) in_arm[m.arms[a].joint[k]] = true;
  std::mt19937_64 rng(94);
  const int n = 300;
  int valid = 0, roomier = 0;
  for (int i = 0; i < n; ++i) {
    const std::array<Pose<double>, kMaxArms> poses = workloads::tcpPoses(m, test::randomConfiguration(m, rng));
    const Pose<double>* targets[kMaxArms] = {};
    for (int a = 0; a < m.num_arms; ++a) targets[a] = &poses[a];
    const JointVector<double> guess = test::randomConfiguration(m, rng);
    const SolveResult o = acquiring_off.solve(targets, guess.data());
    const SolveResult r = acquiring.solve(targets, guess.data());
    if (!isValid(o.status)) continue;
    ++valid;
    ASSERT_TRUE(isValid(r.status));
    ASSERT_TRUE(r.report.valid);
    for (int j = 0; j < m.num_joints; ++j) {
      if (!in_arm[j]) {
        ASSERT_EQ(r.q[j], o.q[j]) << m.joints[j].name.c_str();
      }
    }
    for (int a = 0; a < m.num_arms; ++a) {
      const ArmLimits limits = limitsOf(m, m.arms[a], o.q);
      const double before = armLimitRoom(asSolution(test::armJoints(m.arms[a], o.q)), limits);
      const double after = armLimitRoom(asSolution(test::armJoints(m.arms[a], r.q)), limits);
      ASSERT_GE(after, before);
      roomier += after > before + 0.01;
    }
    // Tracking on from the acquisition to targets a little way off, the same
    // budget: as without it.
    JointVector<double> nudged = r.q;
    for (int j = 0; j < m.num_joints; ++j) nudged[j] += 0.005 * (j % 2 ? 1 : -1);
    LinkFrames<double> f;
    forwardKinematics(m, nudged.data(), f.data());
    std::array<Pose<double>, kMaxArms> next_poses;
    const Pose<double>* next[kMaxArms] = {};
    for (int a = 0; a < m.num_arms; ++a) next_poses[a] = f[m.arms[a].tcp_link], next[a] = &next_poses[a];
    const JointVector<double> t_off = acquiring_off.solve(next, r.q.data(), r.q.data(), targets).q;
    ASSERT_EQ(acquiring.solve(next, r.q.data(), r.q.data(), targets).q, t_off);
  }
  std::printf("justin: %d of %d acquisitions valid; an arm roomier by more than 0.01 in %d of %d\n", valid, n,
              roomier, 2 * valid);
  EXPECT_GE(valid, n * 9 / 10);
  EXPECT_GE(roomier, valid);  // half of the arms
}

// Where the start at the cold solve's torso has little room (startRoom below
// a tenth: an elbow nearly straight, a joint next to its limit), other torso
// poses are tried: the start has at least that room, more in many cases,
// with the torso moved; it is valid whenever the cold solve is, and where
// the cold torso's start is roomy enough, or the deadline has passed before
// the search, it is that start.
TEST(WholeBodyAcquisition, TriesOtherTorsosWhereTheStartHasLittleRoom) {
  const auto model = test::loadShipped("justin");
  const Model& m = *model;
  SolverSettings torso_kept;
  torso_kept.whole_body.acquisition_torsos = 0;
  Solver acquiring(m), kept(m, torso_kept);
  SolveBudget acquire;
  acquire.acquire = true;
  acquiring.setBudget(acquire);
  kept.setBudget(acquire);
  struct Passed final : Deadline {
    bool passed() const override { return true; }
  } passed;
  SolveBudget passed_acquire = acquire;
  passed_acquire.deadline = &passed;
  Solver passed_acquiring(m), passed_kept(m, torso_kept);
  passed_acquiring.setBudget(passed_acquire);
  passed_kept.setBudget(passed_acquire);
  std::mt19937_64 rng(95);
  const int n = 300;
  int little = 0, moved = 0;
  for (int i = 0; i < n; ++i) {
    const std::array<Pose<double>, kMaxArms> poses = workloads::tcpPoses(m, test::randomConfiguration(m, rng));
    const Pose<double>* targets[kMaxArms] = {};
    for (int a = 0; a < m.num_arms; ++a) targets[a] = &poses[a];
    const JointVector<double> guess = test::randomConfiguration(m, rng);
    const SolveResult k = kept.solve(targets, guess.data());
    const SolveResult r = acquiring.solve(targets, guess.data());
    ASSERT_EQ(passed_acquiring.solve(targets, guess.data()).q, passed_kept.solve(targets, guess.data()).q);
    if (!isValid(k.status)) continue;
    ASSERT_TRUE(isValid(r.status));
    ASSERT_TRUE(r.report.valid);
    const double before = startRoom(m, k.q.data(), targets), after = startRoom(m, r.q.data(), targets);
    ASSERT_GE(after, before);
    if (before >= 0.1) {
      ASSERT_EQ(r.q, k.q);
      continue;
    }
    ++little;
    moved += after > before + 0.01;
  }
  std::printf("justin: %d of %d starts with little room; %d of them moved to a roomier torso\n", little, n, moved);
  EXPECT_GT(little, n / 10) << "the test needs starts with little room";
  EXPECT_GE(moved, little / 2);
}

}  // namespace
}  // namespace hrik
