#include "hrik/arm_rates.h"

#include <ceres/jet.h>

#include <Eigen/LU>
#include <cmath>

#include "hrik/srs_closed_form.h"

namespace hrik {

namespace {

// |det| over the product of the column norms (Hadamard's ratio): 1 for
// orthogonal columns, 0 for dependent ones, whatever their units.
template <int N>
double independence(const Eigen::Matrix<double, N, N>& m) {
  double norms = 1.0;
  for (int k = 0; k < N; ++k) norms *= m.col(k).norm();
  return norms > 0.0 ? std::abs(m.determinant()) / norms : 0.0;
}

}  // namespace

bool prepareArmRates(const SrsGeometry& g, const double* q, ArmRates& out, double min_sine) {
  double c[kArmJoints], s[kArmJoints];
  for (int k = 0; k < kArmJoints; ++k) sinCos(q[k], s[k], c[k]);
  return prepareArmRates(g, c, s, out, min_sine);
}

bool prepareArmRates(const SrsGeometry& g, const double* c, const double* s, ArmRates& out, double min_sine) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d shoulder;
  for (int k = 0; k < kArmJoints; ++k) {
    out.omega[k] = R * g.axis[k];
    if (k == kArmJoints - 1) break;  // joint 7 turns no axis
    R = R * rotationAbout<double>(g.axis[k], c[k], s[k]);
    if (k == 2) shoulder = R;
  }
  out.es = shoulder * g.e;
  out.d = shoulder * (g.e + rotateVector<double>(g.axis[3], c[3], s[3], g.u));
  // How the wrist centre (relative to the shoulder) and the elbow point move
  // with joints 1-4: joints 1-3 turn both about the shoulder, joint 4 turns
  // the forearm about the elbow axis.
  Eigen::Vector3d d_rate[4], es_rate[4];
  for (int k = 0; k < 3; ++k) d_rate[k] = out.omega[k].cross(out.d), es_rate[k] = out.omega[k].cross(out.es);
  d_rate[3] = out.omega[3].cross(out.d - out.es), es_rate[3].setZero();
  // The arm angle's gradient over joints 1-4, forward mode through the same
  // frame the closed form uses (armAngleFrame), seeded with those rates.
  using J4 = ceres::Jet<double, 4>;
  Vec3<J4> dj, esj;
  for (int i = 0; i < 3; ++i) {
    dj(i) = J4(out.d(i));
    esj(i) = J4(out.es(i));
    for (int k = 0; k < 4; ++k) dj(i).v(k) = d_rate[k](i), esj(i).v(k) = es_rate[k](i);
  }
  const ArmAngleFrame<J4> f = armAngleFrame(g, dj);
  const J4 psi = atan2(f.z.dot(esj), f.y.dot(esj));
  Eigen::Matrix4d m;
  for (int k = 0; k < 4; ++k) {
    m.block<3, 1>(0, k) = d_rate[k];
    m(3, k) = psi.v(k);
  }
  Eigen::Matrix3d wrist;
  wrist << out.omega[4], out.omega[5], out.omega[6];
  if (!(independence<4>(m) >= min_sine) || !(independence<3>(wrist) >= min_sine)) return false;  // also NaN
  out.position_inverse = m.inverse();
  out.wrist_inverse = wrist.inverse();
  return true;
}

void armJointRates(const ArmRates& r, const Eigen::Vector3d& wrist_velocity, const Eigen::Vector3d& angular_velocity,
                   double psi_rate, double* dq) {
  const Eigen::Vector4d upper = r.position_inverse * Eigen::Vector4d(wrist_velocity(0), wrist_velocity(1),
                                                                     wrist_velocity(2), psi_rate);
  Eigen::Vector3d rest = angular_velocity;
  for (int k = 0; k < 4; ++k) rest -= r.omega[k] * upper(k), dq[k] = upper(k);
  const Eigen::Vector3d lower = r.wrist_inverse * rest;
  for (int k = 0; k < 3; ++k) dq[4 + k] = lower(k);
}

}  // namespace hrik
