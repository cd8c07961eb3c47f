#include "hrik_rt/lcm_bridge.h"

#include <iterator>
#include <utility>

#include "hrik_lcm/joint_command_t.hpp"
#include "hrik_lcm/rt_stats_t.hpp"
#include "hrik_rt/clock.h"
#include "hrik_rt/socket_stats.h"

namespace hrik::rt {

std::string channelsProblem(const Channels& c) {
  constexpr std::size_t kMaxChannelLength = 63;  // LCM's
  const std::pair<const char*, const std::string*> named[] = {
      {"--targets-channel", &c.targets}, {"--path-channel", &c.path}, {"--joint-state-channel", &c.joint_state},
      {"--command-channel", &c.command}, {"--stats-channel", &c.stats}};
  constexpr std::size_t kNamed = std::size(named);
  for (const auto& [what, name] : named) {
    if (name->empty() || name->size() > kMaxChannelLength)
      return std::string(what) + " '" + *name + "': must be 1 to 63 characters";
    for (const char ch : *name) {
      const bool plain = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
                         ch == '_' || ch == '-' || ch == '/';
      if (!plain)
        return std::string(what) + " '" + *name + "': only letters, digits, '_', '-' and '/' (LCM reads a " +
               "subscription as a pattern)";
    }
  }
  for (std::size_t i = 0; i < kNamed; ++i)
    for (std::size_t k = i + 1; k < kNamed; ++k)
      if (*named[i].second == *named[k].second)
        return std::string(named[i].first) + " and " + named[k].first + " are both '" + *named[i].second +
               "': each channel must have its own name";
  return {};
}

LcmBridge::LcmBridge(Runtime& runtime, const std::string& url, const Channels& channels, const TargetChecks& checks,
                     int receive_buffer_bytes, PathPlanning* paths)
    : runtime_(runtime),
      sockets_before_(udpSocketsOnPort(lcmUrlPort(url))),
      lcm_(url),
      channels_(channels),
      gate_(runtime.model(), checks),
      paths_(paths),
      start_ns_(monotonicNs()) {
  if (!lcm_.good()) return;
  if (paths_ != nullptr) {
    path_gate_ = std::make_unique<PathGate>(runtime.model(), checks, paths_->capacity(), runtime.ikPeriodNs() / 1000);
    path_frame_.reserve(runtime.model(), paths_->capacity());
    // Paths come one at a time: a queue of a few (LCM's own drop beyond it
    // is not counted) keeps a burst of large ones from piling up in memory.
    lcm_.subscribeFunction(channels_.path, &LcmBridge::onPath, this)->setQueueCapacity(kPathBurst);
  }
  // LCM drops a message silently when its subscription's queue is full (30
  // by default): room for a whole burst, so that only the kernel drops, and
  // is counted.
  lcm_.subscribeFunction(channels_.targets, &LcmBridge::onTargets, this)->setQueueCapacity(kTargetBurst);
  lcm_.subscribeFunction(channels_.joint_state, &LcmBridge::onJointState, this)->setQueueCapacity(kTargetBurst);
  // The receive socket exists once something is subscribed; ours are the
  // process's UDP sockets on the URL's port that were not there before.
  lcm_.getFileno();
  for (int fd : udpSocketsOnPort(lcmUrlPort(url))) {
    bool known = false;
    for (int b : sockets_before_) known = known || b == fd;
    if (!known) sockets_.push_back(fd);
  }
  if (sockets_.size() != 1) {
    socket_report_ = "LCM receive socket: not found (" + std::to_string(sockets_.size()) +
                     " candidates): socket_drops stays 0";
    sockets_.clear();
    return;
  }
  socket_report_ = "LCM receive socket: " + (receive_buffer_bytes > 0 ? setReceiveBuffer(sockets_[0], receive_buffer_bytes)
                                                                       : std::string("buffer left as it is"));
}

void LcmBridge::readSocketDrops() {
  std::int64_t drops = 0;
  for (int fd : sockets_) {
    SocketStats s;
    if (readSocketStats(fd, &s)) drops += s.drops;
  }
  if (!sockets_.empty()) runtime_.stats().counters.set(Counter::kSocketDrops, drops);
}

void LcmBridge::onTargets(const lcm::ReceiveBuffer* rbuf, const std::string&, LcmBridge* b) {
  const std::int64_t arrival_ns = monotonicNs();
  const std::int64_t now_us = realtimeUs();
  Counters& c = b->runtime_.stats().counters;
  c.bump(Counter::kTargetsReceived);
  TargetFrame& slot = b->runtime_.targetInput().writeSlot();
  TargetStatus reason = TargetStatus::kNoTarget;
  if (!b->gate_.admit(rbuf->data, static_cast<int>(rbuf->data_size), now_us, arrival_ns, &slot, &reason)) {
    c.bump(counterFor(reason));
    return;
  }
  b->runtime_.stats().transport.record((now_us - slot.utime_us) * 1000);
  c.bump(Counter::kTargetsAccepted);
  if (b->gate_.lastSeqGap() > 0) c.add(Counter::kTargetSeqGaps, b->gate_.lastSeqGap());
  b->runtime_.targetInput().publish();
}

void LcmBridge::onPath(const lcm::ReceiveBuffer* rbuf, const std::string&, LcmBridge* b) {
  Counters& c = b->runtime_.stats().counters;
  c.bump(Counter::kPathsReceived);
  TargetStatus reason = TargetStatus::kNoTarget;
  if (!b->path_gate_->admit(rbuf->data, static_cast<int>(rbuf->data_size), realtimeUs(), monotonicNs(),
                            &b->path_frame_, &reason)) {
    c.bump(counterFor(reason));
    return;
  }
  c.bump(Counter::kPathsAccepted);
  b->paths_->submit(b->path_frame_);
}

void LcmBridge::onJointState(const lcm::ReceiveBuffer* rbuf, const std::string&, LcmBridge* b) {
  Counters& c = b->runtime_.stats().counters;
  c.bump(Counter::kJointStatesReceived);
  JointStateFrame& slot = b->runtime_.jointStateInput().writeSlot();
  switch (admitJointState(b->runtime_.model(), rbuf->data, static_cast<int>(rbuf->data_size), realtimeUs(),
                          b->gate_.checks().max_age_us, monotonicNs(), &slot)) {
    case JointStateVerdict::kAccepted:
      c.bump(Counter::kJointStatesAccepted);
      b->runtime_.jointStateInput().publish();
      return;
    case JointStateVerdict::kRejected: c.bump(Counter::kJointStatesRejected); return;
    case JointStateVerdict::kOutOfLimits: c.bump(Counter::kJointStatesOutOfLimits); return;
    case JointStateVerdict::kStale: c.bump(Counter::kJointStatesStale); return;
  }
}

void LcmBridge::publishCommands() {
  const Model& m = runtime_.model();
  hrik_lcm::joint_command_t msg;
  msg.num_joints = static_cast<int16_t>(m.num_joints);
  msg.joint_name.resize(m.num_joints);
  msg.joint_position.resize(m.num_joints);
  msg.joint_velocity.resize(m.num_joints);
  for (int j = 0; j < m.num_joints; ++j) msg.joint_name[j] = std::string(m.joints[j].name.view());
  CommandFrame c;
  while (runtime_.popCommand(c)) {
    msg.utime = c.utime_us;
    msg.tick = c.tick;
    for (int j = 0; j < m.num_joints; ++j) msg.joint_position[j] = c.q[j], msg.joint_velocity[j] = c.v[j];
    msg.target_seq = c.target_seq;
    msg.target_utime = c.target_utime_us;
    msg.path_row = c.path_row;
    msg.status = static_cast<int8_t>(c.status);
    msg.holding = c.holding;
    msg.reconfiguring = c.reconfiguring;
    msg.iterations = static_cast<int16_t>(c.iterations);
    msg.restarts = static_cast<int16_t>(c.restarts);
    msg.solve_time_us = c.solve_time_us;
    msg.tcp_position_error = c.position_error;
    msg.tcp_rotation_error = c.rotation_error;
    if (lcm_.publish(channels_.command, &msg) == 0) runtime_.stats().counters.bump(Counter::kCommandsPublished);
  }
}

namespace {

void fillHistogram(const char* name, const LatencyHistogram& h, hrik_lcm::latency_histogram_t& out) {
  const LatencySummary s = h.summary();
  out.name = name;
  out.count = s.count;
  out.min_us = s.min_us, out.mean_us = s.mean_us, out.p50_us = s.p50_us;
  out.p99_us = s.p99_us, out.p999_us = s.p999_us, out.max_us = s.max_us;
  out.budget_us = s.budget_us;
  out.deadline_misses = s.deadline_misses;
  out.bucket_upper_us.clear();
  out.bucket_count.clear();
  for (int i = 0; i < kHistogramBuckets; ++i) {
    const std::int64_t n = h.bucketCount(i);
    if (n == 0) continue;
    out.bucket_upper_us.push_back(bucketUpperNs(i) * 1e-3);
    out.bucket_count.push_back(n);
  }
  out.num_buckets = static_cast<int16_t>(out.bucket_count.size());
}

}  // namespace

void fillStats(const Runtime& runtime, std::int64_t uptime_ns, hrik_lcm::rt_stats_t& out) {
  const Runtime& r = runtime;
  const RtStats& s = r.stats();
  out.utime = realtimeUs();
  out.uptime_s = uptime_ns * 1e-9;
  out.realtime_scheduling = r.realtimeScheduling();
  out.memory_locked = r.memoryLocked();
  out.holding = r.holding();
  const std::pair<const char*, const LatencyHistogram*> histograms[] = {
      {"loop_jitter", &s.loop_jitter}, {"loop_compute", &s.loop_compute}, {"ik_jitter", &s.ik_jitter},
      {"ik_compute", &s.ik_compute},   {"end_to_end", &s.end_to_end},     {"transport", &s.transport}};
  out.histogram.resize(std::size(histograms));
  for (std::size_t i = 0; i < std::size(histograms); ++i)
    fillHistogram(histograms[i].first, *histograms[i].second, out.histogram[i]);
  out.num_histograms = static_cast<int8_t>(out.histogram.size());
  out.counter_name.clear();
  out.counter_value.clear();
  for (int i = 0; i < static_cast<int>(Counter::kCount); ++i) {
    out.counter_name.push_back(counterName(static_cast<Counter>(i)));
    out.counter_value.push_back(s.counters.get(static_cast<Counter>(i)));
  }
  out.num_counters = static_cast<int8_t>(out.counter_name.size());
}

void LcmBridge::publishStats() {
  readSocketDrops();
  hrik_lcm::rt_stats_t msg;
  fillStats(runtime_, monotonicNs() - start_ns_, msg);
  lcm_.publish(channels_.stats, &msg);
}

void LcmBridge::run(const std::atomic<bool>& stop, std::int64_t stats_period_ns) {
  std::int64_t next_stats = monotonicNs() + stats_period_ns;
  while (!stop.load()) {
    lcm_.handleTimeout(1);
    publishCommands();
    if (monotonicNs() >= next_stats) {
      publishStats();
      next_stats += stats_period_ns;
    }
  }
  publishCommands();
  publishStats();
}

}  // namespace hrik::rt
