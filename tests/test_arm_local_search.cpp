// The tracking local search (nearestArmSolution), next to a shoulder or
// wrist singularity: there a joint turns by up to pi over an arm-angle
// interval as narrow as the tilt, far below the scan's spacing, and the
// search must still find the continuation within the step bound.
#include <gtest/gtest.h>

#include "hrik/solve/continuity.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/arm_continuation.h"
#include "hrik/srs/arm_search.h"
#include "test_support.h"

namespace hrik {
namespace {

// Tilts of at most this (radians of joint 2 or 6): the arm-angle interval
// in which joints 1 and 3 (or 5 and 7) turn is about as narrow.
constexpr double kTilt = 3e-4;

struct NearSingularResult {
  int cases = 0, within_bound = 0;
};

// From a random configuration with joint 2 (shoulder) or 6 (wrist) within
// kTilt of 0, the arm moves each joint by up to 0.3 of its step bound (the
// tilt joint stays within kTilt). Its new TCP has a continuation within the
// bound (the moved joints themselves); the search starts, as the solvers'
// does, at the arm angle nearest the last joints' shoulder.
NearSingularResult searchNextToSingularities(const char* model_name, const ArmLocalSearch& search) {
  const auto model = test::loadShipped(model_name);
  const Model& m = *model;
  const Arm& arm = m.arms[0];
  const SrsGeometry& g = arm.geometry;
  const Continuity continuity;
  ArmLimits limits;
  ArmContinuation c;
  for (int k = 0; k < kArmJoints; ++k) {
    limits.lower[k] = m.joints[arm.joint[k]].lower;
    limits.upper[k] = m.joints[arm.joint[k]].upper;
    c.inv_step_bound[k] = 1.0 / stepBound(m, arm.joint[k], continuity);
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  NearSingularResult out;
  for (int n = 0; n < 1000; ++n) {
    const int tilt_joint = n % 2 == 0 ? 1 : 5;
    auto q = test::armJoints(arm, test::randomConfiguration(m, rng));
    q[tilt_joint] = kTilt * unit(rng);
    std::array<double, kArmJoints> next = q;
    for (int k = 0; k < kArmJoints; ++k) next[k] += 0.3 * unit(rng) / c.inv_step_bound[k];
    next[tilt_joint] = kTilt * unit(rng);
    bool inside = true;
    for (int k = 0; k < kArmJoints; ++k)
      inside = inside && next[k] >= limits.lower[k] && next[k] <= limits.upper[k] && q[k] >= limits.lower[k] &&
               q[k] <= limits.upper[k];
    if (!inside) continue;
    c.reference = q;
    const Pose<double> base = Pose<double>::Identity();
    const Pose<double> target = armForwardKinematics(g, next.data());
    double psi = armAngleNearestShoulder(g, base, target, q.data());
    ArmBranch branch = branchOf(g, ArmAlgorithm::kArmAngle, q.data());
    ArmSolution<double> s;
    const double step = nearestArmSolution(g, base, target, limits, c, search, psi, branch, s);
    ++out.cases;
    out.within_bound += withinStepBound(step);
  }
  return out;
}

TEST(ArmLocalSearch, FindsTheContinuationNextToAShoulderOrWristSingularity) {
  for (const char* model : {"lwr", "iiwa14"}) {
    const NearSingularResult r = searchNextToSingularities(model, ArmLocalSearch());
    ASSERT_GT(r.cases, 500) << model;
    // Measured: 96 % on both arms (the rest within 1e-4 of a shoulder
    // singularity at an arm angle near 0); 9-12 % without the golden-section
    // polish, which the 0.001 fine spacing cannot replace.
    EXPECT_GE(r.within_bound, 0.9 * r.cases) << model;
    std::printf("%s: %d of %d continuations next to a singularity found within the bound\n", model,
                r.within_bound, r.cases);
  }
}

}  // namespace
}  // namespace hrik
