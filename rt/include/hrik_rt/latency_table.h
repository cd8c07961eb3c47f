#pragma once
// The latency statistics as a plain-text table (printed by the daemon on exit
// and periodically in the demo).
#include <string>

namespace hrik_lcm {
class rt_stats_t;
}

namespace hrik::rt {

std::string latencyTable(const hrik_lcm::rt_stats_t& stats);
// One line: uptime, targets, solved, misses, worst IK compute.
std::string statusLine(const hrik_lcm::rt_stats_t& stats);

}  // namespace hrik::rt
