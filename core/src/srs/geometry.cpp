#include "hrik/srs/geometry.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace hrik {

namespace {
Eigen::Vector3d anyNormal(const Eigen::Vector3d& w) {
  const Eigen::Vector3d t = std::abs(w.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return w.cross(t).normalized();
}
}  // namespace

void completeSrsGeometry(SrsGeometry& g) {
  g.e = g.elbow - g.shoulder;
  g.u = g.wrist - g.elbow;
  const Eigen::Vector3d& w = g.axis[3];
  const double we = w.dot(g.e), wu = w.dot(g.u);
  g.reach_k0 = g.e.squaredNorm() + g.u.squaredNorm() + 2.0 * we * wu;
  g.reach_kc = 2.0 * (g.e.dot(g.u) - we * wu);
  g.reach_ks = 2.0 * g.e.dot(w.cross(g.u));
  const double amp = std::hypot(g.reach_kc, g.reach_ks);
  g.max_reach = std::sqrt(g.reach_k0 + amp);
  g.min_reach = std::sqrt(std::max(0.0, g.reach_k0 - amp));
  g.reach_amp = amp;
  g.inv_reach_amp = amp > 0.0 ? 1.0 / amp : 0.0;
  g.reach_phase = std::atan2(g.reach_ks, g.reach_kc);
  g.reach_phase_cos = std::cos(g.reach_phase);
  g.reach_phase_sin = std::sin(g.reach_phase);
  g.wrist_in_tcp = g.tcp0.inverse() * g.wrist;
  g.normal3 = anyNormal(g.axis[2]);
  g.normal7 = anyNormal(g.axis[6]);
  g.axis7_in_tcp = g.tcp0.R.transpose() * g.axis[6];
  g.normal7_in_tcp = g.tcp0.R.transpose() * g.normal7;
  g.shoulder_circle = twoAnglesCircle<double>(g.axis[0], g.axis[1], g.axis[2]);
  g.wrist_circle = twoAnglesCircle<double>(g.axis[4], g.axis[5], g.axis[6]);
}

LineMeeting meetingPoint(const Eigen::Vector3d* points, const Eigen::Vector3d* dirs, int n) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - dirs[i] * dirs[i].transpose();
    A += P;
    b += P * points[i];
  }
  LineMeeting m;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  m.well_defined = eig.eigenvalues().minCoeff() > 1e-6;
  m.point = m.well_defined ? Eigen::Vector3d(A.ldlt().solve(b)) : points[0];
  m.max_distance = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r = m.point - points[i];
    m.max_distance = std::max(m.max_distance, (r - dirs[i] * dirs[i].dot(r)).norm());
  }
  return m;
}

}  // namespace hrik
