#include "configurations.h"

#include <algorithm>
#include <cmath>

namespace hrik::batch {

JointVector<double> midConfiguration(const Model& m) {
  JointVector<double> q{};
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive) continue;
    const JointRange lim = jointLimits(m, j, q.data());
    q[j] = std::isfinite(lim.lower) && std::isfinite(lim.upper) ? 0.5 * (lim.lower + lim.upper) : 0.0;
  }
  applyPassiveCouplings(m, q.data());
  return q;
}

bool randomValidConfiguration(const Model& m, std::mt19937_64& rng, JointVector<double>* out) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    JointVector<double> q{};
    for (int j = 0; j < m.num_joints; ++j) {
      if (m.joints[j].passive) continue;
      const JointRange lim = jointLimits(m, j, q.data());
      q[j] = std::uniform_real_distribution<double>(std::max(lim.lower, -kPi), std::min(lim.upper, kPi))(rng);
    }
    applyPassiveCouplings(m, q.data());
    if (limitViolation(m, q.data()) == 0.0) {
      *out = q;
      return true;
    }
  }
  return false;
}

}  // namespace hrik::batch
