#pragma once
// Where an arm's wrist can go whatever the joints above and inside it do: a
// conservative bound from the closed forms, so a target beyond it is out of
// reach for every torso pose and needs no search.
//
// A point of the tree that lies on the axes of every revolute joint above it
// never moves (turning any of those joints turns the rest of the chain about
// an axis through it). Below the deepest such point the shoulder stays
// within the fixed link lengths, combined per axis where consecutive axes
// are parallel (the axial offsets add, the radial ones add as radii) and
// by the triangle inequality where they are not. Joint limits are not used,
// except joint 4's: the shoulder-wrist distance is at most what they allow
// (the elbow closed form).
#include <Eigen/Core>

#include "hrik/model/model.h"

namespace hrik {

// The shoulder-wrist distances joint 4 allows within [q4_lower, q4_upper]:
// |d|^2 = reach_k0 + reach_amp cos(q4 - reach_phase), within the geometry's
// [min_reach, max_reach].
struct ReachRange {
  double lower = 0, upper = 0;
};
ReachRange elbowReachRange(const SrsGeometry& g, double q4_lower, double q4_upper);

// A ball that contains arm a's shoulder centre for every joint vector, and
// the farthest its wrist centre can be from that ball's centre.
struct ArmReachBound {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // root frame
  double shoulder_radius = 0;                         // |S - centre| <= this
  ReachRange reach;                                   // joint 4's static limits
  double wristRadius() const { return shoulder_radius + reach.upper; }
};
ArmReachBound armReachBound(const Model& m, int arm);

// Arm a's wrist centre for a TCP target (root frame): the point the closed
// form must reach from the shoulder.
Eigen::Vector3d wristCentreOf(const Arm& arm, const Pose<double>& target);

}  // namespace hrik
