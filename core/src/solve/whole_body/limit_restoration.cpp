// A solve that continues a previous command: LM's best point reaches every
// TCP, but c2 is a penalty and the tracking rows pull against it, so LM may
// end a joint a few mrad beyond its limit where a valid continuation is that
// close. From that point: the step that changes LM's own linearised cost
// least while putting each such joint back just inside its limit, a least
// squares under equality constraints (its KKT system), for a few rounds, a
// joint put back in an earlier round kept where it was put. Each gap's
// gradient is a forward difference of the gap itself, so it holds whatever
// c2's weights (0 included) and either Jacobian. Every point is evaluated as
// LM's are; the point found is kept as the best only if it is also within
// the step bound.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "hrik/criteria/joint_limits.h"
#include "jacobian_view.h"

namespace hrik {

namespace {

double gapOf(const Model& m, int j, const JointVector<double>& q) {
  const JointRange lim = jointLimits(m, j, q.data());
  return limitGap(q[j], lim.lower, lim.upper);
}

}  // namespace

bool WholeBodyProblem::restoreLimits(double* x, int rounds) {
  // Only a continuation is worth keeping: a valid point beyond the step bound
  // is a reconfiguration, which the solver's later stages look for better
  // (with it kept, Justin's direct tracking flagged a fifth more on full-range
  // paths: docs/tracking.md).
  const whole_body::BestPoint before = best_;
  if (putBackInsideLimits(x, rounds) && best_.valid() && best_.bounded) return true;
  best_ = before;
  return false;
}

bool WholeBodyProblem::putBackInsideLimits(double* x, int rounds) {
  const Model& m = *structure_.model;
  const int n = numVariables(), rows = numResiduals();
  std::array<double, kMaxBodyResiduals> r{}, r_moved{};
  std::array<double, kMaxBodyResiduals * kMaxBodyParameters> jacobian_data{};
  std::array<int, kMaxBodyParameters> put_back{};  // no more constraints than variables
  int num_put_back = 0;
  for (int round = 0;; ++round) {
    if (!residuals(x, r.data())) return false;
    const JointVector<double>& q = point_.q;
    bool beyond = false;
    for (int j = 0; j < m.num_joints; ++j) {
      if (!(gapOf(m, j, q) < 0.0)) continue;
      beyond = true;
      if (std::find(put_back.begin(), put_back.begin() + num_put_back, j) != put_back.begin() + num_put_back) continue;
      if (num_put_back == n) return false;
      put_back[num_put_back++] = j;
    }
    if (!beyond) return true;
    if (round >= rounds) return false;
    std::fill(jacobian_data.begin(), jacobian_data.end(), 0.0);
    jacobian(x, r.data(), jacobian_data.data(), rows);
    const JacobianView J{jacobian_data.data(), rows};
    // The KKT system at full capacity: unused rows and columns are the identity.
    constexpr int K = 2 * kMaxBodyParameters;
    Eigen::Matrix<double, K, K> kkt = Eigen::Matrix<double, K, K>::Identity();
    Eigen::Matrix<double, K, 1> rhs = Eigen::Matrix<double, K, 1>::Zero();
    double largest = 0.0;
    for (int c = 0; c < n; ++c) {
      for (int d = 0; d < n; ++d) {
        double sum = 0.0;
        for (int k = 0; k < rows; ++k) sum += J(k, c) * J(k, d);
        kkt(c, d) = sum;
      }
      double g = 0.0;
      for (int k = 0; k < rows; ++k) g += J(k, c) * r[k];
      rhs(c) = -g;
      largest = std::max(largest, kkt(c, c));
    }
    for (int c = 0; c < n; ++c) kkt(c, c) += 1e-9 * (1.0 + largest);  // no step along the cost's null space
    for (int i = 0; i < num_put_back; ++i) {
      const int j = put_back[i];
      kkt(n + i, n + i) = 0.0;
      rhs(n + i) = kLimitInside - gapOf(m, j, q);
    }
    // Each gap's gradient, one evaluation per variable (the last point's q stays where it is).
    const double h = structure_.difference_step;
    for (int c = 0; c < n; ++c) {
      std::array<double, kMaxBodyParameters> moved{};
      std::copy(x, x + n, moved.begin());
      moved[c] += h;
      evaluate(moved.data(), r_moved.data(), scratch_);
      for (int i = 0; i < num_put_back; ++i) {
        const int j = put_back[i];
        kkt(n + i, c) = kkt(c, n + i) = (gapOf(m, j, scratch_.q) - gapOf(m, j, q)) / h;
      }
    }
    const Eigen::Matrix<double, K, 1> step = kkt.fullPivLu().solve(rhs);
    if (!step.allFinite()) return false;
    for (int c = 0; c < n; ++c) x[c] += step(c);
  }
}

}  // namespace hrik
