#pragma once
// The redundancy criteria: what the solvers trade against each other once
// the TCPs are reached (the whole body and the single arm reach them by
// construction; the nonlinear baseline weighs them against its TCP rows).
//
//   reach  whole body: metres beyond an arm's reach (reach.h)
//   c1     elbow preference: each elbow's distance to a point (elbow.h)
//   c2     joint limits, variable ones at every evaluation (joint_limits.h)
//   c3/c4  joint motion from the previous command, costlier while the TCP
//          targets stand still (motion.h)
//   c5     distance to the closed forms' singularities (singularity.h)
//   c6     tracking: each joint's step from the previous command within its
//          bound, with c3 and c5 weighted for tracking (step.h)
//
// Each criterion is one header: its residual and the residual's slope over
// the criterion's argument (a gap, a distance, an angle), so no solver writes
// a formula again. `Criteria` below holds every weight and margin, once for
// all solvers (SolverSettings::criteria) and for the configuration file
// (section `criteria`, one row of kCriteriaKeys per number).
//
// A new criterion: its header here (value and slope), its weight in
// Criteria with a row in kCriteriaKeys, a field in CriteriaValues, and its
// rows in the layouts of the solvers that use it (docs/architecture.md).
#include <Eigen/Core>

#include <array>
#include <limits>

#include "hrik/math/scalar.h"
#include "hrik/model/capacity.h"

namespace hrik {

struct Criteria {
  // Margins.
  double limit_margin = 15.0 * kPi / 180.0;  // c2 acts within this of a limit (radians)
  double singular_margin = 0.26;             // c5 acts below this singularity distance (a sine: ~ sin 15 deg)
  double reach_margin = 1e-4;                // reach: metres; aim this far inside, so no criterion's pull
                                             // can hold an iterate just outside
  double still_scale = 0.01;                 // c4: TCP motion (m + rad) at which its extra weight halves
  double step_margin = 0.4;                  // c6 (single arm) acts beyond this fraction of a joint's step bound
  double step_margin_body = 0.7;             // the same in the whole body (lower: Justin holds more, docs/tracking.md)
  double tilt_margin = 0.5;                  // c5 while tracking: acts below this shoulder or wrist tilt (a sine;
                                             // whole body: and the elbow's bend)
  // Weights (0: the criterion is off).
  double weight_reach = 1e4;                 // per metre beyond the reach margin
  double weight_beyond_limit = 100.0;        // c2, per radian beyond a limit (steep: LM walks back)
  double weight_elbow = 0.0;                 // c1 (needs elbow_points)
  double weight_limits = 1.0;                // c2 within the margin
  double weight_motion = 0.05;               // c3, per radian
  double weight_motion_still = 0.5;          // c4: extra motion weight while the targets stand still
  double weight_singular = 0.1;              // c5
  double weight_tracking_motion = 1.0;       // c3 while tracking, per step bound of motion
  double weight_step = 30.0;                 // c6, per step bound beyond the margin
  double weight_tilt = 30.0;                 // c5 while tracking (single arm), per tilt measure below the margin
  double weight_tilt_body = 3.0;             // the same in the whole body, where the tilts also pull the
                                             // torso (30 there doubles the reconfigurations: docs/tracking.md)
  double weight_tracking_limits_body = 4.0;  // c2 while tracking, whole body: the torso lets arm joints drift
                                             // onto their limits, where the path then cannot be followed
  // c1 targets by arm, root frame, metres (Eigen leaves a default vector uninitialised).
  std::array<Eigen::Vector3d, kMaxArms> elbow_points{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                     Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  static_assert(kMaxArms == 4, "one zero point per arm above");
};

// The configuration file's name and range of each number of Criteria:
// `criteria.<key>`, or `criteria.weights.<key>` for a weight.
struct CriteriaKey {
  bool weight;                 // under `weights`
  const char* key;
  double Criteria::*member;
  double lower;
  bool lower_inclusive;
  double upper;
  bool degrees;                // written in degrees, stored in radians
};
inline constexpr double kNoUpperBound = std::numeric_limits<double>::infinity();
inline constexpr CriteriaKey kCriteriaKeys[] = {
    {false, "limit_margin_deg", &Criteria::limit_margin, 0.0, false, 180.0, true},
    {false, "singular_margin", &Criteria::singular_margin, 0.0, false, 1.0, false},
    {false, "reach_margin", &Criteria::reach_margin, 0.0, true, 1.0, false},
    {false, "still_scale", &Criteria::still_scale, 0.0, false, kNoUpperBound, false},
    {false, "step_margin", &Criteria::step_margin, 0.0, true, 1.0, false},
    {false, "step_margin_whole_body", &Criteria::step_margin_body, 0.0, true, 1.0, false},
    {false, "tilt_margin", &Criteria::tilt_margin, 0.0, false, 1.0, false},
    {true, "reach", &Criteria::weight_reach, 0.0, true, kNoUpperBound, false},
    {true, "beyond_limit", &Criteria::weight_beyond_limit, 0.0, true, kNoUpperBound, false},
    {true, "c1_elbow", &Criteria::weight_elbow, 0.0, true, kNoUpperBound, false},
    {true, "c2_limits", &Criteria::weight_limits, 0.0, true, kNoUpperBound, false},
    {true, "c3_motion", &Criteria::weight_motion, 0.0, true, kNoUpperBound, false},
    {true, "c4_motion_still", &Criteria::weight_motion_still, 0.0, true, kNoUpperBound, false},
    {true, "c5_singular", &Criteria::weight_singular, 0.0, true, kNoUpperBound, false},
    {true, "c3_tracking_motion", &Criteria::weight_tracking_motion, 0.0, true, kNoUpperBound, false},
    {true, "c6_step", &Criteria::weight_step, 0.0, true, kNoUpperBound, false},
    {true, "c5_tracking_tilt", &Criteria::weight_tilt, 0.0, true, kNoUpperBound, false},
    {true, "c5_tracking_tilt_whole_body", &Criteria::weight_tilt_body, 0.0, true, kNoUpperBound, false},
    {true, "c2_tracking_limits_whole_body", &Criteria::weight_tracking_limits_body, 0.0, true, kNoUpperBound, false},
};

// The criteria at a returned solution, each as the sum of its squared
// residuals (the terms of the cost LM minimised), so a user can see what the
// redundancy resolution traded: 0 where a criterion did not act.
struct CriteriaValues {
  double reach = 0;     // whole body: the reach measure (> 0 only within reach_margin of the edge or beyond)
  double elbow = 0;     // c1 elbow preference points
  double limits = 0;    // c2 (variable) joint limits
  double motion = 0;    // c3 low joint speeds and c4 speeds scaled with TCP motion
  double singular = 0;  // c5 singularity avoidance
  double total() const { return reach + elbow + limits + motion + singular; }
};

}  // namespace hrik
