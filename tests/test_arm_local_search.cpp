// The tracking local search (nearestArmSolution), next to a shoulder or
// wrist singularity: there a joint turns by up to pi over an arm-angle
// interval as narrow as the tilt, far below the scan's spacing, and the
// search must still find the continuation within the step bound.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "hrik/criteria/joint_limits.h"
#include "hrik/solve/arm_ik.h"
#include "hrik/solve/continuity.h"
#include "hrik/model/kinematics.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/arm_continuation.h"
#include "hrik/srs/arm_search.h"
#include "hrik/workloads/tracking_paths.h"
#include "test_support.h"

namespace hrik {
namespace {

// Tilts of at most this (radians of joint 2 or 6): the arm-angle interval
// in which joints 1 and 3 (or 5 and 7) turn is about as narrow.
constexpr double kTilt = 3e-4;
// Elbow angles within this of straight: where the seed may flip the elbow.
constexpr double kStraight = 0.2;

struct NearSingularResult {
  int cases = 0, within_bound = 0;
};

// Which singularity a case sits next to.
enum class Next { kShoulderOrWrist, kShoulder, kElbowAndShoulderOrWrist };

// One case: the arm's last joints q, next to a shoulder (joint 2) or wrist
// (joint 6) singularity, and its next joints: each moved by up to 0.3 of its
// step bound (by default), the tilt joint still within `tilt` of 0. The next
// TCP then has a continuation within the bound (the moved joints themselves).
struct NearSingularCase {
  std::array<double, kArmJoints> q, next;
};

// Calls visit(case) for each of 1000 random draws with both q and next
// within the limits; `motion`: each joint's move, in step bounds, at most.
template <class Visit>
void forEachCaseNextToASingularity(const Model& m, Next which, Visit&& visit, double motion = 0.3,
                                   double tilt = kTilt) {
  const Arm& arm = m.arms[0];
  const Continuity continuity;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int n = 0; n < 1000; ++n) {
    const int tilt_joint = which == Next::kShoulder || n % 2 == 0 ? 1 : 5;
    // The elbow straight (its reach phase) too, where asked.
    const bool straight = which == Next::kElbowAndShoulderOrWrist;
    const double phase = arm.geometry.reach_phase;
    NearSingularCase c;
    c.q = test::armJoints(arm, test::randomConfiguration(m, rng));
    c.q[tilt_joint] = tilt * unit(rng);
    if (straight) c.q[3] = phase + kStraight * unit(rng);
    c.next = c.q;
    for (int k = 0; k < kArmJoints; ++k) c.next[k] += motion * unit(rng) * stepBound(m, arm.joint[k], continuity);
    c.next[tilt_joint] = tilt * unit(rng);
    bool inside = true;
    for (int k = 0; k < kArmJoints; ++k) {
      const Joint& j = m.joints[arm.joint[k]];
      inside = inside && c.next[k] >= j.lower && c.next[k] <= j.upper && c.q[k] >= j.lower && c.q[k] <= j.upper;
    }
    if (inside) visit(c);
  }
}

// The arm's fixed limits and step bounds, as the solvers pass them to the
// local search (each case sets the reference).
struct SearchBounds {
  ArmLimits limits;
  ArmContinuation c;
};

SearchBounds searchBoundsOf(const Model& m) {
  const Arm& arm = m.arms[0];
  const Continuity continuity;
  SearchBounds b;
  for (int k = 0; k < kArmJoints; ++k) {
    b.limits.lower[k] = m.joints[arm.joint[k]].lower;
    b.limits.upper[k] = m.joints[arm.joint[k]].upper;
    b.c.inv_step_bound[k] = 1.0 / stepBound(m, arm.joint[k], continuity);
  }
  return b;
}

// Where the solvers' local search starts while tracking toward `target`
// from the last joints c.reference: the arm angle nearest their shoulder
// and their branch, continued through a crossing as the seed does.
void trackingStart(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                   const ArmContinuation& c, double* psi, ArmBranch* branch) {
  *psi = armAngleNearestShoulder(g, base, target, c.reference.data());
  *branch = branchOf(g, ArmAlgorithm::kArmAngle, c.reference.data());
  seedNearReference(g, base, target, c, *psi, *branch, c.reference.data());
}

// The local search from the arm angle nearest the last joints' shoulder (as
// the solvers' starts), moved by start_offset radians either way.
NearSingularResult searchNextToSingularities(const char* model_name, Next which, const ArmLocalSearch& search,
                                             double start_offset = 0.0) {
  const auto model = test::loadShipped(model_name);
  const Model& m = *model;
  const Arm& arm = m.arms[0];
  const SrsGeometry& g = arm.geometry;
  SearchBounds bounds = searchBoundsOf(m);
  const ArmLimits& limits = bounds.limits;
  ArmContinuation& c = bounds.c;
  NearSingularResult out;
  forEachCaseNextToASingularity(m, which, [&](const NearSingularCase& k) {
    c.reference = k.q;
    const Pose<double> base = Pose<double>::Identity();
    const Pose<double> target = armForwardKinematics(g, k.next.data());
    const double side = out.cases % 2 == 0 ? 1.0 : -1.0;
    double psi = armAngleNearestShoulder(g, base, target, k.q.data()) + side * start_offset;
    ArmBranch branch = branchOf(g, ArmAlgorithm::kArmAngle, k.q.data());
    ArmSolution<double> s;
    const double step = nearestArmSolution(g, base, target, limits, c, search, psi, branch, s);
    ++out.cases;
    out.within_bound += withinStepBound(step);
  });
  return out;
}

TEST(ArmLocalSearch, FindsTheContinuationNextToAShoulderOrWristSingularity) {
  for (const char* model : {"lwr", "iiwa14"}) {
    const NearSingularResult r = searchNextToSingularities(model, Next::kShoulderOrWrist, ArmLocalSearch());
    ASSERT_GT(r.cases, 500) << model;
    // Measured: 96 % on both arms; 10-11 % without the golden-section
    // polish, which the 0.001 fine spacing cannot replace.
    EXPECT_GE(r.within_bound, 0.9 * r.cases) << model;
    std::printf("%s: %d of %d continuations next to a singularity found within the bound\n", model,
                r.within_bound, r.cases);
  }
}

// Next to a shoulder singularity the arm angle nearest the last shoulder
// moves by more than the target does (the elbow is almost on axis 1's line,
// where a small motion turns the plane the arm angle is measured in): a
// start 0.02 off, beyond the fine scan next to it, must still find the
// crossing, which lies next to arm angle 0 or pi whatever the start.
TEST(ArmLocalSearch, FindsTheShoulderCrossingFromAStartOffIt) {
  for (const char* model : {"lwr", "iiwa14"}) {
    const NearSingularResult r = searchNextToSingularities(model, Next::kShoulder, ArmLocalSearch(), 0.02);
    ASSERT_GT(r.cases, 500) << model;
    // Measured: 95-96 % on both arms; 47-50 % without the fine scans next to
    // arm angles 0 and pi.
    EXPECT_GE(r.within_bound, 0.9 * r.cases) << model;
    std::printf("%s: %d of %d shoulder crossings found from a start 0.02 off\n", model, r.within_bound, r.cases);
  }
}

// Next to a straight elbow the seed may take the elbow's flip, which turns
// the arm angle by pi: from the seed's start, the search must still find a
// shoulder or wrist crossing's narrow continuation on the other side.
TEST(ArmLocalSearch, FindsTheCrossingNextToAStraightElbowFromTheSeedsStart) {
  for (const char* model_name : {"lwr", "iiwa14"}) {
    const auto model = test::loadShipped(model_name);
    const Model& m = *model;
    const Arm& arm = m.arms[0];
    const SrsGeometry& g = arm.geometry;
    SearchBounds bounds = searchBoundsOf(m);
    const ArmLimits& limits = bounds.limits;
    ArmContinuation& c = bounds.c;
    NearSingularResult r;
    forEachCaseNextToASingularity(m, Next::kElbowAndShoulderOrWrist, [&](const NearSingularCase& k) {
      c.reference = k.q;
      const Pose<double> base = Pose<double>::Identity();
      const Pose<double> target = armForwardKinematics(g, k.next.data());
      double psi;
      ArmBranch branch;
      trackingStart(g, base, target, c, &psi, &branch);
      ArmSolution<double> s;
      ++r.cases;
      r.within_bound += withinStepBound(nearestArmSolution(g, base, target, limits, c, ArmLocalSearch(), psi, branch, s));
    });
    ASSERT_GT(r.cases, 500) << model_name;
    // Measured: 99 % on both arms; 91-92 % without the fine scan next to
    // the start plus pi.
    EXPECT_GE(r.within_bound, 0.97 * r.cases) << model_name;
    std::printf("%s: %d of %d crossings next to a straight elbow found from the seed's start\n", model_name, r.within_bound, r.cases);
  }
}

// The whole single-arm solve, warm-started from the last joints, continues
// wherever its local search alone (from the same start) finds a
// continuation: the warm start's LM trades the criteria and may carry the
// arm angle far off, so the local search must start where the warm start
// began, not where LM left it.
TEST(ArmLocalSearch, TheArmSolverContinuesWhereverItsLocalSearchDoes) {
  for (const char* model_name : {"lwr", "iiwa14"}) {
    const auto model = test::loadShipped(model_name);
    const Model& m = *model;
    const Arm& arm = m.arms[0];
    const SrsGeometry& g = arm.geometry;
    SearchBounds bounds = searchBoundsOf(m);
    const ArmLimits& limits = bounds.limits;
    ArmContinuation& c = bounds.c;
    ArmIkSolver solver(m, 0);
    int found = 0, missed = 0;
    forEachCaseNextToASingularity(m, Next::kShoulderOrWrist, [&](const NearSingularCase& k) {
      JointVector<double> q{}, next{};
      for (int i = 0; i < kArmJoints; ++i) q[arm.joint[i]] = k.q[i], next[arm.joint[i]] = k.next[i];
      const Pose<double> last_target = workloads::tcpPoses(m, q)[0], target = workloads::tcpPoses(m, next)[0];
      Pose<double> frames[kMaxLinks];
      forwardKinematics(m, q.data(), frames);
      const Pose<double>& base = frames[arm.base_link];
      c.reference = k.q;
      double psi;
      ArmBranch branch;
      trackingStart(g, base, target, c, &psi, &branch);
      ArmSolution<double> s;
      if (!withinStepBound(nearestArmSolution(g, base, target, limits, c, ArmLocalSearch(), psi, branch, s))) return;
      ++found;
      missed += solver.solve(target, q.data(), q.data(), &last_target).status != SolveStatus::kSolved;
    });
    ASSERT_GT(found, 500) << model_name;
    // Measured: none on both arms; 3-4 % with the local search started
    // where the warm start's LM left the arm angle.
    EXPECT_LE(missed, 0.01 * found) << model_name;
    std::printf("%s: the solver missed %d of the %d continuations its local search finds\n", model_name, missed, found);
  }
}

// The polishes a lower bound skips could not have found anything better:
// the search returns the same arm angle, branch and step with and without
// the pruning, next to every kind of singularity, where continuations exist
// (each joint moved 0.3 of its bound) and where most do not (1.5 of it, so
// that the nearest beyond the bound is what is returned), at the whole
// velocity limit and at a quarter of it.
TEST(ArmLocalSearch, SkippingPolishesThatCannotImproveKeepsEveryResult) {
  for (const char* model_name : {"lwr", "iiwa14"}) {
    const auto model = test::loadShipped(model_name);
    const Model& m = *model;
    const SrsGeometry& g = m.arms[0].geometry;
    const SearchBounds full = searchBoundsOf(m);
    SearchBounds bounds = full;
    ArmContinuation& c = bounds.c;
    ArmLocalSearch exhaustive;
    exhaustive.prune_polishes = false;
    int draws = 0, cases = 0, beyond = 0;
    // The whole velocity limit, and a quarter of it (each step bound 4 times
    // tighter: a skipped polish's margin counts 4 times as much).
    for (const double share : {1.0, 0.25})
    for (const double tilt : {kTilt, 1e-6})
    for (const Next which : {Next::kShoulderOrWrist, Next::kShoulder, Next::kElbowAndShoulderOrWrist})
      for (const double motion : {0.3, 1.5})
        forEachCaseNextToASingularity(
            m, which,
            [&](const NearSingularCase& k) {
              if (++draws % (share < 1.0 || tilt < kTilt ? 4 : 2)) return;  // the exhaustive search is slow
              for (int i = 0; i < kArmJoints; ++i) c.inv_step_bound[i] = full.c.inv_step_bound[i] / share;
              c.reference = k.q;
              const Pose<double> base = Pose<double>::Identity();
              const Pose<double> target = armForwardKinematics(g, k.next.data());
              double psi_pruned, psi_all;
              ArmBranch branch_pruned, branch_all;
              trackingStart(g, base, target, c, &psi_pruned, &branch_pruned);
              psi_all = psi_pruned, branch_all = branch_pruned;
              ArmSolution<double> pruned, all;
              const double step_pruned =
                  nearestArmSolution(g, base, target, bounds.limits, c, ArmLocalSearch(), psi_pruned, branch_pruned, pruned);
              const double step_all =
                  nearestArmSolution(g, base, target, bounds.limits, c, exhaustive, psi_all, branch_all, all);
              ++cases;
              beyond += !withinStepBound(step_all);
              ASSERT_EQ(step_pruned, step_all) << model_name << " case " << cases;
              ASSERT_EQ(psi_pruned, psi_all) << model_name << " case " << cases;
              ASSERT_EQ(branch_pruned.index(), branch_all.index()) << model_name << " case " << cases;
            },
            motion, tilt);
    ASSERT_GT(cases, 2000) << model_name;
    EXPECT_GT(beyond, 800) << model_name << ": the nearest beyond the bound, too, must be compared";
    std::printf("%s: %d searches the same with and without the pruning, %d with nothing within the bound\n",
                model_name, cases, beyond);
  }
}

// Next to a shoulder (wrist) singularity, with tilts up to 0.1 rad that may
// change sign (a crossing), and the next joints' joint 1 (joint 7) where the
// last joints have it: those next joints are a solution with the roll joint
// held, so the roll-held solution holds it too, reaches the target, and is
// no further from the last joints than they are (joint 1: every branch of
// the fixed-joint-1 closed form, exhaustive; joint 7: Newton from the
// tracking start). With both tilts beyond the zone there is none.
TEST(ArmLocalSearch, TheRollHeldSolutionGoesStraightThroughACrossing) {
  for (const char* model_name : {"lwr", "iiwa14"}) {
    const auto model = test::loadShipped(model_name);
    const Model& m = *model;
    const SrsGeometry& g = m.arms[0].geometry;
    SearchBounds bounds = searchBoundsOf(m);
    ArmContinuation& c = bounds.c;
    const ArmRollHold hold;
    const Pose<double> base = Pose<double>::Identity();
    int cases[2] = {}, as_near[2] = {}, outside = 0;
    forEachCaseNextToASingularity(m, Next::kShoulderOrWrist, [&](const NearSingularCase& k) {
      const bool wrist = std::abs(k.q[1]) > 0.1;  // the case's tilt joint is 6
      const int held = wrist ? kArmJoints - 1 : 0;
      std::array<double, kArmJoints> next = k.next;
      next[held] = k.q[held];
      c.reference = k.q;
      const Pose<double> target = armForwardKinematics(g, next.data());
      double psi;
      ArmBranch branch;
      trackingStart(g, base, target, c, &psi, &branch);
      ArmSolution<double> s;
      const double step = rollHeldSolution(g, base, target, bounds.limits, c, hold, psi, branch, s);
      ArmSolution<double> truth;
      truth.q = next;
      ++cases[wrist];
      if (step < 1e300) {
        const Pose<double> reached = armForwardKinematics(g, s.q.data());
        EXPECT_LT((reached.p - target.p).norm(), 1e-9) << model_name;
        EXPECT_LT(rotationDistance(reached.R, target.R), 1e-9) << model_name;
        const bool holds_1 = std::abs(wrapAngle(s.q[0] - k.q[0])) < 1e-9;
        const bool holds_7 = std::abs(wrapAngle(s.q[kArmJoints - 1] - k.q[kArmJoints - 1])) < 1e-9;
        EXPECT_TRUE(holds_1 || holds_7) << model_name;
        EXPECT_NEAR(step, armStep(s, c), 1e-12);
        const ArmSolution<double> at_psi = solveArm(g, base, target, ArmAlgorithm::kArmAngle, psi, branch);
        EXPECT_LT(armStep(at_psi, ArmContinuation{s.q, c.inv_step_bound}), 1e-6) << model_name;
      }
      as_near[wrist] += step <= armStep(truth, c) + 1e-6;
      // Both tilts beyond the zone: nothing is held.
      c.reference[1] = c.reference[5] = 0.5;
      outside += rollHeldSolution(g, base, target, bounds.limits, c, hold, psi, branch, s) < 1e300;
    }, 0.3, 0.1);
    ASSERT_GT(cases[0], 250) << model_name;
    ASSERT_GT(cases[1], 250) << model_name;
    EXPECT_EQ(as_near[0], cases[0]) << model_name;
    // Measured: 98 % on both arms (Newton may settle on another root).
    EXPECT_GE(as_near[1], 0.95 * cases[1]) << model_name;
    EXPECT_EQ(outside, 0) << model_name;
    std::printf("%s: roll held as near as the path's own: shoulder %d of %d, wrist %d of %d\n", model_name,
                as_near[0], cases[0], as_near[1], cases[1]);
  }
}

// armBackInsideLimits: random configurations with one joint set 0.05 mrad
// beyond a limit moved next to it. Where it succeeds, the result reaches the
// target within every limit and the bound, the joint about kLimitInside
// inside that limit; the elbow (joint 4), which no arm angle moves, is never put
// back, and a failure leaves s and psi as they were.
TEST(ArmLocalSearch, BackInsideLimitsPutsAJointJustBeyondItsLimitBack) {
  for (const char* model_name : {"lwr", "iiwa14"}) {
    const auto model = test::loadShipped(model_name);
    const Model& m = *model;
    const SrsGeometry& g = m.arms[0].geometry;
    const Pose<double> base = Pose<double>::Identity();
    std::mt19937_64 rng(29);
    int cases = 0, put_back = 0, elbow_put_back = 0;
    for (int n = 0; n < 3000; ++n) {
      SearchBounds b = searchBoundsOf(m);
      const std::array<double, kArmJoints> q = test::armJoints(m.arms[0], test::randomConfiguration(m, rng));
      const int k = n % kArmJoints;
      const bool upper = (n / kArmJoints) % 2 == 0;
      // The limit moved to 0.05 mrad inside q's value: q is beyond it.
      (upper ? b.limits.upper[k] : b.limits.lower[k]) = q[k] + (upper ? -5e-5 : 5e-5);
      if (b.limits.lower[k] >= b.limits.upper[k]) continue;
      b.c.reference = q;
      const Pose<double> target = armForwardKinematics(g, q.data());
      const ArmBranch branch = branchOf(g, ArmAlgorithm::kArmAngle, q.data());
      double psi = armAngleOf(g, q.data());
      ArmSolution<double> s = solveArm(g, base, target, ArmAlgorithm::kArmAngle, psi, branch);
      if (!reachesTarget(s.status)) continue;
      ++cases;
      const double psi_before = psi;
      const std::array<double, kArmJoints> q_before = s.q;
      if (!armBackInsideLimits(g, base, target, b.limits, b.c, branch, psi, s)) {
        EXPECT_EQ(psi, psi_before);
        EXPECT_EQ(s.q, q_before);
        continue;
      }
      ++put_back;
      elbow_put_back += k == 3;
      const Pose<double> reached = armForwardKinematics(g, s.q.data());
      EXPECT_LT((reached.p - target.p).norm(), 1e-9) << model_name;
      EXPECT_LT(rotationDistance(reached.R, target.R), 1e-9) << model_name;
      ArmSolution<double> fitted = s;
      EXPECT_TRUE(fitArmToLimits(fitted, b.limits)) << model_name;
      EXPECT_TRUE(withinStepBound(armStep(s, b.c))) << model_name;
      // Inside, by about what the Newton step aims at (kLimitInside; the
      // step is linear, the joint not: 0.06-0.2 mrad measured).
      const double gap = upper ? b.limits.upper[k] - s.q[k] : s.q[k] - b.limits.lower[k];  // s.q: fitted
      EXPECT_GT(gap, 0.25 * kLimitInside) << model_name << " joint " << k + 1;
      EXPECT_LT(gap, 5.0 * kLimitInside) << model_name << " joint " << k + 1;
    }
    std::printf("%s: %d of %d put back inside\n", model_name, put_back, cases);
    ASSERT_GT(cases, 2500) << model_name;
    EXPECT_EQ(elbow_put_back, 0) << model_name;
    // Measured: 2512 (lwr) and 2503 (iiwa14) of 3000, of at most 2571 that
    // are not the elbow's: the rest where the joint barely turns with the arm
    // angle there.
    EXPECT_GE(put_back, 0.8 * cases) << model_name;
  }
}

// A NaN joint is neither within the limits nor within a step bound, in any
// place of the arm: the searches keep no such solution.
TEST(ArmLocalSearch, ANaNJointIsNeitherWithinTheLimitsNorWithinTheBound) {
  ArmLimits limits;
  ArmContinuation c;
  ArmSolution<double> s;
  s.status = ArmStatus::kSolved;
  for (int k = 0; k < kArmJoints; ++k) {
    limits.lower[k] = -2.0, limits.upper[k] = 2.0;
    c.reference[k] = 0.1, c.inv_step_bound[k] = 10.0;
    s.q[k] = 0.1;
  }
  ArmSolution<double> fitted = s;
  ASSERT_TRUE(fitArmToLimits(fitted, limits));
  ASSERT_TRUE(withinStepBound(armStep(s, c)));
  for (int k = 0; k < kArmJoints; ++k) {
    ArmSolution<double> bad = s;
    bad.q[k] = std::numeric_limits<double>::quiet_NaN();
    ArmSolution<double> bad_fitted = bad;
    EXPECT_FALSE(fitArmToLimits(bad_fitted, limits)) << "joint " << k + 1;
    EXPECT_FALSE(withinStepBound(armStep(bad, c))) << "joint " << k + 1;
  }
}

// armLimitViolations says which limits a solution breaks: no bit exactly
// where fitArmToLimits accepts it, with the same whole turns; otherwise the
// bits of the joints beyond their limits, on the side they are beyond.
TEST(ArmLimitViolations, AgreeWithFitArmToLimitsAndNameTheSide) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> joint(-4.0, 4.0), width(0.5, 3.0);
  int accepted = 0, refused = 0;
  for (int n = 0; n < 20000; ++n) {
    ArmLimits limits;
    ArmSolution<double> s;
    s.status = n % 50 == 0 ? ArmStatus::kOutOfReach : ArmStatus::kSolved;
    for (int k = 0; k < kArmJoints; ++k) {
      const double w = width(rng);
      limits.lower[k] = -w, limits.upper[k] = w + (n % 3 == 0 ? 3.5 : 0.0);  // some ranges over a turn
      s.q[k] = joint(rng);
    }
    if (n % 97 == 0) s.q[n % kArmJoints] = std::numeric_limits<double>::quiet_NaN();
    ArmSolution<double> fitted = s, masked = s;
    const bool within = fitArmToLimits(fitted, limits);
    const unsigned mask = armLimitViolations(masked, limits);
    ASSERT_EQ(within, mask == 0) << "case " << n;
    if (!reachesTarget(s.status)) {
      EXPECT_EQ(mask, ~0u);
      continue;
    }
    (within ? accepted : refused)++;
    for (int k = 0; k < kArmJoints; ++k) {
      const unsigned bits = (mask >> (2 * k)) & 3u;
      const double q = masked.q[k];
      if (std::isnan(q)) {
        EXPECT_EQ(bits, 3u) << "case " << n << " joint " << k + 1;
      } else {
        EXPECT_EQ(bits, (q < limits.lower[k] ? 1u : 0u) | (q > limits.upper[k] ? 2u : 0u))
            << "case " << n << " joint " << k + 1;
      }
      if (within) EXPECT_EQ(masked.q[k], fitted.q[k]) << "the same whole turns";
    }
  }
  EXPECT_GT(accepted, 100);
  EXPECT_GT(refused, 100);
}

// The complete search over up to 65536 arm angles stops once the deadline
// has passed: asked every kSearchDeadlineStride samples from
// kSearchUncutSamples on, so a deadline passed from its first check leaves
// those first samples, one that passes at its fourth three strides more.
TEST(ArmSearch, StopsOnceTheDeadlineHasPassed) {
  const auto model = test::loadShipped("lwr");
  const Model& m = *model;
  const SrsGeometry& g = m.arms[0].geometry;
  const Pose<double> base = Pose<double>::Identity();
  std::mt19937_64 rng(5);
  const std::array<double, kArmJoints> q = test::armJoints(m.arms[0], test::randomConfiguration(m, rng));
  const Pose<double> target = armForwardKinematics(g, q.data());
  ArmLimits none = searchBoundsOf(m).limits;
  none.lower[0] = none.upper[0] = q[0] + 1.0;  // joint 1 fixed where no arm angle of this target puts it
  constexpr int kLevels = 16;
  const ArmBranch branch = branchOf(g, ArmAlgorithm::kArmAngle, q.data());
  const ArmSearchResult whole = searchArmAngle(g, base, target, none, 0.0, branch, kLevels);
  ASSERT_FALSE(whole.found);
  ASSERT_EQ(whole.samples, 1 << kLevels);
  for (const int pass_after : {0, 3}) {
    const test::CountedDeadline deadline(pass_after);
    const ArmSearchResult cut = searchArmAngle(g, base, target, none, 0.0, branch, kLevels, &deadline);
    EXPECT_FALSE(cut.found);
    EXPECT_EQ(cut.samples, kSearchUncutSamples + pass_after * kSearchDeadlineStride);
    EXPECT_EQ(deadline.checksAfterPassing(), 0);
  }
  // A deadline that never passes changes nothing.
  const test::CountedDeadline never;
  const ArmLimits limits = searchBoundsOf(m).limits;
  const ArmSearchResult free = searchArmAngle(g, base, target, limits, 0.0, branch, kLevels);
  const ArmSearchResult watched = searchArmAngle(g, base, target, limits, 0.0, branch, kLevels, &never);
  ASSERT_TRUE(free.found);
  EXPECT_EQ(watched.samples, free.samples);
  EXPECT_EQ(watched.psi, free.psi);
  EXPECT_EQ(watched.solution.q, free.solution.q);
}

}  // namespace
}  // namespace hrik
