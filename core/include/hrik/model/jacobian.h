#pragma once
// Geometric Jacobian of a point fixed in a link, over the full joint vector.
#include <Eigen/Core>

#include "hrik/model/kinematics.h"

namespace hrik {

// Rows 0-2: linear velocity of the point, rows 3-5: angular velocity of the
// link, both in the root frame; one column per joint of q (passive included),
// zero for joints not between the root and the link.
using Jacobian = Eigen::Matrix<double, 6, kMaxJoints>;

inline void linkJacobian(const Model& m, const Pose<double>* frames, int link,
                         const Eigen::Vector3d& point_in_link, Jacobian& J) {
  J.setZero();
  const Eigen::Vector3d point = frames[link] * point_in_link;
  for (int i = link; i > 0; i = m.links[i].parent) {
    const Link& l = m.links[i];
    if (l.kind != JointKind::kRevolute) continue;
    const Eigen::Vector3d w = frames[i].R * l.axis;
    J.col(l.joint).head<3>() = w.cross(point - frames[i].p);
    J.col(l.joint).tail<3>() = w;
  }
}

}  // namespace hrik
