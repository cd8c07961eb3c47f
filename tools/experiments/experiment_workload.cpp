#include "experiment_workload.h"

#include <algorithm>

#include "experiment_options.h"
#include "hrik/model/validity.h"

namespace hrik::experiment {

namespace {

JointVector<double> uniformWithinStaticLimits(const Model& m, std::mt19937_64& rng) {
  JointVector<double> q{};
  for (int j = 0; j < m.num_joints; ++j)
    q[j] = std::uniform_real_distribution<double>(std::max(-kPi, m.joints[j].lower),
                                                  std::min(kPi, m.joints[j].upper))(rng);
  applyPassiveCouplings(m, q.data());
  return q;
}

}  // namespace

Targets tcpTargets(const Model& m, const JointVector<double>& q) {
  LinkFrames<double> f;
  forwardKinematics(m, q.data(), f.data());
  Targets t{};
  for (int a = 0; a < m.num_arms; ++a) t[a] = f[m.arms[a].tcp_link];
  return t;
}

JointVector<double> randomValidConfiguration(const Model& m, std::mt19937_64& rng) {
  for (;;) {
    const JointVector<double> q = uniformWithinStaticLimits(m, rng);
    if (limitViolation(m, q.data()) <= 0.0) return q;
  }
}

std::vector<Sample> drawSamples(const Model& m, int count, unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::vector<Sample> out;
  out.reserve(count);
  std::array<const Pose<double>*, kMaxArms> active{};
  while (static_cast<int>(out.size()) < count) {
    Sample s;
    s.q_valid = uniformWithinStaticLimits(m, rng);
    s.targets = tcpTargets(m, s.q_valid);
    for (int a = 0; a < m.num_arms; ++a) active[a] = &s.targets[a];
    if (checkValidity(m, s.q_valid.data(), active.data()).valid) out.push_back(s);
  }
  return out;
}

JointVector<double> initialGuess(const Model& m, const Sample& s, double eps_deg, std::mt19937_64& rng) {
  if (eps_deg == kNoGuess) return randomValidConfiguration(m, rng);
  const double eps = eps_deg * kPi / 180.0;
  JointVector<double> q = s.q_valid;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int j = 0; j < m.num_joints; ++j)
    if (!m.joints[j].passive) q[j] += u(rng) * eps;
  applyPassiveCouplings(m, q.data());
  return q;
}

}  // namespace hrik::experiment
