#pragma once
// c1, elbow preference: weight_elbow * (elbow - point) for each arm's elbow
// and its point (root frame): three residuals per arm, linear in the elbow,
// so the slope is weight_elbow times the elbow's velocity. Off at weight 0.
#include <Eigen/Core>

#include "hrik/criteria/criteria.h"

namespace hrik {

inline bool elbowActs(const Criteria& c) { return c.weight_elbow > 0.0; }

inline Eigen::Vector3d elbowResidual(const Eigen::Vector3d& elbow, int arm, const Criteria& c) {
  return c.weight_elbow * (elbow - c.elbow_points[arm]);
}

// Of each residual over the same coordinate of the elbow.
inline double elbowSlope(const Criteria& c) { return c.weight_elbow; }

}  // namespace hrik
