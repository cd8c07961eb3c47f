// Continuous tracking (Solver::solve with q_previous): what a robot sees of
// the sequence. A result is kSolved only if every active joint stayed within
// its step bound of the previous command; a valid result beyond it is
// kReconfiguration, never unflagged. Single singular crossings and a joint
// approaching its limit are tracked without any reconfiguration.
#include <gtest/gtest.h>

#include <cmath>

#include "hrik/solve/solver.h"
#include "hrik/workloads/tracking_paths.h"
#include "test_support.h"

namespace hrik {
namespace {

struct TrackingRun {
  int solves = 0, solved = 0, reconfigurations = 0, invalid = 0;
};

// Tracks the TCPs of q(t), t in [0, duration], from q(0), every 10 ms, and
// checks the step contract at every solve.
template <class Path>
TrackingRun track(const Model& m, Solver& solver, Path&& q_of, double duration) {
  const Continuity& c = solver.settings().continuity;
  JointVector<double> command = q_of(0.0);
  std::array<Pose<double>, kMaxArms> previous = workloads::tcpPoses(m, command);
  TrackingRun run;
  for (int k = 1; k * c.period <= duration + 1e-12; ++k) {
    const std::array<Pose<double>, kMaxArms> now = workloads::tcpPoses(m, q_of(k * c.period));
    std::array<const Pose<double>*, kMaxArms> t{}, p{};
    for (int a = 0; a < m.num_arms; ++a) t[a] = &now[a], p[a] = &previous[a];
    const SolveResult& r = solver.solve(t.data(), command.data(), command.data(), p.data());
    ++run.solves;
    const double step = largestStep(m, r.q.data(), command.data(), c);
    EXPECT_NEAR(r.step, step, 1e-12);
    if (r.status == SolveStatus::kSolved) {
      ++run.solved;
      EXPECT_LE(step, 1.0 + 1e-9) << "an unflagged jump at step " << k;
    } else if (r.status == SolveStatus::kReconfiguration) {
      ++run.reconfigurations;
      EXPECT_GT(step, 1.0) << "a reconfiguration within the bound at step " << k;
      EXPECT_TRUE(r.report.valid);
    } else {
      ++run.invalid;
    }
    if (isValid(r.status)) command = r.q, previous = now;
  }
  return run;
}

// A joint path that holds the configuration q0 and moves joint j linearly
// from `from` to `to` over `duration` seconds.
struct Sweep {
  const Model* m;
  JointVector<double> q0;
  int j;
  double from, to, duration;
  JointVector<double> operator()(double t) const {
    JointVector<double> q = q0;
    q[j] = from + (to - from) * std::min(1.0, t / duration);
    applyPassiveCouplings(*m, q.data());
    return q;
  }
};

// The arms' middle configuration with joints 2, 4, 6 bent off their
// singularities, so a sweep of one of them crosses exactly one.
JointVector<double> bentMiddle(const Model& m) {
  JointVector<double> q = workloads::midConfiguration(m);
  for (int a = 0; a < m.num_arms; ++a) {
    q[m.arms[a].joint[1]] = 0.5;
    q[m.arms[a].joint[3]] = 0.9;
    q[m.arms[a].joint[5]] = 0.6;
  }
  applyPassiveCouplings(m, q.data());
  return q;
}

class Tracking : public ::testing::TestWithParam<const char*> {};
// The single-arm solver's tracking criteria (c5 of the tilts) keep it off
// the crossings; the whole body has no tilt criterion yet and may still
// flag one (docs/tracking.md), so only the arm models are held to zero here.
class ArmTracking : public ::testing::TestWithParam<const char*> {};

TEST_P(ArmTracking, SingleSingularCrossingsAndALimitApproachNeedNoReconfiguration) {
  auto m = test::loadShipped(GetParam());
  Solver solver(*m);
  ASSERT_TRUE(solver.valid());
  const Arm& arm = m->arms[0];
  const JointVector<double> q0 = bentMiddle(*m);
  struct Case {
    const char* what;
    int joint;
    double from, to;
  };
  const double j1_upper = m->joints[arm.joint[0]].upper;
  const Case cases[] = {
      {"shoulder: joint 2 through 0", arm.joint[1], 0.4, -0.4},
      {"wrist: joint 6 through 0", arm.joint[5], 0.5, -0.5},
      {"joint 1 to 0.01 rad of its limit", arm.joint[0], 0.0, j1_upper - 0.01},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    // 0.3 rad/s: well inside every velocity limit.
    const Sweep sweep{m.get(), q0, c.joint, c.from, c.to, std::abs(c.to - c.from) / 0.3};
    const TrackingRun run = track(*m, solver, sweep, sweep.duration + 0.5);
    EXPECT_EQ(run.invalid, 0);
    EXPECT_EQ(run.reconfigurations, 0);
    EXPECT_EQ(run.solved, run.solves);
  }
}

TEST_P(Tracking, EveryStepOfRandomPathsIsWithinTheBoundOrFlagged) {
  auto m = test::loadShipped(GetParam());
  Solver solver(*m);
  for (workloads::PathKind kind : workloads::kPathKinds) {
    SCOPED_TRACE(workloads::toString(kind));
    workloads::PathOptions o;
    o.kind = kind;
    o.duration_s = 8.0;
    o.seed = 5;
    const workloads::JointPath path(*m, o);
    const TrackingRun run = track(*m, solver, [&](double t) { return path.at(t); }, o.duration_s);
    EXPECT_EQ(run.solves, 800);
    // Most steps continue: a reconfiguration is the exception it is flagged as.
    EXPECT_GT(run.solved, run.solves / 2);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, ArmTracking, ::testing::Values("lwr", "iiwa14"),
                         [](const auto& info) { return std::string(info.param); });
INSTANTIATE_TEST_SUITE_P(Models, Tracking, ::testing::Values("lwr", "iiwa14", "justin"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace hrik
