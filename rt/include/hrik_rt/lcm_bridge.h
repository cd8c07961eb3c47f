#pragma once
// The non-real-time I/O thread: receives targets, joint states and paths over
// LCM, checks them (message_checks.h) and hands them to the runtime (paths to
// the planning thread, path_planning.h); publishes
// every joint command the loop produced and, once per stats period, the
// latency statistics. Allocation and blocking happen here, never in the
// real-time threads.
#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <string>
#include <vector>

#include "hrik_rt/message_checks.h"
#include "hrik_rt/path_planning.h"
#include "hrik_rt/runtime.h"

namespace hrik_lcm {
class rt_stats_t;
}

namespace hrik::rt {

struct Channels {
  std::string targets = "HRIK_TCP_TARGETS";
  std::string path = "HRIK_TCP_PATH";
  std::string joint_state = "HRIK_JOINT_STATE";
  std::string command = "HRIK_JOINT_COMMAND";
  std::string stats = "HRIK_RT_STATS";
};

// Empty if every channel is a name LCM subscribes to exactly (1 to 63 of
// A-Z a-z 0-9 _ - /: LCM reads a subscription as a regular expression, so
// ".*" would take in every channel, the daemon's own commands too) and all
// are distinct (the daemon must not read what it publishes); else what
// is wrong, naming the channel's hrikd option.
std::string channelsProblem(const Channels& c);

// The default URL keeps every packet on this machine (ttl=0).
constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

// The receive side is sized for a burst of this many targets arriving at
// once (docs/runtime.md: how much socket buffer that takes).
constexpr int kTargetBurst = 10000;
// Paths waiting for the LCM thread at most (more at once: LCM drops them, uncounted).
constexpr int kPathBurst = 8;
// The kernel receive buffer asked for (SO_RCVBUFFORCE when root).
constexpr int kDefaultReceiveBufferBytes = 16 * 1024 * 1024;

class LcmBridge {
 public:
  // receive_buffer_bytes: the LCM socket's kernel receive buffer (0: leave it).
  // paths: where paths go to be planned (null: the path channel is not read).
  LcmBridge(Runtime& runtime, const std::string& url, const Channels& channels, const TargetChecks& checks,
            int receive_buffer_bytes = kDefaultReceiveBufferBytes, PathPlanning* paths = nullptr);
  bool good() const { return lcm_.good(); }
  // What the kernel gave the receive socket, for the start-up report.
  const std::string& socketReport() const { return socket_report_; }

  // Until `stop` is set: handle incoming packets, publish commands, publish
  // statistics every stats_period_ns.
  void run(const std::atomic<bool>& stop, std::int64_t stats_period_ns);

 private:
  static void onTargets(const lcm::ReceiveBuffer* rbuf, const std::string& channel, LcmBridge* self);
  static void onJointState(const lcm::ReceiveBuffer* rbuf, const std::string& channel, LcmBridge* self);
  static void onPath(const lcm::ReceiveBuffer* rbuf, const std::string& channel, LcmBridge* self);
  void publishCommands();
  void publishStats();
  void readSocketDrops();

  Runtime& runtime_;
  std::vector<int> sockets_before_;  // UDP sockets on the LCM port before ours was opened
  lcm::LCM lcm_;
  Channels channels_;
  TargetGate gate_;
  PathPlanning* paths_;
  std::unique_ptr<PathGate> path_gate_;  // with paths_
  PathFrame path_frame_;                 // the path being checked
  std::int64_t start_ns_;
  std::vector<int> sockets_;  // LCM's receive socket(s), found after subscribing
  std::string socket_report_;
};

// The statistics message for the runtime's current state.
void fillStats(const Runtime& runtime, std::int64_t uptime_ns, hrik_lcm::rt_stats_t& out);

}  // namespace hrik::rt
