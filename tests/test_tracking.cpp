// Continuous tracking (Solver::solve with q_previous): what a robot sees of
// the sequence. A result is kSolved only if every active joint stayed within
// its step bound of the previous command; a valid result beyond it is
// kReconfiguration, never unflagged. Single singular crossings and a joint
// approaching its limit are tracked without any reconfiguration.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <random>

#include "hrik/solve/solver.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/closed_form.h"
#include "hrik/workloads/tracking_paths.h"
#include "test_support.h"
#include "tracking_metrics.h"

namespace hrik {
namespace {

struct TrackingRun {
  int solves = 0, solved = 0, reconfigurations = 0, invalid = 0;
  std::array<int, kMaxArms> elbow_flips{};  // changes of each arm's elbow sign from one command to the next
  std::array<double, kMaxArms> least_elbow_bend{};  // over the commands, |joint 4 - its straight angle|
  JointVector<double> least_limit_gap{};             // over the commands, each joint's to its nearer limit
  JointVector<double> last_command{};
};

int elbowSign(const Model& m, int a, const JointVector<double>& q) {
  double qa[kArmJoints];
  for (int k = 0; k < kArmJoints; ++k) qa[k] = q[m.arms[a].joint[k]];
  return branchOf(m.arms[a].geometry, ArmAlgorithm::kArmAngle, qa).elbow;
}

// Tracks the TCPs of q(t), t in [0, duration], from q(0), every 10 ms, and
// checks the step contract at every solve.
template <class Path>
TrackingRun track(const Model& m, Solver& solver, Path&& q_of, double duration) {
  const Continuity& c = solver.settings().continuity;
  JointVector<double> command = q_of(0.0);
  std::array<Pose<double>, kMaxArms> previous = workloads::tcpPoses(m, command);
  TrackingRun run;
  run.least_elbow_bend.fill(kPi);
  run.least_limit_gap.fill(std::numeric_limits<double>::infinity());
  JointVector<double> last_step{};
  for (int k = 1; k * c.period <= duration + 1e-12; ++k) {
    const std::array<Pose<double>, kMaxArms> now = workloads::tcpPoses(m, q_of(k * c.period));
    std::array<const Pose<double>*, kMaxArms> t{}, p{};
    for (int a = 0; a < m.num_arms; ++a) t[a] = &now[a], p[a] = &previous[a];
    // The solve starts from the last step continued (as the daemon's IK task does).
    JointVector<double> predicted{};
    continueMotion(m, command.data(), last_step.data(), t.data(), predicted.data());
    const SolveResult& r = solver.solve(t.data(), predicted.data(), command.data(), p.data());
    ++run.solves;
    const double step = largestStep(m, r.q.data(), command.data(), c);
    EXPECT_NEAR(r.step, step, 1e-12);
    if (r.status == SolveStatus::kSolved) {
      ++run.solved;
      EXPECT_TRUE(withinStepBound(step)) << step << "an unflagged jump at step " << k;
    } else if (r.status == SolveStatus::kReconfiguration) {
      ++run.reconfigurations;
      EXPECT_FALSE(withinStepBound(step)) << step << "a reconfiguration within the bound at step " << k;
      EXPECT_TRUE(r.report.valid);
    } else {
      ++run.invalid;
    }
    if (!isValid(r.status)) continue;
    for (int a = 0; a < m.num_arms; ++a) {
      run.elbow_flips[a] += elbowSign(m, a, r.q) != elbowSign(m, a, command);
      const Arm& arm = m.arms[a];
      run.least_elbow_bend[a] =
          std::min(run.least_elbow_bend[a], std::abs(wrapAngle(r.q[arm.joint[3]] - arm.geometry.reach_phase)));
    }
    for (int j = 0; j < m.num_joints; ++j) {
      const JointRange lim = jointLimits(m, j, r.q.data());
      run.least_limit_gap[j] = std::min(run.least_limit_gap[j], std::min(r.q[j] - lim.lower, lim.upper - r.q[j]));
    }
    for (int j = 0; j < m.num_joints; ++j) last_step[j] = r.status == SolveStatus::kSolved ? r.q[j] - command[j] : 0.0;
    command = r.q, previous = now;
  }
  run.last_command = command;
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

// armAngleNearestElbow: for a moved target, the arm angle whose elbow is the
// point of the new elbow circle nearest the old elbow (checked against a
// scan), and q's own arm angle when the target has not moved.
Pose<double> movedSlightly(const Pose<double>& tcp, std::mt19937_64& rng) {  // by about 2 mm and 1 mrad
  std::normal_distribution<double> noise(0.0, 1.0);
  Pose<double> moved = tcp;
  moved.p += 1e-3 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const Eigen::Vector3d axis = Eigen::Vector3d(noise(rng), noise(rng), noise(rng)).normalized();
  moved.R = Eigen::AngleAxisd(1e-3 * std::abs(noise(rng)), axis) * moved.R;
  return moved;
}

double armReferenceMeasure(const SrsGeometry& g, const std::array<double, kArmJoints>& q) {
  double c[kArmJoints], s[kArmJoints];
  for (int k = 0; k < kArmJoints; ++k) c[k] = std::cos(q[k]), s[k] = std::sin(q[k]);
  return armAngleSingularityMeasure(g, c, s, branchOf(g, ArmAlgorithm::kArmAngle, q.data()), ArmSingularity::kReference);
}

// The largest joint motion from q to the closed form at psi for `target`, on q's branch.
double jointStepTo(const SrsGeometry& g, const std::array<double, kArmJoints>& q, const Pose<double>& target,
                   double psi) {
  const ArmSolution<double> s =
      solveArm(g, Pose<double>(), target, ArmAlgorithm::kArmAngle, psi, branchOf(g, ArmAlgorithm::kArmAngle, q.data()));
  double worst = 0.0;
  for (int k = 0; k < kArmJoints; ++k) worst = std::max(worst, std::abs(wrapAngle(s.q[k] - q[k])));
  return worst;
}

TEST(ArmAngleNearestElbow, IsTheNearestElbowOnTheNewCircle) {
  for (const char* name : {"lwr", "iiwa14"}) {
    SCOPED_TRACE(name);
    auto m = test::loadShipped(name);
    const Arm& arm = m->arms[0];
    const SrsGeometry& g = arm.geometry;
    std::mt19937_64 rng(31);
    for (int n = 0; n < 1000; ++n) {
      const std::array<double, kArmJoints> q = test::armJoints(arm, test::randomConfiguration(*m, rng));
      const Pose<double> tcp = armForwardKinematics(g, q.data());
      const ArmBranch branch = branchOf(g, ArmAlgorithm::kArmAngle, q.data());
      ASSERT_NEAR(wrapAngle(armAngleNearestElbow(g, Pose<double>(), tcp, q.data()) - armAngleOf(g, q.data())), 0.0,
                  1e-9);
      const Pose<double> moved = movedSlightly(tcp, rng);
      const double psi = armAngleNearestElbow(g, Pose<double>(), moved, q.data());
      if (!reachesTarget(solveArm(g, Pose<double>(), moved, ArmAlgorithm::kArmAngle, psi, branch).status)) continue;
      const Eigen::Vector3d elbow = armPosture(g, q.data()).shoulder_rotation * g.e;
      auto elbowDistance = [&](double at) {
        const ArmSolution<double> s = solveArm(g, Pose<double>(), moved, ArmAlgorithm::kArmAngle, at, branch);
        return (armPosture(g, s.q.data()).shoulder_rotation * g.e - elbow).norm();
      };
      const double distance = elbowDistance(psi);
      for (int i = 0; i < 720; ++i) ASSERT_LE(distance, elbowDistance(-kPi + i * (kPi / 360)) + 1e-12) << n;
    }
  }
}

// Near the arm angle's reference singularity (the wrist centre close to
// joint 1's line, the elbow bent) a small target motion turns the reference
// plane by much: the same arm angle swings the arm, the nearest elbow holds it.
TEST(ArmAngleNearestElbow, HoldsTheArmWhereTheReferencePlaneTurns) {
  for (const char* name : {"lwr", "iiwa14"}) {
    SCOPED_TRACE(name);
    auto m = test::loadShipped(name);
    const Arm& arm = m->arms[0];
    const SrsGeometry& g = arm.geometry;
    std::mt19937_64 rng(32);
    std::uniform_real_distribution<double> bend(0.6, 1.5), small(-0.05, 0.05);
    int samples = 0, same_swings = 0, held_more = 0;
    double max_held = 0.0;
    for (int n = 0; n < 300; ++n) {
      std::array<double, kArmJoints> q = test::armJoints(arm, test::randomConfiguration(*m, rng));
      q[2] = small(rng);
      q[3] = bend(rng);
      // Joint 2 where the wrist centre comes closest to joint 1's line.
      double best = HUGE_VAL, best_q2 = 0.0;
      for (double q2 = -1.5; q2 <= 0.0; q2 += 0.001) {
        q[1] = q2;
        const double d = armReferenceMeasure(g, q);
        if (d < best) best = d, best_q2 = q2;
      }
      q[1] = best_q2;
      if (best > 0.02) continue;
      ++samples;
      const Pose<double> moved = movedSlightly(armForwardKinematics(g, q.data()), rng);
      const double held = jointStepTo(g, q, moved, armAngleNearestElbow(g, Pose<double>(), moved, q.data()));
      const double same = jointStepTo(g, q, moved, armAngleOf(g, q.data()));
      max_held = std::max(max_held, held);
      held_more += held > 0.05;
      same_swings += same > 0.05;
    }
    EXPECT_GT(samples, 100);
    // (The few left move a wrist joint: some samples also sit near a wrist singularity.)
    EXPECT_GT(same_swings, samples / 2) << "the case is not near the reference singularity";
    EXPECT_LE(held_more, samples / 20) << "of " << samples << ", largest " << max_held;
  }
}

class Tracking : public ::testing::TestWithParam<const char*> {};
// The single-arm solver's tracking criteria (c5 of the tilts) keep it off
// the crossings; the whole body's tilts move its torso too, and it may still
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
  // Joint 4 at 0.9: with joint 2 near -0.45 the wrist centre lies on joint
  // 1's axis, where the arm angle's reference plane turns over.
  const Case cases[] = {
      {"shoulder: joint 2 through 0", arm.joint[1], 0.4, -0.4},
      {"wrist: joint 6 through 0", arm.joint[5], 0.5, -0.5},
      {"joint 1 to 0.01 rad of its limit", arm.joint[0], 0.0, j1_upper - 0.01},
      {"wrist centre across joint 1's axis", arm.joint[1], -0.7, -0.2},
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

// The elbow through straight (joint 4 through 0, other joints bent off
// their singularities): the arm crosses with the path, once. Near straight
// the elbow's angle about the shoulder-wrist line swings with any target
// motion; an arm angle seeded from it flipped the elbow back and forth and
// left on the branch the path had left.
TEST_P(ArmTracking, TheElbowCrossesStraightWithThePathOnce) {
  auto m = test::loadShipped(GetParam());
  Solver solver(*m);
  ASSERT_TRUE(solver.valid());
  const Arm& arm = m->arms[0];
  const int j = arm.joint[3];
  JointVector<double> q0 = bentMiddle(*m);
  q0[arm.joint[2]] = 0.4, q0[arm.joint[4]] = -0.3;  // out of the plane of joints 2, 4, 6
  for (double to : {-0.3, 0.3}) {
    SCOPED_TRACE(to);
    const Sweep sweep{m.get(), q0, j, -to, to, 2.0 * std::abs(to) / 0.1};
    const TrackingRun run = track(*m, solver, sweep, sweep.duration + 0.5);
    EXPECT_EQ(run.invalid, 0);
    EXPECT_EQ(run.reconfigurations, 0);
    EXPECT_EQ(run.elbow_flips[0], 1);
    EXPECT_NEAR(run.last_command[j], to, 1e-6);
  }
}

// One joint of an arm swept from `from` to `to`.
struct ArmSweep {
  int joint;
  double from, to;
};

// The whole body, each of Justin's arms in turn from bentMiddle: the joint
// sweep_of(model, arm, q0) names swept at 0.3 rad/s while the other arm and
// the torso's path hold, then held for 0.5 s. Every solve must be valid and
// none a reconfiguration; check(arm index, sweep, run) checks the rest.
template <class SweepOf, class Check>
void sweepEachArmOfJustin(SweepOf&& sweep_of, Check&& check) {
  auto m = test::loadShipped("justin");
  Solver solver(*m);
  ASSERT_TRUE(solver.valid());
  const JointVector<double> q0 = bentMiddle(*m);
  for (int a = 0; a < m->num_arms; ++a) {
    SCOPED_TRACE(a);
    const ArmSweep s = sweep_of(*m, m->arms[a], q0);
    const Sweep sweep{m.get(), q0, s.joint, s.from, s.to, std::abs(s.to - s.from) / 0.3};
    const TrackingRun run = track(*m, solver, sweep, sweep.duration + 0.5);
    EXPECT_EQ(run.invalid, 0);
    EXPECT_EQ(run.reconfigurations, 0);
    check(a, s, run);
  }
}

// Its wrist centre swept across joint 1's axis (joint 4 at 0.9, joint 2
// through about -0.45). The arm angle's reference plane turns over there: a
// warm start at the same arm angle would swing joints 1 and 7.
TEST(WholeBodyTracking, WristCentreAcrossJoint1AxisNeedsNoReconfiguration) {
  sweepEachArmOfJustin(
      [](const Model& m, const Arm& arm, const JointVector<double>&) {
        const int j = arm.joint[1];
        return ArmSweep{j, std::max(-0.7, m.joints[j].lower + 0.05), std::min(-0.2, m.joints[j].upper - 0.05)};
      },
      [](int, const ArmSweep& s, const TrackingRun& run) {
        EXPECT_LT(s.from, s.to);
        EXPECT_EQ(run.solved, run.solves);
      });
}

// SolveResult::searched_locally, in the whole body and the single arm: a
// target 0.3 rad of joint motion away from the last command cannot be
// reached within the step bound, so the warm start leaves it and the local
// search runs; the same target solved again from that result (it has not
// moved) is continued by the warm start alone, and the flag is clear again.
TEST(SearchedLocally, IsReportedWhereTheLocalSearchRan) {
  for (const char* name : {"justin", "lwr"}) {
    SCOPED_TRACE(name);
    auto m = test::loadShipped(name);
    Solver solver(*m);
    ASSERT_TRUE(solver.valid());
    const JointVector<double> q0 = bentMiddle(*m);
    JointVector<double> far = q0;
    for (int a = 0; a < m->num_arms; ++a)
      for (const int k : {0, 2, 4}) far[m->arms[a].joint[k]] += 0.3;
    applyPassiveCouplings(*m, far.data());
    const std::array<Pose<double>, kMaxArms> before = workloads::tcpPoses(*m, q0), after = workloads::tcpPoses(*m, far);
    std::array<const Pose<double>*, kMaxArms> t{}, p{};
    for (int a = 0; a < m->num_arms; ++a) t[a] = &after[a], p[a] = &before[a];
    const SolveResult& jump = solver.solve(t.data(), q0.data(), q0.data(), p.data());
    EXPECT_TRUE(isValid(jump.status));
    EXPECT_GT(jump.step, 1.0);
    EXPECT_TRUE(jump.searched_locally);
    const JointVector<double> q1 = jump.q;
    const SolveResult& again = solver.solve(t.data(), q1.data(), q1.data(), t.data());
    EXPECT_EQ(again.status, SolveStatus::kSolved);
    EXPECT_FALSE(again.searched_locally);
  }
}

// A path that straightens its elbow (joint 4 from 0.9 to 0.05 rad of
// straight) while the torso could keep it bent. Driven straight, an elbow
// must bounce back, its angle turning like the square root of the reach
// left, or flip: while tracking, the whole body's c5 keeps it bent and
// moves the torso instead.
TEST(WholeBodyTracking, KeepsAnElbowThePathStraightensBent) {
  sweepEachArmOfJustin(
      [](const Model&, const Arm& arm, const JointVector<double>&) {
        const double straight = arm.geometry.reach_phase;
        return ArmSweep{arm.joint[3], straight + 0.9, straight + 0.05};
      },
      [](int a, const ArmSweep&, const TrackingRun& run) {
        // Measured: 0.37 rad on both arms; 0.27 without the elbow's c5.
        EXPECT_GT(run.least_elbow_bend[a], 0.33);
      });
}

// A path that drives its wrist joint 6 to 0.02 rad of its upper limit
// while the torso and the arm angle could keep it further off. There the
// path would next need a self-motion faster than the step bound: while
// tracking, the whole body's c2 weighs the limits more and keeps the joint
// off.
TEST(WholeBodyTracking, KeepsAJointThePathDrivesOntoItsLimitOff) {
  sweepEachArmOfJustin(
      [](const Model& m, const Arm& arm, const JointVector<double>& q0) {
        const int j = arm.joint[5];
        return ArmSweep{j, q0[j], m.joints[j].upper - 0.02};
      },
      [](int, const ArmSweep& s, const TrackingRun& run) {
        // Measured: 0.068 rad on both arms; 0.035 with the whole body's c2
        // weighted as outside tracking.
        EXPECT_GT(run.least_limit_gap[s.joint], 0.05);
      });
}

// The torso next to torso_2's variable limit (its upper bound over
// torso_1), the targets moved as sliding along it needs (a fifth of the
// step bound), and the solve started from the motion continued, which
// crosses the limit by up to a step bound. Started beyond it, LM walked back
// steeply: a whole step bound at every push, a sawtooth along the limit
// over a path. Started on it, the step is what the targets need.
TEST(WholeBodyTracking, AContinuedMotionAcrossATorsoLimitCostsNoStep) {
  auto m = test::loadShipped("justin");
  Solver solver(*m);
  ASSERT_TRUE(solver.valid());
  const int t1 = m->findJoint("torso_1"), t2 = m->findJoint("torso_2");
  const auto nextToTheLimit = [&](double torso_1, double push) {
    JointVector<double> q = bentMiddle(*m);
    q[t1] = torso_1;
    q[t2] = jointLimits(*m, t2, q.data()).upper - 0.0005 + push;
    applyPassiveCouplings(*m, q.data());
    return q;
  };
  const JointVector<double> previous = nextToTheLimit(-2.9, 0.0), next = nextToTheLimit(-2.902, 0.0);
  const auto from = workloads::tcpPoses(*m, previous), to = workloads::tcpPoses(*m, next);
  std::array<const Pose<double>*, kMaxArms> t{}, p{};
  for (int a = 0; a < m->num_arms; ++a) t[a] = &to[a], p[a] = &from[a];
  for (double push : {0.001, 0.002, 0.005, 0.01}) {
    SCOPED_TRACE(push);
    const JointVector<double> q_init = nextToTheLimit(-2.902, push);
    ASSERT_GT(limitViolation(*m, q_init.data()), 0.0);  // beyond the limit
    const SolveResult& r = solver.solve(t.data(), q_init.data(), previous.data(), p.data());
    EXPECT_EQ(r.status, SolveStatus::kSolved);
    EXPECT_LT(r.step, 0.5);  // measured: 0.21; 1.0 when started beyond the limit
  }
}

TEST(TrackingPaths, AKindListNamesEveryKindInOrder) {
  std::vector<workloads::PathKind> kinds;
  std::string error;
  ASSERT_TRUE(workloads::pathKindsFromList("full-range,tame,singular,tame", &kinds, &error));
  EXPECT_EQ(kinds, (std::vector<workloads::PathKind>{workloads::PathKind::kFullRange, workloads::PathKind::kTame,
                                                     workloads::PathKind::kSingular, workloads::PathKind::kTame}));
  for (const char* bad : {"", "tame,", ",tame", "tame,,singular", "tame,wild"}) {
    EXPECT_FALSE(workloads::pathKindsFromList(bad, &kinds, &error)) << bad;
    EXPECT_NE(error.find("is not tame, full-range or singular"), std::string::npos) << error;
  }
}

// The commanded TCPs' distance from the path, lag excluded: a command on the
// path between two targets, or behind the last one within the window, is on
// it. Taken at the targets' own 10 ms, the same commands count up to half a
// target's travel as off the path (millimetres on a tame path).
TEST(TrackingPaths, ACommandOnThePathIsOnItBetweenTargetsAndBehindThem) {
  auto m = test::loadShipped("lwr");
  workloads::PathOptions o;
  o.duration_s = 20.0;
  const workloads::JointPath path(*m, o);
  const workloads::PathTcps fine(*m, path), at_targets(*m, path, 0.01);
  double worst_between = 0, worst_behind = 0, worst_at_targets = 0;
  for (int k = 100; k < 1900; k += 7) {
    const double now = path.timeOf(k + 1);
    const JointVector<double> between = path.at(path.timeOf(k) + 0.005), behind = path.at(now - 0.3);
    worst_between = std::max(worst_between, fine.distance(between, now, 0.5));
    worst_behind = std::max(worst_behind, fine.distance(behind, now, 0.5));
    worst_at_targets = std::max(worst_at_targets, at_targets.distance(between, now, 0.5));
  }
  EXPECT_LT(worst_between, 1e-6);
  EXPECT_LT(worst_behind, 1e-6);
  EXPECT_GT(worst_at_targets, 1e-3);  // what the 1 ms spacing is for
  // Beyond the window, or off the path, it is not.
  JointVector<double> off = path.at(10.0);
  off[m->arms[0].joint[3]] += 0.01;
  EXPECT_GT(fine.distance(off, 10.0, 0.5), 1e-3);
}

TEST_P(Tracking, EveryStepOfRandomPathsIsWithinTheBoundOrFlagged) {
  auto m = test::loadShipped(GetParam());
  // The whole velocity limit, and a share of it (the bound track() checks is the solver's).
  for (const double share : {1.0, 0.7}) {
    for (workloads::PathKind kind : workloads::kPathKinds) {
      SCOPED_TRACE(std::string(workloads::toString(kind)) + ", velocity share " + std::to_string(share));
      SolverSettings settings;
      settings.continuity.velocity_share = share;
      Solver solver(*m, settings);
      workloads::PathOptions o;
      o.kind = kind;
      o.duration_s = 8.0;
      o.seed = 5;
      const workloads::JointPath path(*m, o);
      const TrackingRun run = track(*m, solver, [&](double t) { return path.at(t); }, o.duration_s);
      EXPECT_EQ(run.solves, 800);
      // A reconfiguration is the exception it is flagged as. (Solves that find
      // no valid solution at all, which this loop does not reacquire as the
      // daemon does, are the restart search's business: test_hard_targets.)
      EXPECT_GT(run.solved, run.reconfigurations);
    }
  }
}

using test::CountedDeadline;

// The anytime deadline reaches into the local search: along singular paths
// (where the warm start often leaves the bound) a tracking solve asks it
// again within the search, not only between the solver's stages, and once
// told it has passed it stops asking, whatever it had left to search; what
// it returns then still keeps the step contract.
TEST_P(Tracking, TheDeadlineStopsTheLocalSearchPartWay) {
  auto m = test::loadShipped(GetParam());
  Solver solver(*m), probe(*m);
  const Continuity& c = solver.settings().continuity;
  workloads::PathOptions o;
  o.kind = workloads::PathKind::kSingular;
  o.duration_s = 4.0;
  o.seed = 3;
  const workloads::JointPath path(*m, o);
  JointVector<double> command = path.at(0.0), last_step{};
  std::array<Pose<double>, kMaxArms> previous = workloads::tcpPoses(*m, command);
  int most_checks = 0, cut_short = 0;
  for (int k = 1; k * c.period <= o.duration_s + 1e-12; ++k) {
    const std::array<Pose<double>, kMaxArms> now = workloads::tcpPoses(*m, path.at(k * c.period));
    std::array<const Pose<double>*, kMaxArms> t{}, p{};
    for (int a = 0; a < m->num_arms; ++a) t[a] = &now[a], p[a] = &previous[a];
    JointVector<double> predicted{};
    continueMotion(*m, command.data(), last_step.data(), t.data(), predicted.data());
    const CountedDeadline counting;
    solver.setBudget(SolveBudget{0, 0, &counting, false});
    const SolveResult& r = solver.solve(t.data(), predicted.data(), command.data(), p.data());
    most_checks = std::max(most_checks, counting.checks());
    if (counting.checks() > 3 && cut_short < 40) {
      // The same solve with a deadline that passes at each of its checks in
      // turn: from there on the search asks at most once more per stage
      // left (one arm: none; the whole body: its second torso).
      ++cut_short;
      for (int pass_after = 1; pass_after < counting.checks(); ++pass_after) {
        const CountedDeadline soon(pass_after);
        probe.setBudget(SolveBudget{0, 0, &soon, false});
        const bool probe_cut_short = probe.solve(t.data(), predicted.data(), command.data(), p.data()).cut_short;
        EXPECT_LE(soon.checksAfterPassing(), m->num_arms > 1 ? 1 : 0)
            << "the search went on past the deadline at step " << k << ", passed at check " << pass_after + 1;
        // A check said passed: the result says it was cut short.
        EXPECT_TRUE(probe_cut_short) << "step " << k << ", check " << pass_after + 1;
      }
      // ... and not when it would have passed only after the solve's last
      // check, nor in the next solve, one that never passes.
      const CountedDeadline after_last(counting.checks());
      probe.setBudget(SolveBudget{0, 0, &after_last, false});
      EXPECT_FALSE(probe.solve(t.data(), predicted.data(), command.data(), p.data()).cut_short) << "step " << k;
      const CountedDeadline never;
      probe.setBudget(SolveBudget{0, 0, &never, false});
      EXPECT_FALSE(probe.solve(t.data(), predicted.data(), command.data(), p.data()).cut_short) << "step " << k;
    }
    EXPECT_FALSE(r.cut_short) << "a deadline that never passed cut step " << k << " short";
    if (!isValid(r.status)) continue;
    for (int j = 0; j < m->num_joints; ++j) last_step[j] = r.status == SolveStatus::kSolved ? r.q[j] - command[j] : 0.0;
    command = r.q, previous = now;
  }
  // Between the stages alone a tracking solve checks at most twice (before
  // the local search, before its second torso); the polishes check each.
  EXPECT_GT(most_checks, 5) << "the local search does not ask the deadline";
  EXPECT_GT(cut_short, 0);
  std::printf("%s: at most %d checks of the deadline in one solve; %d solves cut short\n", GetParam(), most_checks,
              cut_short);
}

// With the solves held to a share of the velocity limits, a path that needs
// more than that share of one joint's limit is flagged (where the whole limit
// would have tracked it), one within the share is tracked, and every solved
// step stays within the share (track checks it). (The whole body spreads one
// joint's motion over its torso: such a path need not need the share there.)
TEST_P(ArmTracking, AVelocityShareBoundsEveryStep) {
  auto m = test::loadShipped(GetParam());
  SolverSettings settings;
  settings.continuity.velocity_share = 0.5;
  Solver shared(*m, settings);
  Solver whole(*m);
  ASSERT_TRUE(shared.valid() && whole.valid());
  const JointVector<double> q0 = bentMiddle(*m);
  const int j = m->arms[0].joint[0];
  for (const double share_of_limit : {0.4, 0.8}) {
    SCOPED_TRACE(share_of_limit);
    const double speed = share_of_limit * m->joints[j].velocity;
    const Sweep sweep{m.get(), q0, j, q0[j], q0[j] + 0.5, 0.5 / speed};
    const TrackingRun run = track(*m, shared, sweep, sweep.duration + 0.5);
    EXPECT_EQ(run.invalid, 0);
    if (share_of_limit < 0.5) {
      EXPECT_EQ(run.reconfigurations, 0);
    } else {
      EXPECT_GT(run.reconfigurations, 0) << "a step beyond the share was not flagged";
      EXPECT_EQ(track(*m, whole, sweep, sweep.duration + 0.5).reconfigurations, 0) << "the whole limit flags it too";
    }
  }
}

// A NaN joint, on either side, makes the step NaN, never within the bound,
// wherever it is among the active joints.
TEST(LargestStep, ANaNJointIsNeverWithinTheBound) {
  auto m = test::loadShipped("justin");
  const Continuity c;
  const JointVector<double> q = bentMiddle(*m);
  ASSERT_TRUE(withinStepBound(largestStep(*m, q.data(), q.data(), c)));
  for (int j = 0; j < m->num_joints; ++j) {
    if (m->joints[j].passive) continue;
    JointVector<double> bad = q;
    bad[j] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(withinStepBound(largestStep(*m, bad.data(), q.data(), c))) << m->joints[j].name.c_str();
    EXPECT_FALSE(withinStepBound(largestStep(*m, q.data(), bad.data(), c))) << m->joints[j].name.c_str();
  }
}

INSTANTIATE_TEST_SUITE_P(Models, ArmTracking, ::testing::Values("lwr", "iiwa14"),
                         [](const auto& info) { return std::string(info.param); });
INSTANTIATE_TEST_SUITE_P(Models, Tracking, ::testing::Values("lwr", "iiwa14", "justin"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace hrik
