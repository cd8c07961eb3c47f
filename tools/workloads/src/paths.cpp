#include <cmath>

#include "hrik/workloads/paths.h"

namespace hrik::workloads {

JointVector<double> SmoothPath::at(int step) const {
  JointVector<double> q = centre;
  for (int j = 0; j < model->num_joints; ++j) q[j] += amplitude[j] * std::sin(0.01 * step + phase[j]);
  applyPassiveCouplings(*model, q.data());
  return q;
}

SmoothPath smoothPath(const Model& m, Random& rng) {
  SmoothPath p;
  p.model = &m;
  p.centre = validConfiguration(m, rng);
  for (int j = 0; j < m.num_joints; ++j) {
    p.amplitude[j] = std::uniform_real_distribution<double>(0.0, 0.15)(rng);
    p.phase[j] = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
  }
  return p;
}

}  // namespace hrik::workloads
