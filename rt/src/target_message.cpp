#include "hrik_rt/target_message.h"

#include <Eigen/Geometry>
#include <string>

namespace hrik::rt {

void encodeTargets(const Model& model, const Pose<double>* poses, const bool* active, std::int64_t seq,
                   std::int64_t utime_us, hrik_lcm::tcp_targets_t& msg) {
  const int n = model.num_arms;
  msg.utime = utime_us;
  msg.seq = seq;
  msg.num_arms = static_cast<int8_t>(n);
  msg.arm_name.resize(n);
  msg.active.resize(n);
  msg.position.resize(n);
  msg.orientation.resize(n);
  for (int a = 0; a < n; ++a) {
    msg.arm_name[a] = std::string(model.arms[a].name.view());
    msg.active[a] = active == nullptr || active[a];
    const Eigen::Quaterniond q(poses[a].R);
    msg.position[a] = {poses[a].p.x(), poses[a].p.y(), poses[a].p.z()};
    msg.orientation[a] = {q.w(), q.x(), q.y(), q.z()};
  }
  msg.max_iterations = 0;
  msg.restarts = 0;
}

}  // namespace hrik::rt
