#include <algorithm>
#include <cmath>

#include "hrik/workloads/configurations.h"

namespace hrik::workloads {

JointVector<double> randomConfiguration(const Model& m, Random& rng) {
  JointVector<double> q{};
  for (int j = 0; j < m.num_joints; ++j)
    q[j] = std::uniform_real_distribution<double>(std::max(-kPi, m.joints[j].lower), std::min(kPi, m.joints[j].upper))(rng);
  applyPassiveCouplings(m, q.data());
  return q;
}

bool validConfiguration(const Model& m, Random& rng, int max_draws, JointVector<double>* q) {
  for (int draw = 0; draw < max_draws; ++draw) {
    *q = randomConfiguration(m, rng);
    if (limitViolation(m, q->data()) <= 0.0) return true;
  }
  return false;
}

JointVector<double> validConfiguration(const Model& m, Random& rng) {
  JointVector<double> q;
  while (!validConfiguration(m, rng, 1, &q)) {
  }
  return q;
}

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

JointVector<double> nearbyGuess(const Model& m, const JointVector<double>& q, double eps, Random& rng) {
  JointVector<double> guess = q;
  for (int j = 0; j < m.num_joints; ++j) guess[j] += std::uniform_real_distribution<double>(-eps, eps)(rng);
  return guess;
}

JointVector<double> perturbedActiveJoints(const Model& m, const JointVector<double>& q, double eps, Random& rng) {
  JointVector<double> guess = q;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int j = 0; j < m.num_joints; ++j)
    if (!m.joints[j].passive) guess[j] += u(rng) * eps;
  applyPassiveCouplings(m, guess.data());
  return guess;
}

void randomWalkStep(const Model& m, double step, Random& rng, JointVector<double>& q, int max_tries) {
  for (int tries = 0; tries < max_tries; ++tries) {
    JointVector<double> next = q;
    for (int j = 0; j < m.num_joints; ++j) next[j] += std::uniform_real_distribution<double>(-step, step)(rng);
    applyPassiveCouplings(m, next.data());
    if (limitViolation(m, next.data()) <= 0) {
      q = next;
      return;
    }
  }
}

}  // namespace hrik::workloads
