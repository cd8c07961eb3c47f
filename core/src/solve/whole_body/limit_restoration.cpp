// Tracking: LM's best point reaches every TCP, but c2 is a penalty and the
// tracking rows pull against it, so LM may end a joint a few mrad beyond its
// limit where a valid continuation is that close. From that point: the step
// that changes LM's own linearised cost least while putting each such joint
// back just inside its limit, a least squares under equality constraints
// (its KKT system), for a few rounds, a joint put back in an earlier round
// kept where it was put. The change is about as small as the violation.
// Every point is evaluated as LM's are: the best point takes the first valid
// one (BestPoint: within the limits before any cost).
#include <Eigen/LU>
#include <algorithm>

#include "hrik/criteria/joint_limits.h"
#include "jacobian_view.h"

namespace hrik {

namespace {

constexpr double kLimitInside = 1e-4;  // radians: where a joint put back is put, inside its limit

}  // namespace

bool WholeBodyProblem::restoreLimits(double* x, int rounds) {
  const Model& m = *structure_.model;
  const WholeBodyLayout& L = structure_.layout;
  const int n = numVariables(), rows = numResiduals();
  std::array<double, kMaxBodyResiduals> r{};
  std::array<double, kMaxBodyResiduals * kMaxBodyParameters> jacobian_data{};
  std::array<int, kMaxBodyParameters> put_back{};  // no more constraints than variables
  int num_put_back = 0;
  for (int round = 0;; ++round) {
    if (!residuals(x, r.data())) return false;
    const JointVector<double>& q = point_.q;
    bool beyond = false;
    for (int j = 0; j < m.num_joints; ++j) {
      const JointRange lim = jointLimits(m, j, q.data());
      if (!(limitGap(q[j], lim.lower, lim.upper) < 0.0)) continue;
      beyond = true;
      if (std::find(put_back.begin(), put_back.begin() + num_put_back, j) != put_back.begin() + num_put_back) continue;
      if (num_put_back == n) return false;
      put_back[num_put_back++] = j;
    }
    if (!beyond) return true;
    if (round == rounds) return false;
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
        double h = 0.0;
        for (int k = 0; k < rows; ++k) h += J(k, c) * J(k, d);
        kkt(c, d) = h;
      }
      double g = 0.0;
      for (int k = 0; k < rows; ++k) g += J(k, c) * r[k];
      rhs(c) = -g;
      largest = std::max(largest, kkt(c, c));
    }
    for (int c = 0; c < n; ++c) kkt(c, c) += 1e-9 * (1.0 + largest);  // no step along the cost's null space
    for (int i = 0; i < num_put_back; ++i) {
      // The gap's gradient: its c2 row's over the slope of c2 at the gap.
      const int j = put_back[i], row = n + i;
      const JointRange lim = jointLimits(m, j, q.data());
      const double gap = limitGap(q[j], lim.lower, lim.upper);
      const double slope =
          limitPenalty(gap, structure_.criteria, BeyondLimit::kSteep, limitWeight(structure_.criteria, data_.tracking))
              .slope;
      if (!(std::abs(slope) > 0.0)) return false;
      for (int c = 0; c < n; ++c) kkt(row, c) = kkt(c, row) = J(L.limit(j), c) / slope;
      kkt(row, row) = 0.0;
      rhs(row) = kLimitInside - gap;
    }
    const Eigen::Matrix<double, K, 1> step = kkt.fullPivLu().solve(rhs);
    if (!step.allFinite()) return false;
    for (int c = 0; c < n; ++c) x[c] += step(c);
  }
}

}  // namespace hrik
