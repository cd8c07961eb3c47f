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

// Folds passive couplings into the columns of their sources (linear couplings:
// d q_p / d q_i = coeff_i), giving the Jacobian over the active joints; the
// passive columns are then zero.
inline void foldPassiveColumns(const Model& m, const double* q, Jacobian& J) {
  for (int k = m.num_passive - 1; k >= 0; --k) {
    const PassiveCoupling& c = m.passive[k];
    const Eigen::Matrix<double, 6, 1> col = J.col(c.joint);
    if (c.function == nullptr) {
      for (int i = 0; i < c.num_terms; ++i) J.col(c.source[i]) += c.coeff[i] * col;
    } else {
      std::array<double, kMaxJoints> grad{};
      c.function(q, m.num_joints, grad.data(), c.user_data);
      for (int i = 0; i < m.num_joints; ++i)
        if (i != c.joint) J.col(i) += grad[i] * col;
    }
    J.col(c.joint).setZero();
  }
}

}  // namespace hrik
