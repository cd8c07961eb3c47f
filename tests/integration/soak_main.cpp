// The soak and fault test: hrikd and hrik_target_sender as processes, for
// --seconds, with faults at random times (fixed --seed):
//   - smooth targets (the tray demo, or a slow random walk) from the sender,
//     mixed with hostile packets of every kind (malformed, foreign, NaN, bad
//     quaternion, unknown arm, stale, out-of-order replays, joint states
//     beyond the limits or malformed);
//   - the sender killed (SIGKILL) and restarted, sometimes after long enough
//     for the watchdog to stop the command;
//   - CLOCK_REALTIME stepped forwards and backwards as NTP does, for both
//     processes at once (an offset file both read: --clock-offset-file);
//   - hrikd killed (SIGKILL) and restarted.
// Every command received is checked: finite, within every position limit,
// the passive coupling exact, within the velocity and acceleration limits,
// at rest 600 loop steps after the watchdog tripped, at the start
// configuration and at rest until the new daemon answers a target sent
// after it started; no hostile target is ever answered. Every stats message
// is checked: the counters add up; at the end of each daemon's life the
// hostile packets are all counted, each under its own reason, and the
// sequence gaps are accounted for. Targets are answered again, some of those
// sent after each clock step. Exit 0 when nothing was violated.
//   tools/in_private_network.sh build/tests/hrik_soak --seconds 600 [--seed S]
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "hrik/model/kinematics.h"
#include "hrik_lcm/joint_command_t.hpp"
#include "hrik_lcm/joint_state_t.hpp"
#include "hrik_lcm/rt_stats_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/clock.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/joint_interpolator.h"
#include "hrik_rt/wire_messages.h"
#include "hrik/loader/model_loader.h"
#include "main_guard.h"
#include "options.h"
#include "process_support.h"

namespace hrik {
namespace {

using rt::monotonicNs;
constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";
constexpr std::int64_t kHostileSeq = 1000000000000;  // hostile packets' seq numbers start here
constexpr double kDt = 1e-3;

std::int64_t seconds(double s) { return static_cast<std::int64_t>(s * 1e9); }

template <class M>
std::vector<unsigned char> bytes(const M& m) {
  std::vector<unsigned char> b(m.getEncodedSize());
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

enum Kind { kMalformed, kForeign, kInvalidNumber, kInvalidQuaternion, kUnknownArm, kStale, kOutOfOrder,
            kStateOutOfLimits, kStateMalformed, kKinds };
const char* kKindCounter[kKinds] = {"malformed", "foreign", "invalid_number", "invalid_quaternion", "unknown_arm",
                                    "stale", "out_of_order", "joint_states_out_of_limits", "joint_states_rejected"};

// What the listener thread sees and checks; shared with the orchestrator under mu.
struct Observed {
  std::mutex mu;
  long commands = 0, violations = 0, stats_messages = 0;
  std::vector<std::string> first_violations;
  // The current daemon's life.
  int generation = 0;
  std::int64_t generation_start_ns = 0;
  bool have_prev = false;
  hrik_lcm::joint_command_t prev;
  long holding_commands = 0;  // received since the watchdog tripped (each one loop step)
  hrik_lcm::joint_command_t at_trip;  // the last command before it tripped
  bool answered_any = false;
  std::int64_t newest_answered_capture_ns = 0;  // when the newest target answered was captured
  hrik_lcm::rt_stats_t last_stats;
  int stats_in_generation = 0;
  // Sender packets by seq: when last captured (monotonic); the newest one.
  std::map<std::int64_t, std::int64_t> captured_ns;
  std::vector<unsigned char> newest_sender_packet;
  std::int64_t newest_sender_ns = 0;
};

class Soak {
 public:
  Soak(const Model& m, const std::string& dir) : m_(m), dir_(dir), limits_(m, rt::InterpolatorOptions{}), lcm_(kUrl) {
    rt::JointInterpolator start(m, rt::InterpolatorOptions{});
    start.reset(rt::TrayDemo(m).home().data());
    start_ = start.position();
    offset_file_ = dir_ + "/clock_offset_us";
    writeOffset(0);
    lcm_.subscribeFunction("HRIK_JOINT_COMMAND", &Soak::onRaw, this);
    lcm_.subscribeFunction("HRIK_RT_STATS", &Soak::onRaw, this);
    lcm_.subscribeFunction("HRIK_TCP_TARGETS", &Soak::onRaw, this);
    thread_ = std::thread([this] {
      while (!stop_) lcm_.handleTimeout(10);
    });
  }
  ~Soak() {
    stop_ = true;
    thread_.join();
  }
  bool good() { return lcm_.good(); }
  Observed& seen() { return seen_; }
  lcm::LCM& lcm() { return lcm_; }

  void violation(const std::string& what) {  // under seen_.mu
    ++seen_.violations;
    if (seen_.first_violations.size() < 20) seen_.first_violations.push_back(what);
  }

  void writeOffset(std::int64_t us) {
    const std::string tmp = offset_file_ + ".tmp";
    std::ofstream(tmp) << us << "\n";
    std::rename(tmp.c_str(), offset_file_.c_str());  // whole, never half-written
    rt::g_realtime_offset_us.store(us);              // this process's clock too
  }
  const std::string& offsetFile() const { return offset_file_; }

 private:
  static void onRaw(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Soak* self) {
    const int size = static_cast<int>(rbuf->data_size);
    std::lock_guard<std::mutex> l(self->seen_.mu);
    if (channel == "HRIK_JOINT_COMMAND") {
      hrik_lcm::joint_command_t c;
      if (c.decode(rbuf->data, 0, size) != size) return self->violation("an undecodable command");
      self->checkCommand(c);
    } else if (channel == "HRIK_RT_STATS") {
      hrik_lcm::rt_stats_t s;
      if (s.decode(rbuf->data, 0, size) != size) return self->violation("undecodable stats");
      self->checkStats(s);
    } else {
      // The sender's packets, and our own hostile ones: never into lcm-gen's decoder.
      rt::TcpTargetsWire t;
      if (rt::decodeTcpTargets(rbuf->data, size, &t) != rt::WireResult::kOk || t.seq >= kHostileSeq || t.seq < 0) return;
      const std::int64_t now = monotonicNs();
      self->seen_.captured_ns[t.seq] = now;
      self->seen_.newest_sender_packet.assign(static_cast<const unsigned char*>(rbuf->data),
                                              static_cast<const unsigned char*>(rbuf->data) + size);
      self->seen_.newest_sender_ns = now;
    }
  }

  void checkCommand(const hrik_lcm::joint_command_t& c) {
    Observed& s = seen_;
    ++s.commands;
    char where[96];
    std::snprintf(where, sizeof where, "generation %d tick %lld: ", s.generation, static_cast<long long>(c.tick));
    const std::string at = where;
    if (s.have_prev && c.tick <= s.prev.tick) {
      // Only a new daemon starts its ticks again; the orchestrator says when.
      if (c.tick < s.prev.tick) return violation(at + "ticks went back without a daemon restart");
      return violation(at + "a tick twice");
    }
    if (c.num_joints != m_.num_joints) return violation(at + "wrong joint count");
    JointVector<double> q{}, v{};
    for (int j = 0; j < m_.num_joints; ++j) {
      if (c.joint_name[j] != m_.joints[j].name.view()) return violation(at + "joint names");
      q[j] = c.joint_position[j], v[j] = c.joint_velocity[j];
      if (!std::isfinite(q[j]) || !std::isfinite(v[j])) return violation(at + "not finite");
    }
    if (limitViolation(m_, q.data()) > 0.0) violation(at + "a position limit broken");
    JointVector<double> coupled = q;
    applyPassiveCouplings(m_, coupled.data());
    if (coupled != q) violation(at + "the passive coupling broken");
    for (int j = 0; j < m_.num_joints; ++j) {
      if (std::abs(v[j]) > limits_.velocityLimit(j) * (1 + 1e-9))
        violation(at + "velocity limit, joint " + std::to_string(j));
    }
    if (s.have_prev) {
      // Commands the listener missed: one step per tick at most (an overrun skips ticks, not steps).
      const double ticks = static_cast<double>(c.tick - s.prev.tick);
      for (int j = 0; j < m_.num_joints; ++j) {
        const double a = m_.joints[j].passive ? rt::InterpolatorOptions{}.acceleration : limits_.accelerationLimit(j);
        if (std::abs(v[j] - s.prev.joint_velocity[j]) > a * kDt * ticks * (1 + 1e-6) + 1e-12)
          violation(at + "acceleration limit, joint " + std::to_string(j));
        if (std::abs(q[j] - s.prev.joint_position[j]) > limits_.velocityLimit(j) * kDt * ticks * (1 + 1e-9))
          violation(at + "moved faster than the velocity limit, joint " + std::to_string(j));
      }
    }
    // Before the new daemon answers a target: the start configuration, at rest.
    if (c.target_seq < 0) {
      if (q != start_ || v != JointVector<double>{}) violation(at + "moved before any target");
      if (c.status != hrik_lcm::joint_command_t::STATUS_NO_TARGET) violation(at + "a status before any target");
    } else {
      if (c.target_seq >= kHostileSeq) violation(at + "a hostile target answered");
      if (!s.answered_any) {
        // The first target a daemon answers was sent after it started.
        const auto it = s.captured_ns.find(c.target_seq);
        if (it == s.captured_ns.end() || it->second < s.generation_start_ns)
          violation(at + "the first answer is to a target from before the daemon started");
        s.answered_any = true;
      }
      if (!s.have_prev || c.target_seq != s.prev.target_seq) {
        const auto it = s.captured_ns.find(c.target_seq);
        if (it != s.captured_ns.end()) s.newest_answered_capture_ns = std::max(s.newest_answered_capture_ns, it->second);
      }
    }
    // The watchdog: 600 loop steps after it tripped (more than any joint
    // needs to brake from full speed; counted in commands, each one step, so
    // a slow machine cannot fake it), the command is at rest.
    // And from the trip on, no joint goes further than braking from its
    // velocity then takes it (it does not go on to its goal).
    if (c.holding) {
      if (s.holding_commands++ == 0 && s.have_prev) s.at_trip = s.prev;
      if (s.holding_commands > 600 && v != JointVector<double>{})
        violation(at + "still moving 600 steps after the watchdog tripped");
      if (!s.at_trip.joint_position.empty()) {
        for (int j = 0; j < m_.num_joints; ++j) {
          if (m_.joints[j].passive) continue;
          const double v0 = std::abs(s.at_trip.joint_velocity[j]), a = limits_.accelerationLimit(j);
          if (std::abs(q[j] - s.at_trip.joint_position[j]) > v0 * v0 / (2 * a) + 2 * v0 * kDt + 1e-9)
            violation(at + "went on after the watchdog tripped, joint " + std::to_string(j));
        }
      }
    } else {
      s.at_trip = hrik_lcm::joint_command_t();
      s.holding_commands = 0;
    }
    s.prev = c;
    s.have_prev = true;
  }

  void checkStats(const hrik_lcm::rt_stats_t& st) {
    Observed& s = seen_;
    ++s.stats_messages;
    std::map<std::string, std::int64_t> c;
    for (int i = 0; i < st.num_counters; ++i) c[st.counter_name[i]] = st.counter_value[i];
    const std::string at = "generation " + std::to_string(s.generation) + " stats: ";
    const std::int64_t rejected = c["invalid_number"] + c["invalid_quaternion"] + c["unknown_arm"] + c["stale"] +
                                  c["out_of_order"] + c["malformed"] + c["foreign"];
    // The rejection counters count the targets' and the paths' alike.
    if (c["targets_received"] + c["paths_received"] !=
        c["targets_accepted"] + c["paths_accepted"] + rejected + c["paths_unplayable"])
      violation(at + "targets and paths received != accepted + rejected");
    if (c["joint_states_received"] !=
        c["joint_states_accepted"] + c["joint_states_rejected"] + c["joint_states_out_of_limits"] +
            c["joint_states_stale"])
      violation(at + "joint states received != accepted + rejected + out of limits + stale");
    if (c["solved"] + c["unreachable"] > c["targets_accepted"]) violation(at + "more solves than accepted targets");
    s.last_stats = st;
    ++s.stats_in_generation;
  }

  const Model& m_;
  std::string dir_, offset_file_;
  rt::JointInterpolator limits_;
  JointVector<double> start_{};
  lcm::LCM lcm_;
  Observed seen_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::int64_t counter(const hrik_lcm::rt_stats_t& s, const char* name) {
  for (int i = 0; i < s.num_counters; ++i)
    if (s.counter_name[i] == name) return s.counter_value[i];
  return -1;
}

int run(int argc, char** argv) {
  double duration = 120;
  std::uint64_t seed = 1;
  std::string dir = "/tmp/hrik_soak";
  tools::Options p("hrik_soak", "usage: hrik_soak [--seconds S] [--seed N] [--dir DIR] (inside tools/in_private_network.sh)\n");
  p.number("--seconds", &duration, 10, 86400);
  p.unsignedInteger("--seed", &seed);
  p.text("--dir", &dir);
  p.parse(argc, argv);
  std::system(("mkdir -p '" + dir + "'").c_str());

  LoadError err;
  const auto model = loadModel(std::string(HRIK_MODEL_DIR) + "/justin.yaml", &err);
  if (!model) return std::fprintf(stderr, "%s\n", err.what().c_str()), 2;
  const Model& m = *model;
  Soak soak(m, dir);
  if (!soak.good()) return std::fprintf(stderr, "hrik_soak: no LCM (run inside tools/in_private_network.sh)\n"), 2;
  Observed& seen = soak.seen();
  std::mt19937_64 rng(seed);
  const auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };

  // --- the processes
  pid_t daemon = -1, sender = -1;
  int generations = 0, sender_runs = 0, daemon_kills = 0, clock_steps = 0, watchdog_stops = 0;
  long checks_failed = 0;
  std::vector<std::string> failures;
  const auto fail = [&](const std::string& what) {
    ++checks_failed;
    if (failures.size() < 20) failures.push_back(what);
  };
  const auto startDaemon = [&] {
    {
      std::lock_guard<std::mutex> l(seen.mu);
      ++seen.generation;
      seen.generation_start_ns = monotonicNs();
      seen.have_prev = false;
      seen.holding_commands = 0;
      seen.at_trip = hrik_lcm::joint_command_t();
      seen.answered_any = false;
      seen.stats_in_generation = 0;
    }
    daemon = test::spawn({HRIKD, "--lcm-url", kUrl, "--print-period", "0", "--loop-priority", "0", "--ik-priority", "0",
                          "--no-mlock", "--clock-offset-file", soak.offsetFile()},
                         dir + "/hrikd_" + std::to_string(++generations) + ".txt");
    for (int i = 0; i < 500; ++i) {  // up when it publishes statistics
      usleep(10000);
      std::lock_guard<std::mutex> l(seen.mu);
      if (seen.stats_in_generation > 0) return;
    }
    fail("hrikd generation " + std::to_string(generations) + " published no statistics within 5 s");
  };
  const auto startSender = [&] {
    ++sender_runs;
    std::vector<std::string> args = {SENDER, "--lcm-url", kUrl, "--clock-offset-file", soak.offsetFile(), "--rate", "100"};
    // The tray, a slow random walk, or a faster one the command lags behind
    // (so that a kill often comes in the middle of a motion).
    const int mode = sender_runs % 3;
    if (mode == 0) args.insert(args.end(), {"--mode", "tray"});
    else args.insert(args.end(), {"--mode", "random", "--step", mode == 1 ? "0.004" : "0.03", "--seed", std::to_string(sender_runs)});
    sender = test::spawn(args, "");
  };

  // --- hostile packets, counted per kind while the current daemon listens
  std::int64_t hostile[kKinds] = {}, hostile_total = 0, hostile_seq = kHostileSeq;
  std::int64_t last_clock_step_ns = 0, last_sender_start_ns = 0;
  const rt::TrayDemo demo(m);
  const auto goodTargets = [&](std::int64_t seq) {
    Pose<double> poses[kMaxArms];
    demo.targetsAt(uniform(0, 20), poses);
    hrik_lcm::tcp_targets_t t{};
    t.utime = rt::realtimeUs();
    t.seq = seq;
    t.num_arms = static_cast<int8_t>(m.num_arms);
    for (int a = 0; a < m.num_arms; ++a) {
      const Eigen::Quaterniond q(poses[a].R);
      t.arm_name.push_back(std::string(m.arms[a].name.view()));
      t.active.push_back(true);
      t.position.push_back({poses[a].p.x(), poses[a].p.y(), poses[a].p.z()});
      t.orientation.push_back({q.w(), q.x(), q.y(), q.z()});
    }
    return t;
  };
  const auto sendHostile = [&] {
    const int kind = std::uniform_int_distribution<int>(0, kKinds - 1)(rng);
    std::vector<unsigned char> b;
    const char* channel = "HRIK_TCP_TARGETS";
    auto t = goodTargets(++hostile_seq);
    switch (kind) {
      case kMalformed: {
        b = bytes(t);
        const int how = std::uniform_int_distribution<int>(0, 4)(rng);
        if (how == 0) b.resize(std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng));  // truncated
        else if (how == 1) b.push_back(0);                                                         // trailing
        else if (how == 2) b[25] = 0x80, b[26] = b[27] = b[28] = 0;  // the negative string length
        else if (how == 3) b[24] = 0xff;                             // num_arms = -1
        else for (std::size_t i = 8; i < b.size(); ++i) b[i] = static_cast<unsigned char>(rng());  // noise
        // Noise may still decode; then it is not malformed: make sure by truncating one byte.
        if (how == 4) b.pop_back();
        break;
      }
      case kForeign: {
        hrik_lcm::joint_command_t other{};
        b = bytes(other);
        break;
      }
      case kInvalidNumber: t.position[1][2] = std::uniform_int_distribution<int>(0, 1)(rng) ? NAN : INFINITY; b = bytes(t); break;
      case kInvalidQuaternion: t.orientation[0] = {0.5, 0.5, 0.5, 0.1}; b = bytes(t); break;
      case kUnknownArm: t.arm_name[1] = "third_arm"; b = bytes(t); break;
      case kStale: t.utime += (std::uniform_int_distribution<int>(0, 1)(rng) ? 1 : -1) * 5000000; b = bytes(t); break;
      case kOutOfOrder: {
        // The sender's newest packet again, while it is fresh: its seq is not above the last accepted.
        std::lock_guard<std::mutex> l(seen.mu);
        const std::int64_t now = monotonicNs();
        if (sender < 0 || now - seen.newest_sender_ns > 30000000 || now - last_clock_step_ns < seconds(0.5) ||
            now - last_sender_start_ns < seconds(0.5) || seen.newest_sender_packet.empty())
          return;  // no fresh packet of the current sender run to replay
        b = seen.newest_sender_packet;
        break;
      }
      case kStateOutOfLimits:
      case kStateMalformed: {
        channel = "HRIK_JOINT_STATE";
        hrik_lcm::joint_state_t s{};
        for (int j = 0; j < m.num_joints; ++j) {
          if (m.joints[j].passive) continue;
          s.joint_name.push_back(std::string(m.joints[j].name.view()));
          s.joint_position.push_back(j == 0 ? 1e300 : 0.0);  // torso_1
          s.joint_velocity.push_back(0.0);
        }
        s.num_joints = static_cast<int16_t>(s.joint_name.size());
        b = bytes(s);
        if (kind == kStateMalformed) b[18] = 0x80;
        break;
      }
    }
    soak.lcm().publish(channel, b.data(), static_cast<unsigned>(b.size()));
    ++hostile[kind];
    ++hostile_total;
  };

  // --- one daemon's life ends: its counters against what was sent to it
  std::int64_t total_drops = 0, total_gaps = 0, total_received = 0, total_accepted = 0;
  const auto closeGeneration = [&](bool final_stats_already) {
    if (!final_stats_already) {
      const std::int64_t until = monotonicNs() + seconds(1.3);  // a stats message after the last hostile packet
      while (monotonicNs() < until) usleep(10000);
    }
    hrik_lcm::rt_stats_t s;
    {
      std::lock_guard<std::mutex> l(seen.mu);
      s = seen.last_stats;
    }
    const std::string g = "generation " + std::to_string(generations) + ": ";
    const std::int64_t drops = counter(s, "socket_drops");
    // A replay that reached the daemon late is rightly stale instead of out of
    // order: the stale beyond ours count for the replays.
    const std::int64_t late_replays = std::max<std::int64_t>(0, counter(s, kKindCounter[kStale]) - hostile[kStale]);
    for (int k = 0; k < kKinds; ++k) {
      const std::int64_t n = counter(s, kKindCounter[k]) + (k == kOutOfOrder ? late_replays : 0);
      // The sender's own targets can be stale (for one offset-file read after a
      // clock step) or out of order: those two are at least ours; the rest exactly.
      const bool at_least = k == kStale || k == kOutOfOrder;
      if (drops == 0 ? (at_least ? n < hostile[k] : n != hostile[k]) : n > hostile[k] && !at_least)
        fail(g + kKindCounter[k] + " = " + std::to_string(counter(s, kKindCounter[k])) +
             (k == kOutOfOrder ? " (+ " + std::to_string(late_replays) + " stale beyond ours)" : "") + " for " +
             std::to_string(hostile[k]) + " sent");
    }
    if (counter(s, "joint_states_accepted") != 0) fail(g + "a hostile joint state accepted");
    // Every skipped seq of a stream is a lost (dropped) or a rejected target of the sender's.
    const std::int64_t sender_rejected = counter(s, kKindCounter[kStale]) - hostile[kStale] +
                                         counter(s, kKindCounter[kOutOfOrder]) - hostile[kOutOfOrder];
    if (counter(s, "target_seq_gaps") > sender_rejected + drops)
      fail(g + "target_seq_gaps " + std::to_string(counter(s, "target_seq_gaps")) + " > the sender's rejected " +
           std::to_string(sender_rejected) + " + socket drops " + std::to_string(drops));
    if (drops != 0) fail(g + std::to_string(drops) + " socket drops (the buffer should hold this load)");
    total_drops += drops, total_gaps += counter(s, "target_seq_gaps");
    total_received += counter(s, "targets_received"), total_accepted += counter(s, "targets_accepted");
    for (auto& h : hostile) h = 0;
  };

  // --- the schedule
  const std::int64_t t0 = monotonicNs(), end = t0 + seconds(duration);
  std::int64_t offset_us = 0;
  std::int64_t next_sender_kill = t0 + seconds(uniform(5, 15)), sender_restart_at = -1;
  // The first daemon kill within even a short run (CI's sanitized one is 30 s).
  std::int64_t next_clock_step = t0 + seconds(uniform(8, 20)),
               next_daemon_kill = t0 + seconds(std::min(uniform(20, 40), 0.6 * duration));
  std::int64_t step_ns = -1;  // the last clock step, until checked
  // After a clock step, a target sent after it is answered before the next
  // disturbance, if the sender ran and the daemon stayed until then, and the
  // disturbance left them time: both read the offset file every 20 ms, the
  // answer needs the next IK cycle, and a sanitized build is slow (the daemon
  // kill of a 30 s run comes at a fixed time, which a step may just precede).
  const auto checkStep = [&] {
    if (step_ns < 0) return;
    std::lock_guard<std::mutex> l(seen.mu);
    const bool undisturbed = sender > 0 && last_sender_start_ns < step_ns && seen.generation_start_ns < step_ns &&
                             monotonicNs() - step_ns >= seconds(1.0);
    if (undisturbed && seen.newest_answered_capture_ns <= step_ns)
      fail("no target sent after clock step " + std::to_string(clock_steps) + " was answered");
    step_ns = -1;
  };
  startDaemon();
  startSender();
  last_sender_start_ns = monotonicNs();
  while (monotonicNs() < end) {
    usleep(5000);
    const std::int64_t now = monotonicNs();
    // About 20 a second; none while the two processes may disagree about a
    // clock step just made (each reads the offset file on its own: a packet
    // stamped stale by one clock could be fresh by the other).
    if (uniform(0, 1) < 0.1 && now - last_clock_step_ns > seconds(0.2)) sendHostile();
    if (sender > 0 && now >= next_sender_kill) {
      checkStep();
      test::killAndReap(sender);
      sender = -1;
      const double down = uniform(0, 1) < 0.4 ? uniform(1.0, 2.5) : uniform(0.0, 0.3);
      sender_restart_at = now + seconds(down);
    }
    if (sender < 0 && sender_restart_at >= 0 && now >= sender_restart_at) {
      {
        // Down long enough for the brake to end: the per-command check saw the rest.
        std::lock_guard<std::mutex> l(seen.mu);
        if (seen.holding_commands > 600) ++watchdog_stops;
      }
      startSender();
      last_sender_start_ns = now;
      sender_restart_at = -1;
      next_sender_kill = now + seconds(uniform(5, 15));
    }
    if (now >= next_clock_step) {
      checkStep();
      const double r = uniform(0, 1);
      const double step_s = (uniform(0, 1) < 0.5 ? -1 : 1) * (r < 0.15 ? 3600.0 : r < 0.6 ? uniform(0.2, 2) : uniform(2, 30));
      offset_us += static_cast<std::int64_t>(step_s * 1e6);
      soak.writeOffset(offset_us);
      ++clock_steps;
      last_clock_step_ns = now;
      step_ns = now;
      next_clock_step = now + seconds(uniform(8, 20));
    }
    if (now >= next_daemon_kill && now + seconds(3) < end) {
      checkStep();
      closeGeneration(false);
      test::killAndReap(daemon);
      ++daemon_kills;
      // Its last commands still in our socket are checked as its own.
      usleep(static_cast<useconds_t>(uniform(0.1, 1.0) * 1e6));
      startDaemon();
      next_daemon_kill = monotonicNs() + seconds(uniform(20, 40));
    }
  }
  // The end: a clean shutdown publishes the last statistics.
  const std::int64_t quiet_until = monotonicNs() + seconds(1.3);
  while (monotonicNs() < quiet_until) usleep(10000);
  checkStep();
  test::killAndReap(sender);
  kill(daemon, SIGTERM);
  if (test::waitExit(daemon, 10) != 0) fail("hrikd did not exit 0 on SIGTERM");
  usleep(200000);
  closeGeneration(true);

  std::lock_guard<std::mutex> l(seen.mu);
  std::printf("soak: %.0f s, seed %llu: %ld commands checked, %ld invariant violations; %d daemons (%d killed), "
              "%d sender runs (%d watchdog stops checked), %d clock steps, %lld hostile packets\n",
              duration, static_cast<unsigned long long>(seed), seen.commands, seen.violations, generations,
              daemon_kills, sender_runs, watchdog_stops, clock_steps, static_cast<long long>(hostile_total));
  std::printf("soak: targets received %lld, accepted %lld; socket drops %lld, target seq gaps %lld; %ld stats "
              "messages checked; %ld other checks failed\n",
              static_cast<long long>(total_received), static_cast<long long>(total_accepted),
              static_cast<long long>(total_drops), static_cast<long long>(total_gaps), seen.stats_messages,
              checks_failed);
  for (const auto& v : seen.first_violations) std::printf("  violation: %s\n", v.c_str());
  for (const auto& f : failures) std::printf("  failed: %s\n", f.c_str());
  // Every kind of fault happened at least once (the schedule puts each within the first 20 s).
  const bool every_fault = duration < 20 || (daemon_kills > 0 && sender_runs > 1 && clock_steps > 0);
  if (!every_fault) std::printf("  failed: not every kind of fault happened (a run of at least 20 s needs each)\n");
  const bool ok = seen.violations == 0 && checks_failed == 0 && seen.commands > duration * 500 && every_fault;
  std::printf("%d passed, %d failed\n", ok ? 1 : 0, ok ? 0 : 1);
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace hrik

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_soak", argc, argv, hrik::run); }
