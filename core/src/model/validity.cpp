#include "hrik/model/validity.h"

#include <cmath>

namespace hrik {

bool isValidTarget(const Pose<double>& t) {
  if (!t.R.allFinite() || !t.p.allFinite()) return false;
  return (t.R.transpose() * t.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 && t.R.determinant() > 0.0;
}

bool isValidSolveInput(const Model& m, const Pose<double>* const* targets, const double* q_init,
                       const double* q_previous) {
  for (int j = 0; j < m.num_joints; ++j)
    if (!std::isfinite(q_init[j]) || (q_previous != nullptr && !std::isfinite(q_previous[j]))) return false;
  for (int a = 0; a < m.num_arms; ++a)
    if (targets[a] != nullptr && !isValidTarget(*targets[a])) return false;
  return true;
}

ValidityReport checkValidity(const Model& m, const double* q, const Pose<double>* const* targets,
                             const ValidityTolerances& tol) {
  LinkFrames<double> frames;
  return checkValidity(m, q, targets, tol, frames);
}

ValidityReport checkValidity(const Model& m, const double* q, const Pose<double>* const* targets,
                             const ValidityTolerances& tol, LinkFrames<double>& frames) {
  ValidityReport r;
  r.finite = true;
  for (int j = 0; j < m.num_joints; ++j) r.finite = r.finite && std::isfinite(q[j]);
  if (!r.finite) return r;
  // Only the chains to the active TCPs (parents come before children).
  std::array<bool, kMaxLinks> needed{};
  for (int a = 0; a < m.num_arms; ++a)
    if (targets[a] != nullptr)
      for (int l = m.arms[a].tcp_link; l > 0 && !needed[l]; l = m.links[l].parent) needed[l] = true;
  frames[0] = Pose<double>();
  for (int l = 1; l < m.num_links; ++l)
    if (needed[l]) linkFrame(m, l, q, frames.data());
  for (int a = 0; a < m.num_arms; ++a) {
    if (targets[a] == nullptr) continue;
    const Pose<double>& tcp = frames[m.arms[a].tcp_link];
    r.position_error = std::max(r.position_error, (tcp.p - targets[a]->p).norm());
    r.rotation_error = std::max(r.rotation_error, rotationDistance(tcp.R, targets[a]->R));
  }
  r.limit_violation = limitViolation(m, q);
  JointVector<double> coupled{};
  for (int j = 0; j < m.num_joints; ++j) coupled[j] = q[j];
  applyPassiveCouplings(m, coupled.data());
  for (int k = 0; k < m.num_passive; ++k) {
    const int j = m.passive[k].joint;
    r.coupling_error = std::max(r.coupling_error, std::abs(q[j] - coupled[j]));
  }
  r.valid = r.position_error <= tol.position && r.rotation_error <= tol.rotation && r.limit_violation <= tol.limits &&
            r.coupling_error <= tol.coupling;
  return r;
}

}  // namespace hrik
