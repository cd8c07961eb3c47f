#pragma once
// Continuing one arm's previous configuration (tracking): the closed form
// whose joints are nearest the previous ones, measured per joint against
// its step bound (hrik/solve/continuity.h). A branch sign can only flip
// where the quantity it is the sign of passes through 0 (a shoulder or wrist
// tilt, the elbow angle against its phase: a singular crossing), so the
// seed tries the flipped signs only near such a crossing; the local search
// scans arm angles near the previous one (and near it plus pi, where an
// elbow flip moves the arm angle by pi) on every branch.
#include <array>

#include "hrik/solve/budget.h"
#include "hrik/srs/arm_search.h"

namespace hrik {

// One arm's previous joints and 1 / step bound of each.
struct ArmContinuation {
  std::array<double, kArmJoints> reference{}, inv_step_bound{};
};

// Largest |q_k - reference_k| / bound_k; NaN if a joint is NaN, so that
// withinStepBound rejects it.
double armStep(const ArmSolution<double>& s, const ArmContinuation& c);

// psi and branch: the reference's own on entry. Among that branch and the
// ones a singular crossing next to the reference may continue on, at psi
// (and psi + pi where the elbow may flip): the one whose closed form is
// nearest `predicted` (the arm's joints where the caller expects them, e.g.
// its last motion continued), or the reference if predicted is null. At a
// crossing both continuations are about one step from the reference; only
// the motion tells the path's from the bounce back. Unchanged when the
// reference is near no crossing.
void seedNearReference(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                       const ArmContinuation& c, double& psi, ArmBranch& branch,
                       const double* predicted = nullptr);

struct ArmLocalSearch {
  int samples = 24;      // arm angles per side of each centre
  double window = 0.3;   // radians of arm angle per side
  int fine_samples = 12;  // per side of each fine scan's centre (a crossing's place or a branch's
                          // best coarse sample), one coarse spacing wide
  int polish_iterations = 20;  // golden-section steps within one fine spacing of a fine scan's best
  // Skip a polish whose interval, by its ends and centre, cannot hold a step
  // below the best found so far (the same result: over one fine spacing a
  // roll joint turns monotonically unless it takes a singular turn, which is
  // never skipped, and a tilt joint dips by less than the spacing; samples on
  // a singularity never skip). Off only to check that claim.
  bool prune_polishes = true;
};

// Arm angles within window of psi and of psi + pi, every branch, then finer
// scans next to psi and psi + pi (and, next to a shoulder singularity, next
// to arm angles 0 and pi, where the elbow meets axis 1's line) and around
// each promising branch's best; only if none is within the bound, a
// golden-section polish of each branch's best next to each of those places
// and of each promising branch's best. Into psi, branch and out: of all the
// samples and polishes within the limits, the one nearest the reference.
// Returns its armStep (> 1: none within the bound; 1e300 and out.status
// kOutOfReach: none within the limits at all). Bounded: at most 2 (2 samples
// + 1) + 4 (2 fine_samples + 1) closed forms of all branches, then 8 (2
// fine_samples + 1) + 40 (polish_iterations + 5) of one branch. deadline
// (optional): checked before each scan but the first and before each
// polish; once passed, the search returns what it has found so far, with
// the same meaning (so > 1 or 1e300 may then also mean out of time).
double nearestArmSolution(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                          const ArmLimits& limits, const ArmContinuation& c, const ArmLocalSearch& search,
                          double& psi, ArmBranch& branch, ArmSolution<double>& out,
                          const Deadline* deadline = nullptr);

// s: the closed form at psi on branch for target, reaching it within the
// step bound but with a joint beyond its limit (a penalty's compromise with
// the tracking criteria). Up to three Newton steps of the arm angle, each at
// most 0.05 rad, put the joint furthest beyond kLimitInside (0.1 mrad)
// inside; into s and psi where every joint is then within its limits (after
// whole turns, as fitArmToLimits) and the bound. False, both untouched, if
// not. Bounded: 6 closed forms.
bool armBackInsideLimits(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                         const ArmLimits& limits, const ArmContinuation& c, ArmBranch branch, double& psi,
                         ArmSolution<double>& s);

// Next to a shoulder (wrist) singularity a path crosses it exactly: the tilt
// passes through 0 while joint 1 (joint 7) keeps its angle, and the branch
// sign flips. A command that passes near it but not through turns joints 1
// and 3 (5 and 7) by about pi within a time proportional to how near it
// passes, far beyond the step bound. Holding the roll joint puts the command
// on such a straight way through.
struct ArmRollHold {
  double zone = 0.2;            // the reference's tilt (a sine) below which a roll joint is held; 0: never
  double agreement = 0.5;       // the solver takes it over its warm start's own result, if that is within
                                // the bound too, only within this many step bounds of it: the redundancy
                                // resolution must not switch abruptly (the goals' acceleration)
  int newton_iterations = 6;    // per branch, for joint 7
};

// Where the reference's shoulder (wrist) tilt is below hold.zone: the
// solutions with joint 1 (joint 7) where the reference has it (joint 1:
// the fixed-joint-1 closed form, every branch; joint 7: Newton on the arm
// angle from psi, on the reference's branch and those a crossing next to it
// may continue on). Into psi, branch and out: the one within the limits
// nearest the reference. Returns its armStep; 1e300 if there is none (and
// outside both zones). Bounded: 8 + 8 newton_iterations closed forms.
double rollHeldSolution(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                        const ArmLimits& limits, const ArmContinuation& c, const ArmRollHold& hold,
                        double& psi, ArmBranch& branch, ArmSolution<double>& out);

}  // namespace hrik
