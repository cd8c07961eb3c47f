// Real-time paths allocate nothing: forward kinematics, Jacobians, passive
// couplings, variable limits and every closed form, in double and in Jets.
// Counts every operator new in the process, and turns on Eigen's run-time
// malloc check (which needs assertions, hence the NDEBUG dance below).
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "hrik/solve/arm_ik.h"
#include "hrik/model/jacobian.h"
#include "hrik/solve/nonlinear_solver.h"
#include "hrik/solve/whole_body_problem.h"
#include "hrik/solve/whole_body_solver.h"
#include "hrik/model/kinematics.h"
#include "hrik/plan/arm_path_planner.h"
#include "hrik/plan/path_retiming.h"
#include "hrik/plan/whole_body_path_planner.h"
#include "hrik/workloads/tracking_paths.h"
#include "hrik/solve/solver.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/arm_continuation.h"
#include "hrik/workloads/hard_targets.h"
#include "counting_new.h"
#include "test_support.h"

namespace {
std::atomic<bool> g_counting{false};
}  // namespace
bool countAllocationHere() { return g_counting; }

namespace hrik {
namespace {

// Counts allocations (C++ and Eigen's) made while it lives.
class AllocationGuard {
 public:
  AllocationGuard() {
    g_counted_allocations = 0;
    g_counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~AllocationGuard() { stop(); }
  long stop() {
    g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
    return g_counted_allocations;
  }
};

int* volatile g_escape = nullptr;  // keeps the compiler from eliding new/delete

TEST(NoAllocation, TheCounterSeesAllocations) {
  AllocationGuard guard;
  g_escape = new int(3);
  const long n = guard.stop();
  delete g_escape;
  EXPECT_EQ(n, 1);
}

TEST(NoAllocation, KinematicsAndClosedFormsInSteadyState) {
  auto m = test::loadShipped("justin");
  std::mt19937_64 rng(51);
  std::vector<JointVector<double>> configs;
  for (int i = 0; i < 256; ++i) configs.push_back(test::randomConfiguration(*m, rng));
  LinkFrames<double> frames;
  LinkFrames<ceres::Jet<double, 5>> jet_frames;
  Jacobian J;
  std::array<ArmSolution<double>, kNumArmBranches> all;
  double sink = 0.0;

  AllocationGuard guard;
  for (int n = 0; n < 5000; ++n) {
    JointVector<double> q = configs[n % configs.size()];
    applyPassiveCouplings(*m, q.data());
    forwardKinematics(*m, q.data(), frames.data());
    sink += limitViolation(*m, q.data());
    for (int a = 0; a < m->num_arms; ++a) {
      const Arm& arm = m->arms[a];
      linkJacobian(*m, frames.data(), arm.tcp_link, Eigen::Vector3d::Zero(), J);
      const Pose<double>& base = frames[arm.base_link];
      const Pose<double>& tcp = frames[arm.tcp_link];
      double qa[kArmJoints];
      for (int k = 0; k < kArmJoints; ++k) qa[k] = q[arm.joint[k]];
      for (ArmAlgorithm alg : kAllArmAlgorithms) {
        const double v = redundancyValueOf(arm.geometry, alg, qa);
        sink += solveArm(arm.geometry, base, tcp, alg, v, branchOf(arm.geometry, alg, qa)).q[6];
        solveArmAllBranches(arm.geometry, base, tcp, alg, v, all);
        sink += feasibleSet(arm.geometry, prepareArmTarget(arm.geometry, base, tcp), 1, alg).count;
      }
      sink += chooseArmAlgorithm(arm.geometry, qa).score;
    }
    if (n % 10 == 0) {  // the Jet path the whole-body solver differentiates through
      JointVector<ceres::Jet<double, 5>> qj;
      for (int j = 0; j < m->num_joints; ++j) qj[j] = ceres::Jet<double, 5>(q[j], j % 5);
      applyPassiveCouplings(*m, qj.data());
      forwardKinematics(*m, qj.data(), jet_frames.data());
      const Arm& arm = m->arms[0];
      const auto s = solveArm(arm.geometry, jet_frames[arm.base_link], frames[arm.tcp_link].cast<ceres::Jet<double, 5>>(),
                              ArmAlgorithm::kArmAngle, ceres::Jet<double, 5>(0.3, 0), ArmBranch());
      sink += s.q[0].a;
    }
  }
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(NoAllocation, SingleArmSolverIncludingTheSearch) {
  auto m = test::loadShipped("lwr");
  ArmIkSolver solver(*m, 0);
  std::mt19937_64 rng(52);
  std::vector<JointVector<double>> guesses;
  std::vector<Pose<double>> targets;
  for (int i = 0; i < 256; ++i) {
    const JointVector<double> q = test::randomConfiguration(*m, rng);
    LinkFrames<double> f;
    forwardKinematics(*m, q.data(), f.data());
    targets.push_back(f[m->arms[0].tcp_link]);
    guesses.push_back(test::randomConfiguration(*m, rng));  // random guesses: the search runs too
  }
  int searched = 0;
  AllocationGuard guard;
  int tracked_far = 0;
  for (int n = 0; n < 3000; ++n) {
    searched += solver.solve(targets[n % 256], guesses[n % 256].data()).searched;
    // Tracking from an unrelated previous command: the local search runs too.
    const ArmIkResult& r = solver.solve(targets[n % 256], guesses[n % 256].data(), guesses[(n + 1) % 256].data());
    tracked_far += r.status == SolveStatus::kReconfiguration;
  }
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_GT(searched, 0);
  EXPECT_GT(tracked_far, 0);
}

// The single arm's way back inside a limit along the arm angle (the warm
// start's, while tracking a joint that rides its limit), on cases set up
// before the guard: one joint 0.05 mrad beyond a limit moved next to it.
TEST(NoAllocation, SingleArmBackInsideLimits) {
  auto m = test::loadShipped("lwr");
  const Arm& arm = m->arms[0];
  const SrsGeometry& g = arm.geometry;
  const Continuity continuity;
  std::mt19937_64 rng(53);
  struct Case {
    ArmLimits limits;
    ArmContinuation c;
    Pose<double> target;
    ArmBranch branch;
    double psi;
    ArmSolution<double> s;
  };
  std::vector<Case> cases;
  for (int n = 0; n < 500; ++n) {
    Case k;
    std::array<double, kArmJoints> q{};
    const JointVector<double> all = test::randomConfiguration(*m, rng);
    for (int i = 0; i < kArmJoints; ++i) {
      q[i] = all[arm.joint[i]];
      k.limits.lower[i] = m->joints[arm.joint[i]].lower;
      k.limits.upper[i] = m->joints[arm.joint[i]].upper;
      k.c.inv_step_bound[i] = 1.0 / stepBound(*m, arm.joint[i], continuity);
    }
    k.limits.upper[n % kArmJoints] = q[n % kArmJoints] - 5e-5;
    if (k.limits.upper[n % kArmJoints] <= k.limits.lower[n % kArmJoints]) continue;
    k.c.reference = q;
    k.target = armForwardKinematics(g, q.data());
    k.branch = branchOf(g, ArmAlgorithm::kArmAngle, q.data());
    k.psi = armAngleOf(g, q.data());
    k.s = solveArm(g, Pose<double>::Identity(), k.target, ArmAlgorithm::kArmAngle, k.psi, k.branch);
    cases.push_back(k);
  }
  int put_back = 0;
  AllocationGuard guard;
  for (Case& k : cases)
    put_back += armBackInsideLimits(g, Pose<double>::Identity(), k.target, k.limits, k.c, k.branch, k.psi, k.s);
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_GT(put_back, 0);
}

TEST(NoAllocation, WholeBodySolverOnJustin) {
  auto m = test::loadShipped("justin");
  WholeBodyOptions o;
  o.restarts = 50;  // the restart variant's searches too
  WholeBodySolver solver(*m, o);
  std::mt19937_64 rng(53);
  std::vector<JointVector<double>> configs;
  std::vector<std::array<Pose<double>, kMaxArms>> targets;
  for (int i = 0; i < 64; ++i) {
    const JointVector<double> q = test::randomConfiguration(*m, rng);
    LinkFrames<double> f;
    forwardKinematics(*m, q.data(), f.data());
    targets.push_back({f[m->arms[0].tcp_link], f[m->arms[1].tcp_link]});
    configs.push_back(q);
  }
  AllocationGuard guard;
  for (int n = 0; n < 2000; ++n) {
    const auto& t = targets[n % 64];
    const std::array<const Pose<double>*, kMaxArms> ptr{&t[0], &t[1]};
    JointVector<double> guess = configs[(n + 1) % 64];  // far guesses: the recovery rounds run too
    solver.solve(ptr.data(), guess.data(), configs[n % 64].data(), ptr.data());
  }
  EXPECT_EQ(guard.stop(), 0);
}

// The tracking solve's limit restoration (its KKT system at fixed size), from
// points next to valid ones that leave an arm joint beyond its limit.
TEST(NoAllocation, WholeBodyLimitRestoration) {
  auto m = test::loadShipped("justin");
  WholeBodyProblem p;
  ASSERT_TRUE(p.configure(*m, WholeBodyProblem::Setup(), Criteria()));
  std::mt19937_64 rng(59);
  std::vector<JointVector<double>> configs;
  std::vector<test::Targets> targets;
  for (int i = 0; i < 64; ++i) {
    JointVector<double> q = test::validConfiguration(*m, rng);
    const int j = m->arms[i % 2].joint[i % kArmJoints];
    q[j] = jointLimits(*m, j, q.data()).upper - 0.001;
    configs.push_back(q);
    targets.push_back(test::tcpTargets(*m, q));
  }
  std::array<double, kMaxBodyResiduals> r{};
  int restored = 0;
  AllocationGuard guard;
  for (int n = 0; n < 640; ++n) {
    const JointVector<double>& q = configs[n % 64];
    std::array<double, kMaxBodyParameters> x;
    p.prepare(targets[n % 64].ptr.data(), q.data(), q.data(), targets[(n + 1) % 64].ptr.data(), x.data());
    for (int i = 0; i < p.numVariables(); ++i) x[i] += 0.0005 * ((n * 7 + i * 3) % 11 - 5);
    p.residuals(x.data(), r.data());
    if (!p.best().reached || p.best().within) continue;  // only points beyond a limit run the KKT solve
    restored += p.restoreLimits(x.data(), 3);
  }
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_GT(restored, 20);
}

// Cold solves of the hard target kinds with both restart searches: the
// feasibility phase, the low-discrepancy torso poses, the branch rotation and
// the out-of-reach bound.
TEST(NoAllocation, WholeBodyRestartSearchesOnHardTargets) {
  auto m = test::loadShipped("justin");
  WholeBodyOptions regions;
  regions.restarts = 200;
  WholeBodyOptions uniform = regions;
  uniform.restart_search = RestartSearch::kUniform;
  WholeBodySolver by_regions(*m, regions), by_uniform(*m, uniform);
  std::vector<workloads::HardTarget> targets;
  std::vector<JointVector<double>> guesses;
  workloads::Random rng(57);
  for (workloads::HardKind kind : workloads::kHardKinds)
    for (int i = 0; i < 6; ++i) {
      targets.push_back(workloads::hardTarget(*m, kind, rng));
      guesses.push_back(test::randomConfiguration(*m, rng));
    }
  int restarts = 0, out_of_reach = 0;
  AllocationGuard guard;
  for (int n = 0; n < 2 * static_cast<int>(targets.size()); ++n) {
    WholeBodySolver& s = n % 2 ? by_uniform : by_regions;
    const SolveResult& r = s.solve(targets[n / 2].targets.ptr.data(), guesses[n / 2].data());
    restarts += r.restarts;
    out_of_reach += r.status == SolveStatus::kOutOfReach;
  }
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_GT(restarts, 0);
  EXPECT_EQ(out_of_reach, 2 * 6);
}

// The facade on both kinds of model: one-arm (ArmIkSolver with its search)
// and whole-body with restarts, tracking and acquiring; the steady clock it
// reads allocates nothing either.
void solveWithoutAllocating(const char* name, const SolverSettings& settings, int solves) {
  auto m = test::loadShipped(name);
  Solver solver(*m, settings);
  ASSERT_TRUE(solver.valid());
  std::mt19937_64 rng(54);
  std::vector<JointVector<double>> configs;
  std::vector<std::array<Pose<double>, kMaxArms>> targets;
  for (int i = 0; i < 64; ++i) {
    const JointVector<double> q = test::randomConfiguration(*m, rng);
    LinkFrames<double> f;
    forwardKinematics(*m, q.data(), f.data());
    std::array<Pose<double>, kMaxArms> t{};
    for (int a = 0; a < m->num_arms; ++a) t[a] = f[m->arms[a].tcp_link];
    targets.push_back(t);
    configs.push_back(q);
  }
  int restarts = 0, acquired = 0;
  SolveBudget acquire;
  acquire.acquire = true;
  AllocationGuard guard;
  for (int n = 0; n < solves; ++n) {
    const auto& t = targets[n % 64];
    std::array<const Pose<double>*, kMaxArms> ptr{};
    for (int a = 0; a < m->num_arms; ++a) ptr[a] = &t[a];
    if (n % 7 == 3) ptr[0] = nullptr;  // an inactive arm now and then
    const SolveResult& r = solver.solve(ptr.data(), configs[(n + 1) % 64].data(), configs[n % 64].data(), ptr.data());
    restarts += r.restarts;
    if (n % 5 == 1) {  // an acquisition now and then: each arm's roomiest solution too
      solver.setBudget(acquire);
      acquired += isValid(solver.solve(ptr.data(), configs[(n + 2) % 64].data()).status);
      solver.setBudget(SolveBudget());
    }
  }
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_GT(acquired, 0);
  if (settings.variant == SolverVariant::kSubchainsIterative && !solver.singleArm()) {
    EXPECT_GT(restarts, 0);
  }
}

// Planning a path known ahead: the planner's storage is made at
// construction, a plan (its refinement and smoothing too) allocates nothing.
TEST(NoAllocation, ArmPathPlanner) {
  auto m = test::loadShipped("lwr");
  workloads::PathOptions o;
  o.duration_s = 1.0;
  const workloads::JointPath path(*m, o);
  std::vector<Pose<double>> targets;
  for (int k = 1; k < path.numSamples(); ++k) targets.push_back(workloads::tcpPoses(*m, path.sample(k))[0]);
  const JointVector<double> start = path.sample(0);
  ArmPathPlanner planner(static_cast<int>(targets.size()));
  std::vector<ArmJoints> plan(targets.size());
  AllocationGuard guard;
  const ArmPathPlanResult r =
      planner.plan(*m, 0, Continuity(), start.data(), true, targets.data(), static_cast<int>(targets.size()), plan.data());
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_EQ(r.unreachable, 0);
  EXPECT_EQ(r.flagged, 0);
}

// The pace a plan is played at: storage made at construction.
TEST(NoAllocation, PathRetiming) {
  auto m = test::loadShipped("justin");
  workloads::PathOptions o;
  o.duration_s = 2.0;
  o.kind = workloads::PathKind::kFullRange;
  const workloads::JointPath path(*m, o);
  const int n = path.numSamples();
  std::vector<double> rows(static_cast<std::size_t>(n) * m->num_joints);
  for (int k = 0; k < n; ++k) {
    const JointVector<double> q = path.sample(k);
    std::copy(q.begin(), q.begin() + m->num_joints, rows.begin() + static_cast<std::size_t>(k) * m->num_joints);
  }
  JointVector<double> velocity{}, acceleration{};
  for (int j = 0; j < m->num_joints; ++j) velocity[j] = m->joints[j].velocity, acceleration[j] = 8.0;
  PathRetiming retiming(n);
  std::vector<double> schedule(retiming.scheduleCapacity(n));
  AllocationGuard guard;
  const int steps = retiming.retime(*m, Continuity(), rows.data(), n, 0.01, velocity.data(), acceleration.data(),
                                    schedule.data(), static_cast<int>(schedule.size()), 1);
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_GE(steps, n - 1);
}

// The whole body's plan: its stream, blends, smoothing, arm plans and
// retries all run on storage made at construction.
TEST(NoAllocation, WholeBodyPathPlanner) {
  auto m = test::loadShipped("justin");
  WholeBodyPathPlanner planner(*m, SolverSettings(), 100);
  // Two 1 s tame paths: one whose stream holds or flags a row (a blend),
  // one whose plan is placed again (a retry kept).
  int blends = 0, retries_kept = 0;
  for (const std::uint64_t seed : {51, 59}) {
    workloads::PathOptions o;
    o.duration_s = 1.0;
    o.seed = seed;
    const workloads::JointPath path(*m, o);
    std::vector<Pose<double>> targets;
    for (int k = 1; k < path.numSamples(); ++k) {
      const auto poses = workloads::tcpPoses(*m, path.sample(k));
      for (int a = 0; a < m->num_arms; ++a) targets.push_back(poses[a]);
    }
    const int n = path.numSamples() - 1;
    const JointVector<double> start = path.sample(0);
    std::vector<double> rows(static_cast<std::size_t>(n) * m->num_joints);
    AllocationGuard guard;
    const WholeBodyPathPlanResult r = planner.plan(start.data(), true, targets.data(), n, rows.data());
    EXPECT_EQ(guard.stop(), 0) << "seed " << seed;
    EXPECT_EQ(r.held, 0);
    blends += r.placement.blended;
    retries_kept += r.retries_kept;
  }
  EXPECT_GT(blends, 0);  // the paths do what the test is for
  EXPECT_GT(retries_kept, 0);
}

TEST(NoAllocation, SolverOnIiwa14) { solveWithoutAllocating("iiwa14", SolverSettings(), 3000); }

TEST(NoAllocation, SolverOnJustin) {
  SolverSettings s;
  s.variant = SolverVariant::kSubchainsIterative;
  s.whole_body.restarts = 30;
  solveWithoutAllocating("justin", s, 1000);
}

TEST(NoAllocation, NonlinearSolverOnJustin) {
  auto m = test::loadShipped("justin");
  NonlinearSolver solver(*m);
  std::mt19937_64 rng(54);
  std::vector<JointVector<double>> configs;
  std::vector<std::array<Pose<double>, kMaxArms>> targets;
  for (int i = 0; i < 64; ++i) {
    const JointVector<double> q = test::randomConfiguration(*m, rng);
    LinkFrames<double> f;
    forwardKinematics(*m, q.data(), f.data());
    targets.push_back({f[m->arms[0].tcp_link], f[m->arms[1].tcp_link]});
    configs.push_back(q);
  }
  int iterations = 0;
  AllocationGuard guard;
  for (int n = 0; n < 500; ++n) {
    const auto& t = targets[n % 64];
    const std::array<const Pose<double>*, kMaxArms> both{&t[0], &t[1]}, right_only{&t[0], nullptr};
    // Far guesses (long LM runs), and a held arm every third solve.
    iterations += solver.solve((n % 3 ? both : right_only).data(), configs[(n + 1) % 64].data(), configs[n % 64].data()).iterations;
  }
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_GT(iterations, 500);
}

}  // namespace
}  // namespace hrik
