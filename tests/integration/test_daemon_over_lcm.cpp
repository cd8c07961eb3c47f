// The daemon and a sender as separate processes, talking LCM (udpm, ttl=0).
// Runs inside a private network namespace (tools/in_private_network.sh, as
// CTest starts it): nothing leaves loopback. Checks that targets are
// answered, the commanded joints reach the targets through FK, each kind of
// bad input is counted and survived with the command held, LCM fragment
// headers claiming huge messages cost no memory, the first
// target is acquired as a flagged move and a jump is reported as a
// reconfiguration (held, or moved to flagged), the watchdog holds when the
// sender is killed, SIGTERM shuts down cleanly, and a path known ahead is
// planned and played row by row while each kind of bad path is counted.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../test_support.h"
#include "process_support.h"
#include "hrik_lcm/joint_command_t.hpp"
#include "hrik_lcm/joint_state_t.hpp"
#include "hrik_lcm/rt_stats_t.hpp"
#include "hrik_lcm/tcp_path_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik/workloads/tracking_paths.h"
#include "hrik_rt/clock.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/target_message.h"

namespace hrik {
namespace {

using rt::monotonicNs;
using rt::realtimeUs;
constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";

using test::spawn;
using test::waitExit;

// Everything the daemon publishes, collected by a listener thread.
class Listener {
 public:
  Listener() : lcm_(kUrl) {
    // Raw subscriptions, decoded here (as the daemon does): LCM 1.3's typed
    // C++ subscription trips UBSan in its own header.
    lcm_.subscribeFunction("HRIK_JOINT_COMMAND", &Listener::onRaw, this);
    lcm_.subscribeFunction("HRIK_RT_STATS", &Listener::onRaw, this);
    thread_ = std::thread([this] {
      while (!stop_) lcm_.handleTimeout(10);
    });
  }
  ~Listener() {
    stop_ = true;
    thread_.join();
  }
  static void onRaw(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Listener* self) {
    const int size = static_cast<int>(rbuf->data_size);
    std::lock_guard<std::mutex> l(self->m_);
    if (channel == "HRIK_JOINT_COMMAND") {
      hrik_lcm::joint_command_t c;
      if (c.decode(rbuf->data, 0, size) == size) self->commands_.push_back(c);
    } else {
      hrik_lcm::rt_stats_t s;
      if (s.decode(rbuf->data, 0, size) == size) {
        self->stats_ = s;
        ++self->stats_count_;
      }
    }
  }
  std::vector<hrik_lcm::joint_command_t> commands() {
    std::lock_guard<std::mutex> l(m_);
    return commands_;
  }
  void clearCommands() {
    std::lock_guard<std::mutex> l(m_);
    commands_.clear();
  }
  // The commands received so far, cleared: quick, so a stream can go on at once.
  std::vector<hrik_lcm::joint_command_t> takeCommands() {
    std::lock_guard<std::mutex> l(m_);
    std::vector<hrik_lcm::joint_command_t> taken;
    taken.swap(commands_);
    return taken;
  }
  // Waits for a stats message newer than now, then returns a counter.
  std::int64_t counterAfterNextStats(const std::string& name) {
    const hrik_lcm::rt_stats_t s = nextStats();
    for (int i = 0; i < s.num_counters; ++i)
      if (s.counter_name[i] == name) return s.counter_value[i];
    ADD_FAILURE() << "no counter " << name;
    return -1;
  }
  // The counter once a stats message shows it at `expected` or more, reading
  // up to three messages: one published while a packet just sent was still
  // on its way (or waiting for its IK cycle) shows it too early. Returns
  // what the last message read says, so a count that overshoots still fails.
  std::int64_t counterReaching(const std::string& name, std::int64_t expected) {
    std::int64_t value = -1;
    for (int i = 0; i < 3 && value < expected; ++i) value = counterAfterNextStats(name);
    return value;
  }
  hrik_lcm::rt_stats_t nextStats() {
    int seen;
    {
      std::lock_guard<std::mutex> l(m_);
      seen = stats_count_;
    }
    for (int i = 0; i < 300; ++i) {
      usleep(10000);
      std::lock_guard<std::mutex> l(m_);
      if (stats_count_ > seen) return stats_;
    }
    ADD_FAILURE() << "no stats message within 3 s";
    return stats_;
  }
  lcm::LCM& lcm() { return lcm_; }

 private:
  lcm::LCM lcm_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex m_;
  std::vector<hrik_lcm::joint_command_t> commands_;
  hrik_lcm::rt_stats_t stats_{};
  int stats_count_ = 0;
};

class DaemonOverLcm : public ::testing::Test {
 protected:
  void SetUp() override {
    model = test::loadShipped("justin");
    ASSERT_TRUE(listener.lcm().good()) << "LCM needs a multicast route: run inside tools/in_private_network.sh";
    out_file = ::testing::TempDir() + "hrikd_out.txt";
    daemon = spawn({HRIKD, "--model", test::modelPath("justin"), "--lcm-url", kUrl, "--print-period", "0",
                    "--loop-priority", "0", "--ik-priority", "0", "--no-mlock", "--watchdog-ms", "300",
                    "--stale-ms", "500"},
                   out_file);
    // Up when it publishes statistics.
    listener.nextStats();
  }
  // Replaces the daemon with one started with `extra` options (and its memory
  // locked, as a production daemon's is, where lock_memory says so).
  void restartDaemon(const std::vector<std::string>& extra, bool lock_memory = false) {
    kill(daemon, SIGKILL);
    waitpid(daemon, nullptr, 0);
    std::vector<std::string> args = {HRIKD, "--model", test::modelPath("justin"), "--lcm-url", kUrl, "--print-period",
                                      "0", "--loop-priority", "0", "--ik-priority", "0", "--watchdog-ms",
                                      "300", "--stale-ms", "500"};
    if (!lock_memory) args.push_back("--no-mlock");
    args.insert(args.end(), extra.begin(), extra.end());
    daemon = spawn(args, out_file);
    listener.nextStats();
  }
  void TearDown() override {
    if (daemon > 0) {
      kill(daemon, SIGKILL);
      waitpid(daemon, nullptr, 0);
    }
  }
  int sender(const std::vector<std::string>& extra) {
    std::vector<std::string> args = {SENDER, "--model", test::modelPath("justin"), "--lcm-url", kUrl};
    args.insert(args.end(), extra.begin(), extra.end());
    return spawn(args, "");
  }
  hrik_lcm::tcp_targets_t targets(std::int64_t seq, const Pose<double>* poses) {
    hrik_lcm::tcp_targets_t t{};
    t.utime = realtimeUs();
    t.seq = seq;
    t.num_arms = static_cast<int8_t>(model->num_arms);
    for (int a = 0; a < model->num_arms; ++a) {
      const Eigen::Quaterniond q(poses[a].R);
      t.arm_name.push_back(std::string(model->arms[a].name.view()));
      t.active.push_back(true);
      t.position.push_back({poses[a].p.x(), poses[a].p.y(), poses[a].p.z()});
      t.orientation.push_back({q.w(), q.x(), q.y(), q.z()});
    }
    return t;
  }
  void expectSafe(const std::vector<hrik_lcm::joint_command_t>& cs) {
    for (const auto& c : cs) {
      ASSERT_EQ(c.num_joints, model->num_joints);
      JointVector<double> q{};
      for (int j = 0; j < c.num_joints; ++j) {
        ASSERT_EQ(c.joint_name[j], std::string(model->joints[j].name.view()));
        ASSERT_TRUE(std::isfinite(c.joint_position[j]) && std::isfinite(c.joint_velocity[j]));
        ASSERT_LE(std::abs(c.joint_velocity[j]), model->joints[j].velocity * (1 + 1e-9));
        q[j] = c.joint_position[j];
      }
      ASSERT_LE(limitViolation(*model, q.data()), 0.0);
    }
  }
  void expectReaches(const hrik_lcm::joint_command_t& c, const Pose<double>* poses) {
    JointVector<double> q{};
    for (int j = 0; j < c.num_joints; ++j) q[j] = c.joint_position[j];
    LinkFrames<double> f;
    forwardKinematics(*model, q.data(), f.data());
    for (int a = 0; a < model->num_arms; ++a) {
      EXPECT_LT(test::positionError(f[model->arms[a].tcp_link], poses[a]), 1e-9) << "arm " << a;
      EXPECT_LT(test::rotationError(f[model->arms[a].tcp_link], poses[a]), 1e-9) << "arm " << a;
    }
  }

  void burst(bool small_buffer);
  // Streams `poses` at 100 Hz for `seconds` (seq counting on); the commands received meanwhile.
  std::vector<hrik_lcm::joint_command_t> streamFor(lcm::LCM& lcm, std::int64_t& seq, const Pose<double>* poses,
                                                   double seconds) {
    stream(lcm, seq, poses, seconds);
    usleep(100000);  // the last answers
    return listener.commands();
  }
  // Streams `poses` at 100 Hz for `seconds` and returns as the last one leaves.
  void stream(lcm::LCM& lcm, std::int64_t& seq, const Pose<double>* poses, double seconds) {
    const std::int64_t start = monotonicNs();
    for (std::int64_t k = 1; monotonicNs() - start < static_cast<std::int64_t>(seconds * 1e9); ++k) {
      auto msg = targets(++seq, poses);
      lcm.publish("HRIK_TCP_TARGETS", &msg);
      rt::sleepUntil(start + k * 10000000);
    }
  }

  std::unique_ptr<Model> model;
  Listener listener;
  std::string out_file;
  pid_t daemon = -1;
};

TEST_F(DaemonOverLcm, AnswersTheSendersTargetsAndReachesThem) {
  // 150 tray targets at 50 Hz: each one lives longer than an IK period.
  const pid_t s = sender({"--mode", "tray", "--rate", "50", "--count", "150"});
  ASSERT_EQ(waitExit(s, 30), 0);
  usleep(1500000);  // the interpolator settles on the last solution
  const auto cs = listener.commands();
  ASSERT_GT(cs.size(), 2000u);
  expectSafe(cs);
  std::map<std::int64_t, bool> answered;
  for (const auto& c : cs) {
    if (c.target_seq <= 0) continue;
    answered[c.target_seq] = true;
    if (c.status == hrik_lcm::joint_command_t::STATUS_SOLVED) {
      EXPECT_LT(c.tcp_position_error, 1e-9);
      EXPECT_LT(c.tcp_rotation_error, 1e-9);
    }
  }
  // A target superseded within one IK period (two arrived in it: a stalled
  // sender) is not solved; every solve is answered. So the answers are the
  // solves, and at 50 Hz most of the targets, however the sender was stalled.
  const hrik_lcm::rt_stats_t stats = listener.nextStats();
  std::map<std::string, std::int64_t> counter;
  for (int i = 0; i < stats.num_counters; ++i) counter[stats.counter_name[i]] = stats.counter_value[i];
  EXPECT_EQ(counter["targets_accepted"], 150);
  EXPECT_EQ(counter["unreachable"], 0);
  EXPECT_EQ(static_cast<std::int64_t>(answered.size()), counter["solved"] + counter["reconfigurations"])
      << "a solve was not answered, or an answer names a target never solved";
  EXPECT_GE(answered.size(), 75u) << "targets answered of 150";
  EXPECT_TRUE(answered.count(150));
  // The last command: the sender's last target through FK.
  const rt::TrayDemo demo(*model);
  Pose<double> last[kMaxArms];
  demo.targetsAt(149 / 50.0, last);
  EXPECT_EQ(cs.back().target_seq, 150);
  expectReaches(cs.back(), last);
}

TEST_F(DaemonOverLcm, EachBadInputIsCountedAndTheCommandHeld) {
  const rt::TrayDemo demo(*model);
  Pose<double> poses[kMaxArms];
  demo.targetsAt(0.0, poses);
  lcm::LCM& lcm = listener.lcm();
  // Streamed for 1.5 s (one target, then silence, would be a stopped
  // sender: the watchdog would brake the command short of it).
  std::int64_t seq = 99;
  for (int i = 0; i < 30; ++i) {
    auto good = targets(++seq, poses);
    lcm.publish("HRIK_TCP_TARGETS", &good);
    usleep(50000);
  }
  usleep(200000);
  const hrik_lcm::joint_command_t settled = listener.commands().back();
  ASSERT_EQ(settled.target_seq, seq);
  ASSERT_EQ(settled.status, hrik_lcm::joint_command_t::STATUS_SOLVED);
  expectReaches(settled, poses);

  // Each case's packets are made when sent (utime fresh), last one the bad one.
  using Packets = std::vector<std::vector<unsigned char>>;
  struct Case {
    const char* counter;
    std::function<Packets()> make;
  };
  auto bytes = [](const auto& m) {
    std::vector<unsigned char> b(m.getEncodedSize());
    m.encode(b.data(), 0, static_cast<int>(b.size()));
    return b;
  };
  const std::vector<Case> cases = {
      {"invalid_number",
       [&] {
         auto t = targets(++seq, poses);
         t.position[0][0] = NAN;
         return Packets{bytes(t)};
       }},
      {"invalid_quaternion",
       [&] {
         auto t = targets(++seq, poses);
         t.orientation[1] = {2.0, 0.0, 0.0, 0.0};
         return Packets{bytes(t)};
       }},
      {"unknown_arm",
       [&] {
         auto t = targets(++seq, poses);
         t.arm_name[0] = "third_arm";
         return Packets{bytes(t)};
       }},
      {"stale",
       [&] {
         auto t = targets(++seq, poses);
         t.utime -= 5000000;
         return Packets{bytes(t)};
       }},
      // Out of order: right after a newer good one (the same poses again). A
      // lower seq a second later would be a restarted sender (docs/lcm_messages.md).
      {"out_of_order",
       [&] {
         const auto newer = targets(++seq, poses);
         return Packets{bytes(newer), bytes(targets(seq - 1, poses))};
       }},
      {"malformed",
       [&] {
         auto b = bytes(targets(++seq, poses));
         b.resize(b.size() / 2);
         return Packets{b};
       }},
      {"foreign",
       [&] {
         hrik_lcm::joint_state_t other{};
         return Packets{bytes(other)};
       }},
      {"malformed", [&] { return Packets{std::vector<unsigned char>(5, 0xab)}; }},
      // The packet that once crashed the daemon: the first arm name's length
      // 0x80000000 (negative), let through by the generated decoder.
      {"malformed",
       [&] {
         auto b = bytes(targets(++seq, poses));
         const std::size_t first_length = 8 + 8 + 8 + 1;  // fingerprint, utime, seq, num_arms
         b[first_length] = 0x80, b[first_length + 1] = b[first_length + 2] = b[first_length + 3] = 0;
         return Packets{b};
       }},
  };

  listener.clearCommands();
  bool good_sent = false;  // the out_of_order case sends a good target first
  for (const Case& c : cases) {
    const std::int64_t before = listener.counterAfterNextStats(c.counter);
    for (const auto& b : c.make()) lcm.publish("HRIK_TCP_TARGETS", b.data(), static_cast<unsigned>(b.size()));
    EXPECT_EQ(listener.counterReaching(c.counter, before + 1), before + 1) << c.counter;
    good_sent = good_sent || std::string(c.counter) == "out_of_order";
    if (good_sent) continue;
    // Held: every command since the good target is the settled one.
    for (const auto& cmd : listener.commands())
      for (int j = 0; j < cmd.num_joints; ++j) ASSERT_EQ(cmd.joint_position[j], settled.joint_position[j]) << c.counter;
  }
  // The same hostile length in a joint state's first name.
  {
    hrik_lcm::joint_state_t state{};
    state.num_joints = 1;
    state.joint_name = {"torso_1"};
    state.joint_position = {0.0};
    state.joint_velocity = {0.0};
    auto b = bytes(state);
    b[8 + 8 + 2] = 0x80;  // fingerprint, utime, num_joints, then the length
    const std::int64_t before = listener.counterAfterNextStats("joint_states_rejected");
    lcm.publish("HRIK_JOINT_STATE", b.data(), static_cast<unsigned>(b.size()));
    EXPECT_EQ(listener.counterReaching("joint_states_rejected", before + 1), before + 1);
  }
  // A joint state far beyond the limits: not used, counted on its own.
  {
    hrik_lcm::joint_state_t state{};
    for (int j = 0; j < model->num_joints; ++j) {
      if (model->joints[j].passive) continue;
      state.joint_name.push_back(std::string(model->joints[j].name.view()));
      state.joint_position.push_back(j == 0 ? 1e300 : 0.0);
      state.joint_velocity.push_back(0.0);
    }
    state.num_joints = static_cast<int16_t>(state.joint_name.size());
    const std::int64_t before = listener.counterAfterNextStats("joint_states_out_of_limits");
    lcm.publish("HRIK_JOINT_STATE", &state);
    EXPECT_EQ(listener.counterReaching("joint_states_out_of_limits", before + 1), before + 1);
    // Within the limits but stamped in 1970 (a replayed log): not used, counted on its own.
    state.joint_position[0] = 0.0;
    state.utime = 1;
    const std::int64_t stale_before = listener.counterAfterNextStats("joint_states_stale");
    lcm.publish("HRIK_JOINT_STATE", &state);
    EXPECT_EQ(listener.counterReaching("joint_states_stale", stale_before + 1), stale_before + 1);
  }
  usleep(1500000);
  const hrik_lcm::joint_command_t held = listener.commands().back();
  listener.clearCommands();
  // An unreachable target: solved for, not found, the command held.
  demo.targetsAt(0.0, poses);
  poses[0].p.x() += 3.0;
  auto far = targets(++seq, poses);
  lcm.publish("HRIK_TCP_TARGETS", &far);
  EXPECT_EQ(listener.counterReaching("unreachable", 1), 1);
  listener.nextStats();  // a whole stats period more: at least a second of commands, however slow the build
  const auto cs = listener.commands();
  ASSERT_GT(cs.size(), 200u);  // the daemon kept running throughout
  expectSafe(cs);
  for (const auto& c : cs)
    for (int j = 0; j < c.num_joints; ++j) ASSERT_EQ(c.joint_position[j], held.joint_position[j]);
  EXPECT_EQ(cs.back().target_seq, far.seq);
  EXPECT_EQ(cs.back().status, hrik_lcm::joint_command_t::STATUS_UNREACHABLE);
  EXPECT_EQ(waitpid(daemon, nullptr, WNOHANG), 0) << "the daemon died";
}

// Whether the daemon's resident memory says what its own code maps: under
// AddressSanitizer (built alike with this test) the allocator's shadow of
// every claimed buffer is resident too.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kResidentMemoryIsTheDaemons = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kResidentMemoryIsTheDaemons = false;
#else
constexpr bool kResidentMemoryIsTheDaemons = true;
#endif
#else
constexpr bool kResidentMemoryIsTheDaemons = true;
#endif

// The daemon's resident memory (kB), from /proc.
long residentKb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

// The first fragment of an LCM message (LC03) that claims `size` bytes on
// the targets channel, sent to the group from a socket of its own: the rest
// never comes.
void sendFirstFragment(std::uint32_t seqno, std::uint32_t size) {
  std::vector<unsigned char> b;
  const auto put32 = [&](std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<unsigned char>(v >> s));
  };
  put32(0x4c433033), put32(seqno), put32(size), put32(0);  // magic, seqno, size, offset
  b.insert(b.end(), {0, 0, 0, 3});                         // fragment 0 of 3
  const std::string channel = "HRIK_TCP_TARGETS";
  b.insert(b.end(), channel.begin(), channel.end());
  b.push_back(0);
  b.insert(b.end(), 50, 0xab);
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  const unsigned char ttl = 0, loop = 1;
  setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  setsockopt(fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(7667);
  inet_pton(AF_INET, "239.255.76.67", &to.sin_addr);
  EXPECT_EQ(sendto(fd, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
            static_cast<ssize_t>(b.size()));
  close(fd);
}

// First fragments that claim 100 MiB messages, a few a second, while a
// sender streams valid targets, to a daemon whose memory is locked. The LCM
// library allocates a buffer of the claimed size for each; locked in full at
// once, each was made resident (100 MiB) and stalled the LCM thread for
// 60-100 ms, and valid targets went stale. Later mappings are locked only as
// they are touched: the daemon's resident memory stays, and no valid target
// goes stale.
TEST_F(DaemonOverLcm, FragmentsClaimingHugeMessagesCostNoMemoryAndStaleNoTarget) {
  restartDaemon({}, true);
  {
    std::ifstream out(out_file);
    const std::string text((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
    if (text.find("memory: locked (mlockall)") == std::string::npos)
      GTEST_SKIP() << "memory could not be locked here (needs CAP_IPC_LOCK): nothing to check";
  }
  const rt::TrayDemo demo(*model);
  Pose<double> poses[kMaxArms];
  demo.targetsAt(0.0, poses);
  lcm::LCM& lcm = listener.lcm();
  std::int64_t seq = 0;
  stream(lcm, seq, poses, 1.0);
  const long rss_before = residentKb(daemon);
  const std::int64_t stale_before = listener.counterAfterNextStats("stale");
  for (std::uint32_t k = 0; k < 10; ++k) {
    sendFirstFragment(7000 + k, 100u << 20);
    stream(lcm, seq, poses, 0.1);
  }
  stream(lcm, seq, poses, 0.5);
  const long rss_after = residentKb(daemon);
  if (kResidentMemoryIsTheDaemons) {
    EXPECT_LT(rss_after - rss_before, 20 * 1024) << "kB resident: " << rss_before << " -> " << rss_after;
  }
  EXPECT_EQ(listener.counterAfterNextStats("stale"), stale_before);
  EXPECT_EQ(waitpid(daemon, nullptr, WNOHANG), 0) << "the daemon died";
}

// A burst of 10,000 targets published as fast as one thread can: every one
// that is missing is visible, in the kernel's drop count of the socket and
// as a sequence gap, and the counters add up. With the default receive
// buffer (sized for this burst, docs/runtime.md) none is lost here; with a
// 32 KiB one the daemon is stopped for the burst, so that the kernel must
// drop most of it however fast the daemon would have read.
TEST_F(DaemonOverLcm, LossInABurstIsCountedAndTheCountersAddUp) {
  for (const bool small_buffer : {false, true}) {
    SCOPED_TRACE(small_buffer ? "a 32 KiB receive buffer" : "the default receive buffer");
    if (small_buffer) restartDaemon({"--receive-buffer-kb", "32"});
    burst(small_buffer);
  }
}

void DaemonOverLcm::burst(bool small_buffer) {
  const rt::TrayDemo demo(*model);
  Pose<double> poses[kMaxArms];
  demo.targetsAt(0.0, poses);
  lcm::LCM& lcm = listener.lcm();
  constexpr int kBurst = 10000;
  auto first = targets(1, poses);
  lcm.publish("HRIK_TCP_TARGETS", &first);
  usleep(100000);
  if (small_buffer) {
    ASSERT_EQ(kill(daemon, SIGSTOP), 0);
    int status = 0;
    ASSERT_EQ(waitpid(daemon, &status, WUNTRACED), daemon);  // stopped before the burst begins
    ASSERT_TRUE(WIFSTOPPED(status));
  }
  for (int seq = 2; seq < kBurst; ++seq) {
    auto t = targets(seq, poses);  // fresh stamps: none is stale when it leaves
    lcm.publish("HRIK_TCP_TARGETS", &t);
  }
  if (small_buffer) {
    ASSERT_EQ(kill(daemon, SIGCONT), 0);
  }
  usleep(500000);
  auto last = targets(kBurst, poses);
  lcm.publish("HRIK_TCP_TARGETS", &last);
  usleep(300000);
  const hrik_lcm::rt_stats_t s = listener.nextStats();
  std::map<std::string, std::int64_t> c;
  for (int i = 0; i < s.num_counters; ++i) c[s.counter_name[i]] = s.counter_value[i];
  const std::int64_t rejected = c["invalid_number"] + c["invalid_quaternion"] + c["unknown_arm"] + c["stale"] +
                                c["out_of_order"] + c["malformed"] + c["foreign"];
  EXPECT_EQ(c["targets_received"], c["targets_accepted"] + rejected);
  EXPECT_GE(c["targets_received"] + c["socket_drops"], kBurst) << "a target lost without a trace";
  EXPECT_EQ(c["target_seq_gaps"], kBurst - c["targets_accepted"]);  // first and last accepted
  if (small_buffer) {
    EXPECT_GT(c["socket_drops"], 0) << "a stopped reader's 32 KiB buffer held the whole burst";
  } else {
    EXPECT_EQ(c["socket_drops"], 0) << "the default receive buffer did not hold the burst";
    EXPECT_EQ(c["targets_received"], kBurst);
  }
  std::printf("burst of %d: received %lld, accepted %lld, stale %lld, socket drops %lld, seq gaps %lld\n", kBurst,
              static_cast<long long>(c["targets_received"]), static_cast<long long>(c["targets_accepted"]),
              static_cast<long long>(c["stale"]), static_cast<long long>(c["socket_drops"]),
              static_cast<long long>(c["target_seq_gaps"]));
}

TEST_F(DaemonOverLcm, WatchdogHoldsWhenTheSenderIsKilledAndShutdownIsClean) {
  const pid_t s = sender({"--mode", "tray", "--rate", "100"});
  usleep(1500000);
  EXPECT_FALSE(listener.nextStats().holding);
  kill(s, SIGKILL);
  waitpid(s, nullptr, 0);
  usleep(1500000);  // 300 ms watchdog, then the command settles on the last solution
  const hrik_lcm::rt_stats_t stats = listener.nextStats();
  EXPECT_TRUE(stats.holding);
  listener.clearCommands();
  usleep(300000);
  const auto cs = listener.commands();
  ASSERT_GT(cs.size(), 100u);
  expectSafe(cs);
  for (const auto& c : cs) {
    EXPECT_TRUE(c.holding);
    for (int j = 0; j < c.num_joints; ++j) ASSERT_EQ(c.joint_position[j], cs.front().joint_position[j]);
  }
  EXPECT_EQ(listener.counterAfterNextStats("watchdog_trips"), 1);

  kill(daemon, SIGTERM);
  EXPECT_EQ(waitExit(daemon, 10), 0);
  daemon = -1;
  std::ifstream out(out_file);
  std::stringstream text;
  text << out.rdbuf();
  EXPECT_NE(text.str().find("latency over"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("end_to_end"), std::string::npos);
}

// The first target is acquired as a flagged move (reconfiguring on its first
// answer, off once the command is in step, the target reached); a jump
// under the default policy is reported (STATUS_RECONFIGURATION, counted)
// and held, unflagged, then (the hold time over) acquired and moved to,
// flagged, and reached; under --on-reconfiguration move it is moved to at
// once, flagged, and reached.
TEST_F(DaemonOverLcm, AcquisitionAndReconfigurationsAreReportedAndFlagged) {
  const rt::TrayDemo demo(*model);
  Pose<double> start[kMaxArms], jump[kMaxArms];
  demo.targetsAt(0.0, start);
  JointVector<double> far = demo.home();
  for (int a = 0; a < model->num_arms; ++a)
    for (int k = 0; k < kArmJoints; ++k) far[model->arms[a].joint[k]] += k % 2 ? 0.5 : -0.5;
  const test::Targets far_targets = test::tcpTargets(*model, far);
  for (int a = 0; a < model->num_arms; ++a) jump[a] = far_targets.pose[a];
  for (const bool move : {false, true}) {
    SCOPED_TRACE(move ? "--on-reconfiguration move" : "the default policy (hold)");
    // A watchdog stop would make the jump an acquisition: a long watchdog,
    // not what this test is about, keeps a slow machine's pauses out of it.
    std::vector<std::string> extra = {"--watchdog-ms", "5000"};
    if (move) extra.insert(extra.end(), {"--on-reconfiguration", "move"});
    restartDaemon(extra);
    lcm::LCM& lcm = listener.lcm();
    std::int64_t seq = 0;
    // The jump follows the first stream without a pause: both are sent before
    // either is checked.
    listener.clearCommands();
    stream(lcm, seq, start, 3.0);
    auto cs = listener.takeCommands();
    stream(lcm, seq, jump, 4.0);
    usleep(100000);  // the last answers
    std::vector<hrik_lcm::joint_command_t> jump_cs = listener.takeCommands();
    EXPECT_EQ(listener.counterAfterNextStats("watchdog_trips"), 0) << "the stream paused: the jump was an acquisition";
    expectSafe(cs);
    std::size_t first = 0;
    while (first < cs.size() && cs[first].target_seq < 1) ++first;
    ASSERT_LT(first, cs.size()) << "no target answered";
    EXPECT_EQ(cs[first].status, hrik_lcm::joint_command_t::STATUS_SOLVED);
    EXPECT_TRUE(cs[first].reconfiguring) << "the acquisition is a flagged move";
    EXPECT_FALSE(cs.back().reconfiguring) << "still flagged after 3 s";
    EXPECT_FALSE(cs.back().holding);
    const hrik_lcm::joint_command_t settled = cs.back();

    cs = std::move(jump_cs);
    expectSafe(cs);
    EXPECT_GT(listener.counterAfterNextStats("reconfigurations"), 0);
    std::size_t answer = 0;
    while (answer < cs.size() && cs[answer].status != hrik_lcm::joint_command_t::STATUS_RECONFIGURATION) ++answer;
    ASSERT_LT(answer, cs.size()) << "the jump was not reported";
    if (!move) {
      // Held (unflagged, still) until the hold time is over, then a flagged
      // move that starts at a reconfiguration; the hold is not timed here.
      EXPECT_FALSE(cs[answer].reconfiguring) << "the jump was not held";
      std::size_t i = 0;
      for (; i < cs.size() && !cs[i].reconfiguring; ++i)
        for (int j = 0; j < cs[i].num_joints; ++j) ASSERT_EQ(cs[i].joint_position[j], settled.joint_position[j]);
      ASSERT_LT(i, cs.size()) << "still held after 4 s (the hold time is 0.5 s)";
      EXPECT_EQ(cs[i].status, hrik_lcm::joint_command_t::STATUS_RECONFIGURATION);
      EXPECT_GT(i, answer);
      EXPECT_GT(listener.counterAfterNextStats("hold_reacquisitions"), 0);
      while (i < cs.size() && cs[i].reconfiguring) ++i;
      ASSERT_LT(i, cs.size()) << "still flagged at the end";
      EXPECT_EQ(cs[i].status, hrik_lcm::joint_command_t::STATUS_SOLVED) << "not tracking after the move";
    } else {
      // Flagged from the answer on until in step again; before the answer
      // the command did not move. A later flagged stretch is another
      // reconfiguration moved to: it starts at a command that says so.
      for (std::size_t i = 0; i < answer; ++i)
        for (int j = 0; j < cs[i].num_joints; ++j) ASSERT_EQ(cs[i].joint_position[j], settled.joint_position[j]);
      std::size_t i = answer;
      while (i < cs.size() && cs[i].reconfiguring) ++i;
      EXPECT_GT(i, answer) << "the move to the reconfiguration was not flagged";
      ASSERT_LT(i, cs.size()) << "still flagged after 4 s";
      int again = 0;
      std::size_t settled_again = cs.size() - 1;  // the command before any later flagged stretch
      for (++i; i < cs.size(); ++i) {
        if (!cs[i].reconfiguring || cs[i - 1].reconfiguring) continue;
        if (again++ == 0) settled_again = i - 1;
        EXPECT_EQ(cs[i].status, hrik_lcm::joint_command_t::STATUS_RECONFIGURATION)
            << "flagged at tick " << cs[i].tick << " without a reconfiguration (target " << cs[i].target_seq << ")";
      }
      if (again > 0) std::printf("the constant target was reported as a reconfiguration again %d times\n", again);
      const hrik_lcm::joint_command_t& there = cs[settled_again];
      EXPECT_EQ(there.status, hrik_lcm::joint_command_t::STATUS_SOLVED);
      JointVector<double> q{};
      for (int j = 0; j < there.num_joints; ++j) q[j] = there.joint_position[j];
      LinkFrames<double> f;
      forwardKinematics(*model, q.data(), f.data());
      for (int a = 0; a < model->num_arms; ++a) EXPECT_LT(test::positionError(f[model->arms[a].tcp_link], jump[a]), 1e-6);
    }
  }
}


// A tame path of 0.6 s, its first target acquired by a stream first: each
// bad path packet is counted and changes nothing, then the good one is
// planned and played from its first row to its last, in order, and the command stops after
// it under the watchdog.
TEST_F(DaemonOverLcm, APathKnownAheadIsPlayedRowByRowAndBadPathsAreCounted) {
  restartDaemon({"--path-seconds", "1", "--watchdog-ms", "300"});
  workloads::PathOptions po;
  po.kind = workloads::PathKind::kTame;
  po.duration_s = 0.6;
  po.seed = 3;
  const workloads::JointPath path(*model, po);
  const int n = path.numSamples(), na = model->num_arms;
  const std::vector<Pose<double>> poses = workloads::pathTargets(*model, path);
  lcm::LCM& lcm = listener.lcm();
  std::int64_t seq = 0;
  stream(lcm, seq, poses.data(), 2.0);
  usleep(400000);  // the watchdog stops the command there

  auto pathMessage = [&](std::int64_t path_seq, int targets) {
    hrik_lcm::tcp_path_t m;
    rt::encodePath(*model, poses.data(), targets, path_seq, realtimeUs(), 10000, m);
    return m;
  };
  auto bytes = [](const hrik_lcm::tcp_path_t& m) {
    std::vector<unsigned char> b(m.getEncodedSize());
    m.encode(b.data(), 0, static_cast<int>(b.size()));
    return b;
  };
  using Packets = std::vector<std::vector<unsigned char>>;
  struct Case {
    const char* counter;
    std::function<Packets()> make;
  };
  std::int64_t path_seq = 10;
  const std::vector<Case> cases = {
      {"invalid_number",
       [&] {
         auto m = pathMessage(++path_seq, n);
         m.position[n / 2][1][0] = NAN;
         return Packets{bytes(m)};
       }},
      {"invalid_quaternion",
       [&] {
         auto m = pathMessage(++path_seq, n);
         m.orientation[n - 1][0] = {0.5, 0.0, 0.0, 0.0};
         return Packets{bytes(m)};
       }},
      {"unknown_arm",
       [&] {
         auto m = pathMessage(++path_seq, n);
         m.arm_name[1] = "third_arm";
         return Packets{bytes(m)};
       }},
      {"paths_unplayable", [&] { return Packets{bytes(pathMessage(++path_seq, 0))}; }},
      {"paths_unplayable",
       [&] {
         auto m = pathMessage(++path_seq, n);
         m.period_us = 1000;
         return Packets{bytes(m)};
       }},
      {"paths_unplayable",  // 1 s at 100 Hz (101 targets) is the capacity
       [&] {
         std::vector<Pose<double>> longer(102 * static_cast<std::size_t>(na), poses[0]);
         hrik_lcm::tcp_path_t m;
         rt::encodePath(*model, longer.data(), 102, ++path_seq, realtimeUs(), 10000, m);
         return Packets{bytes(m)};
       }},
      {"stale",
       [&] {
         auto m = pathMessage(++path_seq, n);
         m.utime -= 5000000;
         return Packets{bytes(m)};
       }},
      {"malformed",
       [&] {
         auto b = bytes(pathMessage(++path_seq, n));
         b.resize(b.size() - 3);
         return Packets{b};
       }},
      {"malformed",  // 2^31 - 1 targets claimed
       [&] {
         auto b = bytes(pathMessage(++path_seq, n));
         const std::size_t count_at = b.size() - static_cast<std::size_t>(n) * na * 7 * 8 - 4;
         b[count_at] = 0x7f, b[count_at + 1] = b[count_at + 2] = b[count_at + 3] = 0xff;
         return Packets{b};
       }},
      {"foreign",  // a target on the path channel
       [&] {
         const auto t = targets(1, poses.data());
         std::vector<unsigned char> b(t.getEncodedSize());
         t.encode(b.data(), 0, static_cast<int>(b.size()));
         return Packets{b};
       }},
  };
  // One after the other, each received before the next is sent (the path
  // channel's queue holds a few paths, fewer than the cases), each counted
  // once (a counter bumped by another packet too would overshoot).
  const hrik_lcm::rt_stats_t before = listener.nextStats();
  std::map<std::string, std::int64_t> expected_counts;
  std::int64_t sent = 0;
  for (const Case& c : cases) {
    for (int i = 0; i < before.num_counters; ++i)
      if (before.counter_name[i] == c.counter) expected_counts.emplace(c.counter, before.counter_value[i]);
    ++expected_counts[c.counter];
    for (const auto& b : c.make()) lcm.publish("HRIK_TCP_PATH", b.data(), static_cast<unsigned>(b.size()));
    ASSERT_EQ(listener.counterReaching("paths_received", ++sent), sent) << c.counter;
  }
  for (const auto& [counter, count] : expected_counts)
    EXPECT_EQ(listener.counterReaching(counter, count), count) << counter;
  EXPECT_EQ(listener.counterAfterNextStats("paths_received"), static_cast<std::int64_t>(cases.size()));
  EXPECT_EQ(listener.counterAfterNextStats("paths_accepted"), 0);

  listener.clearCommands();
  auto good = pathMessage(++path_seq, n);
  lcm.publish("HRIK_TCP_PATH", &good);
  // Planned (seconds, more in a sanitized build), played, then stopped.
  for (int i = 0; i < 120 && listener.counterAfterNextStats("paths_played") < 1; ++i) {
  }
  usleep(600000);
  const auto cs = listener.commands();
  expectSafe(cs);
  std::vector<int> rows;
  for (const auto& c : cs) {
    if (c.path_row < 0) continue;
    ASSERT_EQ(c.target_seq, good.seq);
    if (rows.empty() || rows.back() != c.path_row) rows.push_back(c.path_row);
  }
  // In order, from the first to the last; a row passed within a period
  // while the schedule catches up is answered by no command of its own.
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front(), 0);
  EXPECT_EQ(rows.back(), n - 1);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_GT(rows[i], rows[i - 1]);
    EXPECT_LE(rows[i], rows[i - 1] + 2);
  }
  EXPECT_EQ(listener.counterAfterNextStats("paths_planned"), 1);
  EXPECT_EQ(listener.counterAfterNextStats("paths_played"), 1);
  ASSERT_FALSE(cs.empty());
  EXPECT_TRUE(cs.back().holding) << "still moving after the path";
  for (int j = 0; j < cs.back().num_joints; ++j) EXPECT_EQ(cs.back().joint_velocity[j], 0.0);
  EXPECT_EQ(waitpid(daemon, nullptr, WNOHANG), 0) << "the daemon died";
}

// SIGTERM while a path is being planned (a full-range Justin path takes
// minutes): the plan cannot be interrupted, so the daemon abandons it, says
// so, prints its latency table and exits 0 without waiting for it.
TEST_F(DaemonOverLcm, ShutdownWhilePlanningAbandonsThePlanAndExitsCleanly) {
  workloads::PathOptions po;
  po.kind = workloads::PathKind::kFullRange;
  po.duration_s = 20.0;
  po.seed = 1;
  const workloads::JointPath path(*model, po);
  const int n = path.numSamples(), na = model->num_arms;
  const std::vector<Pose<double>> poses = workloads::pathTargets(*model, path);
  hrik_lcm::tcp_path_t m;
  rt::encodePath(*model, poses.data(), n, 1, realtimeUs(), 10000, m);
  listener.lcm().publish("HRIK_TCP_PATH", &m);
  ASSERT_EQ(listener.counterReaching("paths_accepted", 1), 1);
  ASSERT_EQ(listener.counterAfterNextStats("paths_planned"), 0) << "planned already: nothing to abandon";
  kill(daemon, SIGTERM);
  EXPECT_EQ(waitExit(daemon, 30), 0) << "the daemon waited for the plan, or failed";
  daemon = -1;
  std::ifstream out(out_file);
  std::stringstream text;
  text << out.rdbuf();
  EXPECT_NE(text.str().find("a path being planned was abandoned"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("latency over"), std::string::npos) << text.str();
}

}  // namespace
}  // namespace hrik
