#pragma once
// Rigid transforms and rotations about an axis, templated on the scalar.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "hrik/math/fast_sincos.h"
#include "hrik/math/inline.h"

namespace hrik {

template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using Mat3 = Eigen::Matrix<T, 3, 3>;

// A frame: x_parent = R * x_child + p.
template <class T>
struct Pose {
  Mat3<T> R = Mat3<T>::Identity();
  Vec3<T> p = Vec3<T>::Zero();

  static Pose Identity() { return Pose(); }
  Pose operator*(const Pose& b) const { return {R * b.R, R * b.p + p}; }
  Vec3<T> operator*(const Vec3<T>& x) const { return R * x + p; }
  Pose inverse() const {
    Mat3<T> Rt = R.transpose();
    return {Rt, -(Rt * p)};
  }
  template <class U> Pose<U> cast() const {
    return {R.template cast<U>(), p.template cast<U>()};
  }
};

// Rotation by angle (cos c, sin s) about unit axis w (Rodrigues).
template <class T, class A>
Mat3<T> rotationAbout(const Eigen::MatrixBase<A>& w, const T& c, const T& s) {
  const T one_c = T(1.0) - c;
  Mat3<T> R;
  const T x = T(w(0)), y = T(w(1)), z = T(w(2));
  R(0, 0) = c + x * x * one_c;
  R(0, 1) = x * y * one_c - z * s;
  R(0, 2) = x * z * one_c + y * s;
  R(1, 0) = y * x * one_c + z * s;
  R(1, 1) = c + y * y * one_c;
  R(1, 2) = y * z * one_c - x * s;
  R(2, 0) = z * x * one_c - y * s;
  R(2, 1) = z * y * one_c + x * s;
  R(2, 2) = c + z * z * one_c;
  return R;
}

template <class T, class A>
Mat3<T> rotationAbout(const Eigen::MatrixBase<A>& w, const T& angle) {
  T s, c;
  sinCos(angle, s, c);
  return rotationAbout<T>(w, c, s);
}

// Rotates vector v by angle (c, s) about unit axis w without forming a matrix.
// Hot in the closed forms: written out so that it inlines to ~20 flops.
template <class T, class A, class B>
HRIK_INLINE Vec3<T> rotateVector(const Eigen::MatrixBase<A>& w, const T& c, const T& s,
                                 const Eigen::MatrixBase<B>& v) {
  const T w0 = T(w(0)), w1 = T(w(1)), w2 = T(w(2));
  const T v0 = T(v(0)), v1 = T(v(1)), v2 = T(v(2));
  const T k = (w0 * v0 + w1 * v1 + w2 * v2) * (T(1.0) - c);
  return Vec3<T>(v0 * c + (w1 * v2 - w2 * v1) * s + w0 * k,
                 v1 * c + (w2 * v0 - w0 * v2) * s + w1 * k,
                 v2 * c + (w0 * v1 - w1 * v0) * s + w2 * k);
}

// Pose from URDF-style xyz and roll-pitch-yaw (fixed axes x, y, z).
inline Pose<double> poseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Pose<double> P;
  P.R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  P.p = xyz;
  return P;
}

// Angle of the rotation R_a^T R_b, robust near 0 (atan2 form).
inline double rotationDistance(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  const Eigen::Matrix3d D = Ra.transpose() * Rb;
  const Eigen::Vector3d v(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1));
  return std::atan2(0.5 * v.norm(), 0.5 * (D.trace() - 1.0));
}

}  // namespace hrik
