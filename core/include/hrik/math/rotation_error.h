#pragma once
// Orientation error as a rotation vector, and how it changes with the
// angular velocity of the frame: what a least-squares solver needs to put a
// TCP orientation goal into its residuals with an analytic Jacobian.
#include <Eigen/Geometry>
#include <cmath>

namespace hrik {

// phi = log(R * R_target^T), the rotation vector (root frame) that takes the
// target orientation to R; |phi| is rotationDistance(R, R_target). Via the
// quaternion, so it is accurate near 0 and well defined up to pi.
inline Eigen::Vector3d rotationErrorVector(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_target) {
  Eigen::Quaterniond e(R * R_target.transpose());
  if (e.w() < 0.0) e.coeffs() = -e.coeffs();  // the short way round
  const double n = e.vec().norm();
  // theta / sin(theta / 2) over the vector part; 2 / w is its limit at 0.
  const double scale = n > 1e-8 ? 2.0 * std::atan2(n, e.w()) / n : 2.0 / e.w();
  return scale * e.vec();
}

// d phi = L(phi) * omega for an angular velocity omega (root frame) of R:
// the inverse of SO(3)'s left Jacobian,
//   L = I - [phi]/2 + (1/theta^2 - cot(theta/2) / (2 theta)) [phi]^2,
// finite for every theta in [0, pi].
inline Eigen::Matrix3d rotationErrorRate(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  Eigen::Matrix3d K;
  K << 0.0, -phi.z(), phi.y(), phi.z(), 0.0, -phi.x(), -phi.y(), phi.x(), 0.0;
  // The [phi]^2 coefficient: its series 1/12 + theta^2/720 where the closed
  // form cancels.
  const double c = theta < 1e-4 ? 1.0 / 12.0 + theta * theta / 720.0
                                : 1.0 / (theta * theta) - 0.5 / (theta * std::tan(0.5 * theta));
  return Eigen::Matrix3d::Identity() - 0.5 * K + c * K * K;
}

}  // namespace hrik
