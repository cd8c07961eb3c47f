// The whole-body Jacobian by forward differences (Derivatives::
// kFiniteDifferences, the comparison): a torso variable costs a full
// evaluation, an arm angle one closed form of its own arm.
#include <algorithm>

#include "jacobian_view.h"

namespace hrik {

void WholeBodyProblem::differenceJacobian(const double* x, const double* r, const JacobianView& J) {
  const whole_body::Structure& st = structure_;
  const double h = st.difference_step;
  std::array<double, kMaxBodyParameters> xp{};
  std::copy(x, x + st.variables(), xp.begin());
  std::array<double, kMaxBodyResiduals> rp{};  // evaluate() writes the model's residuals only
  // Torso variables move everything: full evaluations.
  for (int i = 0; i < st.num_torso; ++i) {
    xp[i] = x[i] + h;
    evaluate(xp.data(), rp.data(), scratch_);
    xp[i] = x[i];
    for (int k = 0; k < J.rows; ++k) J(k, i) = (rp[k] - r[k]) / h;
  }
  // An arm angle moves its own arm only: one closed form per column.
  for (int a = 0; a < st.model->num_arms; ++a) {
    if (data_.target[a] == nullptr) continue;
    const Arm& arm = st.model->arms[a];
    std::copy(r, r + J.rows, rp.begin());
    scratch_.q = point_.q;
    const Pose<double>& base = point_.frames[arm.base_link];
    const ArmSolution<double> s = solveArmAt(a, x[st.armAngleIndex(a)] + h, base);
    armResiduals(a, s, base, scratch_.q, rp.data());
    const int c = st.armAngleIndex(a);
    for (int k = 0; k < J.rows; ++k) J(k, c) = (rp[k] - r[k]) / h;
  }
}

}  // namespace hrik
