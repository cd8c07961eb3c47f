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

void encodePath(const Model& model, const Pose<double>* poses, int n, std::int64_t seq, std::int64_t utime_us,
                std::int32_t period_us, hrik_lcm::tcp_path_t& msg) {
  const int na = model.num_arms;
  msg.utime = utime_us;
  msg.seq = seq;
  msg.period_us = period_us;
  msg.num_arms = static_cast<int8_t>(na);
  msg.arm_name.resize(na);
  for (int a = 0; a < na; ++a) msg.arm_name[a] = std::string(model.arms[a].name.view());
  msg.num_targets = n;
  msg.position.assign(n, std::vector<std::vector<double>>(na, std::vector<double>(3)));
  msg.orientation.assign(n, std::vector<std::vector<double>>(na, std::vector<double>(4)));
  for (int t = 0; t < n; ++t)
    for (int a = 0; a < na; ++a) {
      const Pose<double>& p = poses[static_cast<std::size_t>(t) * na + a];
      const Eigen::Quaterniond q(p.R);
      msg.position[t][a] = {p.p.x(), p.p.y(), p.p.z()};
      msg.orientation[t][a] = {q.w(), q.x(), q.y(), q.z()};
    }
}

}  // namespace hrik::rt
