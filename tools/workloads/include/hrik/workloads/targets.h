#pragma once
// TCP targets as the solvers take them: poses and the pointer array
// (nullptr: that arm is inactive and holds its joints).
#include <array>

#include "hrik/model/kinematics.h"

namespace hrik::workloads {

struct TargetSet {
  std::array<Pose<double>, kMaxArms> pose{};
  std::array<const Pose<double>*, kMaxArms> ptr{};

  TargetSet() = default;
  // A copy points into its own poses (and keeps the inactive arms inactive).
  TargetSet(const TargetSet& other) { *this = other; }
  TargetSet& operator=(const TargetSet& other) {
    pose = other.pose;
    for (int a = 0; a < kMaxArms; ++a) ptr[a] = other.ptr[a] != nullptr ? &pose[a] : nullptr;
    return *this;
  }
};

// Every arm's TCP at q (forward kinematics), all arms active.
TargetSet tcpTargets(const Model& m, const JointVector<double>& q);

}  // namespace hrik::workloads
