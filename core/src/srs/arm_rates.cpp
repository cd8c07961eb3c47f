#include "hrik/srs/arm_rates.h"

#include <Eigen/LU>
#include <cmath>

#include "hrik/srs/closed_form.h"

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
  // The arm angle's gradient over joints 1-4. psi = atan2(Z, Y) with
  // Y = y . es, Z = z . es in the closed form's reference frame
  // (armAngleFrame: dh = d / |d|, y = r / |r| for r = w1 - dh (dh . w1),
  // z = dh x y) is linear in its first order in (delta d, delta es):
  // delta Y = gY . delta d + y . delta es, delta Z = gZ . delta d + z . delta es,
  // with gY, gZ pulled back through y's and dh's projections once.
  const ArmAngleFrame<double> f = armAngleFrame(g, out.d);
  const Eigen::Vector3d& w1 = g.axis[0];
  const double inv_d = 1.0 / out.d.norm(), inv_r = 1.0 / f.distance, dh_w1 = f.dh.dot(w1);
  // u . delta y = pull(u) . delta dh, for delta y = Q delta r / |r|, Q = I - y y^T.
  auto through_y = [&](const Eigen::Vector3d& u) -> Eigen::Vector3d {
    const Eigen::Vector3d qu = (u - f.y * f.y.dot(u)) * inv_r;
    return -(dh_w1 * qu + qu.dot(f.dh) * w1);
  };
  // c . delta dh = pull(c) . delta d, for delta dh = (I - dh dh^T) delta d / |d|.
  auto through_dh = [&](const Eigen::Vector3d& c) -> Eigen::Vector3d { return (c - f.dh * f.dh.dot(c)) * inv_d; };
  const double Y = f.y.dot(out.es), Z = f.z.dot(out.es), inv_yz = 1.0 / (Y * Y + Z * Z);
  const Eigen::Vector3d gY = through_dh(through_y(out.es));
  const Eigen::Vector3d gZ = through_dh(through_y(out.es.cross(f.dh)) + f.y.cross(out.es));
  const Eigen::Vector3d psi_d = (Y * gZ - Z * gY) * inv_yz, psi_es = (Y * f.z - Z * f.y) * inv_yz;
  Eigen::Matrix4d m;
  for (int k = 0; k < 4; ++k) {
    m.block<3, 1>(0, k) = d_rate[k];
    m(3, k) = psi_d.dot(d_rate[k]) + psi_es.dot(es_rate[k]);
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
