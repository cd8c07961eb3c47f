// Cold whole-body solves of the hard target kinds (hrik/workloads/hard_targets.h)
// from random guesses: every answer checked here by forward kinematics and
// the limits, not by the solver's own report; targets beyond the reach
// bound reported as such before any iteration; the bound never excludes a
// reachable target; the feasibility phase and the branch rotation doing
// what the restarts rely on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>

#include "hrik/model/reach_bound.h"
#include "hrik/solve/solver.h"
#include "hrik/solve/whole_body_solver.h"
#include "hrik/workloads/hard_targets.h"
#include "test_support.h"

namespace hrik {
namespace {

using workloads::HardKind;

// Both TCPs at their targets by forward kinematics, every joint within its
// (variable) limits, the passive joint on its coupling.
::testing::AssertionResult reachesWithinLimits(const Model& m, const JointVector<double>& q, const workloads::TargetSet& t) {
  LinkFrames<double> f;
  forwardKinematics(m, q.data(), f.data());
  for (int a = 0; a < m.num_arms; ++a) {
    const Pose<double>& tcp = f[m.arms[a].tcp_link];
    const double dp = (tcp.p - t.pose[a].p).norm();
    const double dr = Eigen::AngleAxisd(tcp.R.transpose() * t.pose[a].R).angle();
    if (!(dp < 1e-6 && dr < 1e-6))
      return ::testing::AssertionFailure() << "arm " << a << " misses by " << dp << " m, " << dr << " rad";
  }
  JointVector<double> coupled = q;
  applyPassiveCouplings(m, coupled.data());
  for (int j = 0; j < m.num_joints; ++j) {
    const JointRange lim = jointLimits(m, j, q.data());
    if (!(q[j] >= lim.lower - 1e-12 && q[j] <= lim.upper + 1e-12))
      return ::testing::AssertionFailure() << "joint " << j << " = " << q[j] << " beyond [" << lim.lower << ", "
                                           << lim.upper << "]";
    if (std::abs(coupled[j] - q[j]) > 1e-12) return ::testing::AssertionFailure() << "joint " << j << " off its coupling";
  }
  return ::testing::AssertionSuccess();
}

TEST(HardTargets, GeneratedConfigurationsAreValidAndOfTheirKind) {
  auto m = test::loadShipped("justin");
  const int q3 = m->findJoint("torso_3"), q2 = m->findJoint("torso_2");
  for (HardKind kind : workloads::kHardKinds) {
    workloads::Random rng(7);
    for (int i = 0; i < 200; ++i) {
      const workloads::HardTarget t = workloads::hardTarget(*m, kind, rng);
      ASSERT_LE(limitViolation(*m, t.q.data()), 0.0) << toString(kind);
      EXPECT_EQ(t.reachable, kind != HardKind::kOutOfReach);
      for (int a = 0; a < m->num_arms; ++a) {
        const auto& jn = m->arms[a].joint;
        if (kind == HardKind::kStretchedElbows) {
          EXPECT_LE(std::abs(t.q[jn[3]]), 0.08);
        }
        if (kind == HardKind::kSingularWrists) {
          EXPECT_LE(std::abs(t.q[jn[5]]), 0.03);
        }
        if (kind == HardKind::kSingularShoulders) {
          EXPECT_LE(std::abs(t.q[jn[1]]), 0.03);
        }
      }
      if (kind == HardKind::kTorsoNearLimit) {
        const Joint& j = m->joints[q3];
        EXPECT_LE(std::min(t.q[q3] - j.lower, j.upper - t.q[q3]), 0.05 * (j.upper - j.lower) + 1e-12);
      }
      if (kind == HardKind::kVariableLimit) {
        const JointRange lim = jointLimits(*m, q2, t.q.data());
        EXPECT_LE(std::min(t.q[q2] - lim.lower, lim.upper - t.q[q2]), 0.01 + 1e-12);
      }
    }
  }
}

// The goal is 99.9 % per kind (docs/benchmarks.md measures it on 2,000 per
// kind); on this sample every answer must be valid.
TEST(HardTargets, EveryKindSolvedFromRandomGuesses) {
  auto m = test::loadShipped("justin");
  WholeBodySolver solver(*m, defaultWholeBodySettings());
  for (HardKind kind : workloads::kHardKinds) {
    if (kind == HardKind::kOutOfReach) continue;
    workloads::Random rng(4242);
    for (int i = 0; i < 40; ++i) {
      const workloads::HardTarget t = workloads::hardTarget(*m, kind, rng);
      const JointVector<double> guess = test::randomConfiguration(*m, rng);
      const SolveResult& r = solver.solve(t.targets.ptr.data(), guess.data());
      EXPECT_EQ(r.status, SolveStatus::kSolved) << toString(kind) << " target " << i;
      EXPECT_TRUE(reachesWithinLimits(*m, r.q, t.targets)) << toString(kind) << " target " << i;
      EXPECT_LT(r.restarts, r.restarts_allowed) << toString(kind) << " target " << i;
    }
  }
}

TEST(HardTargets, OutOfReachReportedBeforeAnyIteration) {
  auto m = test::loadShipped("justin");
  SolverSettings settings;
  settings.variant = SolverVariant::kSubchainsIterative;
  Solver facade(*m, settings);
  WholeBodySolver plain(*m);
  WholeBodyOptions older = defaultWholeBodySettings();
  older.restart_search = RestartSearch::kUniform;
  WholeBodySolver uniform(*m, older);
  workloads::Random rng(99);
  for (int i = 0; i < 100; ++i) {
    const workloads::HardTarget t = workloads::hardTarget(*m, HardKind::kOutOfReach, rng);
    const JointVector<double> guess = test::randomConfiguration(*m, rng);
    JointVector<double> held = guess;
    applyPassiveCouplings(*m, held.data());
    for (const SolveResult* r : {&facade.solve(t.targets.ptr.data(), guess.data()),
                                 &plain.solve(t.targets.ptr.data(), guess.data()),
                                 &uniform.solve(t.targets.ptr.data(), guess.data())}) {
      EXPECT_EQ(r->status, SolveStatus::kOutOfReach);
      EXPECT_EQ(r->iterations, 0);
      EXPECT_EQ(r->restarts, 0);
      EXPECT_FALSE(r->report.valid);
      EXPECT_EQ(0, std::memcmp(r->q.data(), held.data(), sizeof(double) * m->num_joints));
    }
  }
  // The real-time runtime holds its last command for it as for any miss.
}

// The bound is conservative: over random joint vectors (limits ignored, so
// every pose the chain can take) no shoulder leaves its ball and no wrist
// its reach, and no reachable target of any kind is reported out of reach.
TEST(HardTargets, ReachBoundNeverExcludesAReachablePose) {
  auto m = test::loadShipped("justin");
  std::array<ArmReachBound, kMaxArms> bound;
  for (int a = 0; a < m->num_arms; ++a) {
    bound[a] = armReachBound(*m, a);
    EXPECT_GT(bound[a].shoulder_radius, 0.0);
    EXPECT_LE(bound[a].reach.upper, m->arms[a].geometry.max_reach);
  }
  std::mt19937_64 rng(5);
  double closest = 1e300;  // how tight the bound is on the samples
  for (int i = 0; i < 20000; ++i) {
    JointVector<double> q{};
    for (int j = 0; j < m->num_joints; ++j) q[j] = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
    for (int a = 0; a < m->num_arms; ++a) {  // joint 4 within its limits: the bound uses them
      const Joint& e = m->joints[m->arms[a].joint[3]];
      q[m->arms[a].joint[3]] = std::uniform_real_distribution<double>(e.lower, e.upper)(rng);
    }
    LinkFrames<double> f;
    forwardKinematics(*m, q.data(), f.data());
    for (int a = 0; a < m->num_arms; ++a) {
      const Arm& arm = m->arms[a];
      const Eigen::Vector3d s = f[arm.base_link].p + f[arm.base_link].R * arm.geometry.shoulder;
      const Eigen::Vector3d w = wristCentreOf(arm, f[arm.tcp_link]);
      ASSERT_LE((s - bound[a].centre).norm(), bound[a].shoulder_radius + 1e-12);
      ASSERT_LE((w - bound[a].centre).norm(), bound[a].wristRadius() + 1e-12);
      ASSERT_LE((w - s).norm(), bound[a].reach.upper + 1e-12);
      ASSERT_GE((w - s).norm(), bound[a].reach.lower - 1e-12);
      closest = std::min(closest, bound[a].wristRadius() - (w - bound[a].centre).norm());
    }
  }
  EXPECT_LT(closest, 0.1);  // not vacuous: some poses come within 10 cm of it
  WholeBodySolver plain(*m);
  for (HardKind kind : workloads::kHardKinds) {
    if (kind == HardKind::kOutOfReach) continue;
    workloads::Random kind_rng(3);
    for (int i = 0; i < 300; ++i) {
      const workloads::HardTarget t = workloads::hardTarget(*m, kind, kind_rng);
      EXPECT_NE(plain.solve(t.targets.ptr.data(), t.q.data()).status, SolveStatus::kOutOfReach) << toString(kind);
    }
  }
}

// The feasibility phase carries torso poses into the set where both wrists
// are in reach with joint 4 and every torso and passive joint within its
// limits, where rejection seldom lands when both arms are nearly stretched.
TEST(HardTargets, FeasibilityPhaseFindsTorsoPosesTheReachTestAccepts) {
  auto m = test::loadShipped("justin");
  WholeBodyProblem p;
  ASSERT_TRUE(p.configure(*m, WholeBodyProblem::Setup(), Criteria()));
  workloads::Random rng(17);
  int drawn_ok = 0, moved_ok = 0, total = 0;
  for (int i = 0; i < 30; ++i) {
    const workloads::HardTarget t = workloads::hardTarget(*m, HardKind::kStretchedElbows, rng);
    const JointVector<double> guess = test::randomConfiguration(*m, rng);
    std::array<double, kMaxBodyParameters> x{};
    p.prepare(t.targets.ptr.data(), guess.data(), nullptr, nullptr, x.data());
    for (int k = 0; k < 30; ++k, ++total) {
      JointVector<double> torso = test::randomConfiguration(*m, rng);
      drawn_ok += p.torsoCanReach(torso);
      if (!p.feasibleTorso(torso, 10)) continue;
      ++moved_ok;
      EXPECT_TRUE(p.torsoCanReach(torso));
      applyPassiveCouplings(*m, torso.data());
      EXPECT_LE(limitViolation(*m, torso.data()), 0.0);  // the torso's and the passive joint's limits
    }
  }
  std::printf("stretched elbows: %d of %d random torso poses in reach, %d after the feasibility phase\n", drawn_ok,
              total, moved_ok);
  EXPECT_GT(moved_ok, 10 * drawn_ok);
  EXPECT_GT(moved_ok, total / 2);
}

// Restart k prefers the branches bits of k flip, so over the restarts each
// arm starts from every elbow and wrist branch its limits allow.
TEST(HardTargets, RestartsRotateThroughTheBranches) {
  auto m = test::loadShipped("justin");
  WholeBodyProblem p;
  ASSERT_TRUE(p.configure(*m, WholeBodyProblem::Setup(), Criteria()));
  workloads::Random rng(23);
  int complete = 0;
  const int n = 20;
  for (int i = 0; i < n; ++i) {
    const workloads::HardTarget t = workloads::hardTarget(*m, HardKind::kUniform, rng);
    std::array<double, kMaxBodyParameters> x{};
    p.prepare(t.targets.ptr.data(), t.q.data(), nullptr, nullptr, x.data());
    std::array<std::set<int>, kMaxArms> seen;
    for (int flips = 0; flips < 64; ++flips) {
      p.prepare(t.targets.ptr.data(), t.q.data(), nullptr, nullptr, x.data());
      if (!p.restartPoint(t.q, 5, flips, x.data())) continue;
      for (int a = 0; a < m->num_arms; ++a) {
        const ArmBranch b = p.solveData().branch[a];
        seen[a].insert((b.elbow > 0 ? 0 : 1) + (b.wrist > 0 ? 0 : 2));
      }
    }
    complete += seen[0].size() == 4 && seen[1].size() == 4;
  }
  // At a valid configuration's own torso most arms have every elbow and
  // wrist branch within their limits somewhere on the arm-angle circle.
  EXPECT_GT(complete, n / 2);
}

// The feasible-region search needs far fewer restarts than uniform draws
// with rejection where the reachable torso set is thin.
TEST(HardTargets, FeasibleRegionsSpendFewerRestartsOnStretchedArms) {
  auto m = test::loadShipped("justin");
  WholeBodyOptions regions = defaultWholeBodySettings(), uniform = regions;
  uniform.restart_search = RestartSearch::kUniform;
  WholeBodySolver by_regions(*m, regions), by_uniform(*m, uniform);
  workloads::Random rng(31);
  long spent_regions = 0, spent_uniform = 0;
  for (int i = 0; i < 60; ++i) {
    const workloads::HardTarget t = workloads::hardTarget(*m, HardKind::kStretchedElbows, rng);
    const JointVector<double> guess = test::randomConfiguration(*m, rng);
    spent_regions += by_regions.solve(t.targets.ptr.data(), guess.data()).restarts;
    spent_uniform += by_uniform.solve(t.targets.ptr.data(), guess.data()).restarts;
  }
  std::printf("stretched elbows: %ld restarts with feasible regions, %ld with uniform draws\n", spent_regions,
              spent_uniform);
  EXPECT_LT(2 * spent_regions, spent_uniform);
}

}  // namespace
}  // namespace hrik
