#pragma once
// Smooth joint-space paths for tracking: around a valid configuration, every
// joint a sinusoid of up to 0.15 rad, 0.01 rad of phase per step, passive
// joints recoupled. Their TCPs are the targets a tracking run follows.
#include "hrik/workloads/configurations.h"

namespace hrik::workloads {

struct SmoothPath {
  const Model* model = nullptr;
  JointVector<double> centre{}, amplitude{}, phase{};
  JointVector<double> at(int step) const;
};

// The centre from validConfiguration, then amplitude and phase per joint.
SmoothPath smoothPath(const Model& m, Random& rng);

}  // namespace hrik::workloads
