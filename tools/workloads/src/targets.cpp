#include "hrik/workloads/targets.h"

namespace hrik::workloads {

TargetSet tcpTargets(const Model& m, const JointVector<double>& q) {
  TargetSet t;
  LinkFrames<double> f;
  forwardKinematics(m, q.data(), f.data());
  for (int a = 0; a < m.num_arms; ++a) {
    t.pose[a] = f[m.arms[a].tcp_link];
    t.ptr[a] = &t.pose[a];
  }
  return t;
}

}  // namespace hrik::workloads
