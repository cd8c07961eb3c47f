#pragma once
// Complete search of one arm's redundancy within its joint limits: the
// redundancy parameter sampled coarse to fine (bit-reversed, 2^levels
// samples), every branch tried at each sample, the preferred signs first.
// The target and elbow stages do not depend on the parameter and are
// computed once; an elbow outside its limits rules out four branches, a
// shoulder outside its limits (or without a solution) two, before any wrist
// is solved. searchArmAngle is the solvers' (the arm angle, whole circle);
// another parametrisation walks its own feasible set with the same steps
// (tools/experiments/parametrisation_search.cpp).
#include <array>

#include "hrik/solve/budget.h"
#include "hrik/srs/closed_form.h"

namespace hrik {

// The joint limits of one arm, as the searches use them.
struct ArmLimits {
  std::array<double, kArmJoints> lower{}, upper{};
};

// True if s reaches its target with every joint within the limits, after
// moving each joint by a whole turn where that brings it inside. A NaN joint
// is never within.
bool fitArmToLimits(ArmSolution<double>& s, const ArmLimits& limits);

// As fitArmToLimits, but every joint is fitted and the result says which
// limits s breaks: bit 2k joint k below its lower limit, bit 2k + 1 above
// its upper one (both for a NaN); 0 exactly where fitArmToLimits is true,
// every bit set where s does not reach its target.
unsigned armLimitViolations(ArmSolution<double>& s, const ArmLimits& limits);

// Index j of 2^levels in bit-reversed order: the first samples spread over
// the whole range, later ones fill the gaps (coarse to fine).
int bitReversed(int j, int levels);

// The elbow stage of each elbow sign, the preferred one first, and whether
// joint 4's limits allow it.
struct ElbowChoices {
  int sign[2];
  ElbowStage<double> stage[2];
  bool within[2];
};
ElbowChoices elbowChoices(const SrsGeometry& g, const ArmTarget<double>& t, const ArmLimits& limits,
                          int preferred_elbow);

// The first branch on the given elbow at one value of the redundancy
// parameter, shoulder and wrist signs in the preferred order, whose joints
// all fit the limits: into out (and its shoulder and wrist signs).
bool firstWithinLimits(const SrsGeometry& g, const ArmTarget<double>& t, const ElbowStage<double>& elbow,
                       ArmAlgorithm algorithm, double value, ArmBranch preferred, const ArmLimits& limits,
                       ArmSolution<double>& out, int* shoulder_sign, int* wrist_sign);

struct ArmSearchResult {
  bool found = false;
  double psi = 0;
  ArmBranch branch;
  ArmSolution<double> solution;
  int samples = 0;  // arm angles tried
};
// The arm angle from psi0 over the whole circle; stops at the first solution
// within the limits, or (found false) once `deadline` has passed, asked every
// kSearchDeadlineStride samples from kSearchUncutSamples on (2^levels
// samples, up to 65536: far beyond an IK period at the top levels). The
// first kSearchUncutSamples, the default levels' whole search (a few
// microseconds), always run: it is the single arm's last resort, where
// nothing valid was found yet.
constexpr int kSearchUncutSamples = 256;
constexpr int kSearchDeadlineStride = 16;
ArmSearchResult searchArmAngle(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                               const ArmLimits& limits, double psi0, ArmBranch preferred, int levels,
                               const Deadline* deadline = nullptr);

}  // namespace hrik
