// Writes one message of each of our LCM types, encoded by the C++ code the
// daemon and the senders publish with (the targets by rt::encodeTargets from
// the tray demo, the others filled here with distinct values, all encoded by
// lcm-gen's C++ encoders), as OUT_DIR/<type>.bin, and every field's value as
// OUT_DIR/<type>.expected: one `field=value` a line, sorted, integers in
// decimal (booleans: 0/1), doubles and floats as the hex of their bits.
// DecodeMessages.java prints the same from the jar's decoders.
// Usage: encode_messages MODEL OUT_DIR
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "hrik/loader/model_loader.h"
#include "hrik_lcm/joint_command_t.hpp"
#include "hrik_lcm/joint_state_t.hpp"
#include "hrik_lcm/latency_histogram_t.hpp"
#include "hrik_lcm/rt_stats_t.hpp"
#include "hrik_lcm/tcp_path_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/target_message.h"

namespace {

using namespace hrik;

class Fields {
 public:
  void add(const std::string& name, std::int64_t v) { put(name, std::to_string(v)); }
  void add(const std::string& name, std::int32_t v) { add(name, static_cast<std::int64_t>(v)); }
  void add(const std::string& name, std::int16_t v) { add(name, static_cast<std::int64_t>(v)); }
  void add(const std::string& name, std::int8_t v) { add(name, static_cast<std::int64_t>(v)); }
  void add(const std::string& name, bool v) { put(name, v ? "1" : "0"); }
  void add(const std::string& name, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    char text[32];
    std::snprintf(text, sizeof text, "%016" PRIx64, bits);
    put(name, text);
  }
  void add(const std::string& name, float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    char text[16];
    std::snprintf(text, sizeof text, "%08" PRIx32, bits);
    put(name, text);
  }
  void add(const std::string& name, const std::string& v) { put(name, v); }
  template <class T>
  void add(const std::string& name, const std::vector<T>& v) {
    for (std::size_t i = 0; i < v.size(); ++i) add(name + "[" + std::to_string(i) + "]", static_cast<T>(v[i]));
  }
  template <class T>
  void add(const std::string& name, const std::vector<std::vector<T>>& v) {
    for (std::size_t i = 0; i < v.size(); ++i) add(name + "[" + std::to_string(i) + "]", v[i]);
  }
  const std::set<std::string>& lines() const { return lines_; }

 private:
  void put(const std::string& name, const std::string& value) { lines_.insert(name + "=" + value); }
  std::set<std::string> lines_;
};

void addHistogram(Fields& f, const std::string& prefix, const hrik_lcm::latency_histogram_t& h) {
  f.add(prefix + "name", h.name);
  f.add(prefix + "count", h.count);
  f.add(prefix + "min_us", h.min_us);
  f.add(prefix + "mean_us", h.mean_us);
  f.add(prefix + "p50_us", h.p50_us);
  f.add(prefix + "p99_us", h.p99_us);
  f.add(prefix + "p999_us", h.p999_us);
  f.add(prefix + "max_us", h.max_us);
  f.add(prefix + "budget_us", h.budget_us);
  f.add(prefix + "deadline_misses", h.deadline_misses);
  f.add(prefix + "num_buckets", h.num_buckets);
  f.add(prefix + "bucket_upper_us", h.bucket_upper_us);
  f.add(prefix + "bucket_count", h.bucket_count);
}

hrik_lcm::latency_histogram_t histogram(const char* name, int seed) {
  hrik_lcm::latency_histogram_t h;
  h.name = name;
  h.count = 1000003 + seed;
  h.min_us = 0.125 * seed;
  h.mean_us = 1.0 / 3.0 + seed;
  h.p50_us = 2.5 + seed;
  h.p99_us = 14.1 + seed;
  h.p999_us = 270.3 + seed;
  h.max_us = 1e5 + seed;
  h.budget_us = 1000;
  h.deadline_misses = 291 + seed;
  h.num_buckets = 3;
  h.bucket_upper_us = {1.0, 10.0, -0.0};
  h.bucket_count = {5, -7, INT64_MAX - seed};
  return h;
}

template <class Message>
bool write(const std::string& dir, const char* type, const Message& msg, const Fields& fields) {
  std::vector<char> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  if (msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())) != static_cast<int>(bytes.size())) return false;
  std::ofstream(dir + "/" + type + ".bin", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  std::ofstream expected(dir + "/" + type + ".expected");
  for (const std::string& line : fields.lines()) expected << line << "\n";
  return static_cast<bool>(expected);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: encode_messages MODEL OUT_DIR\n");
    return 2;
  }
  LoadError error;
  const std::unique_ptr<Model> model = loadModel(argv[1], &error);
  if (!model) {
    std::fprintf(stderr, "encode_messages: %s\n", error.what().c_str());
    return 2;
  }
  const std::string dir = argv[2];
  bool ok = true;

  {  // The daemon's demo targets at 1.25 s, the left arm inactive.
    Pose<double> poses[kMaxArms];
    rt::TrayDemo(*model).targetsAt(1.25, poses);
    bool active[kMaxArms] = {true, false};
    hrik_lcm::tcp_targets_t m;
    rt::encodeTargets(*model, poses, active, 4242, 1766300000123456, m);
    m.max_iterations = 25;
    m.restarts = -1;
    Fields f;
    f.add("utime", m.utime);
    f.add("seq", m.seq);
    f.add("num_arms", m.num_arms);
    f.add("arm_name", m.arm_name);
    f.add("active", m.active);
    f.add("position", m.position);
    f.add("orientation", m.orientation);
    f.add("max_iterations", m.max_iterations);
    f.add("restarts", m.restarts);
    ok = write(dir, "tcp_targets_t", m, f) && ok;
  }
  {  // Three targets of the demo, 10 ms apart, every arm.
    const rt::TrayDemo demo(*model);
    std::vector<Pose<double>> poses(3 * static_cast<std::size_t>(model->num_arms));
    for (int t = 0; t < 3; ++t) demo.targetsAt(0.5 + 0.01 * t, &poses[static_cast<std::size_t>(t) * model->num_arms]);
    hrik_lcm::tcp_path_t m;
    rt::encodePath(*model, poses.data(), 3, 77, 1766300000654321, 10000, m);
    Fields f;
    f.add("utime", m.utime);
    f.add("seq", m.seq);
    f.add("period_us", m.period_us);
    f.add("num_arms", m.num_arms);
    f.add("arm_name", m.arm_name);
    f.add("num_targets", m.num_targets);
    f.add("position", m.position);
    f.add("orientation", m.orientation);
    ok = write(dir, "tcp_path_t", m, f) && ok;
  }
  {
    hrik_lcm::joint_state_t m;
    m.utime = -17;
    m.num_joints = 3;
    // An empty name too. (Not a non-ASCII one: LCM 1.3's Java decoders read a
    // string's bytes as Latin-1, so lcm-spy shows UTF-8 names garbled.)
    m.joint_name = {"torso_1", "", "right_elbow"};
    m.joint_position = {0.1, -3.14159, 1e-300};
    m.joint_velocity = {-0.0, 2.0, 1e300};
    Fields f;
    f.add("utime", m.utime);
    f.add("num_joints", m.num_joints);
    f.add("joint_name", m.joint_name);
    f.add("joint_position", m.joint_position);
    f.add("joint_velocity", m.joint_velocity);
    ok = write(dir, "joint_state_t", m, f) && ok;
  }
  {
    hrik_lcm::joint_command_t m;
    m.utime = 1766300000999999;
    m.tick = 123456789012;
    m.num_joints = 2;
    m.joint_name = {"right_1", "left_7"};
    m.joint_position = {0.5, -0.25};
    m.joint_velocity = {1.5, -2.75};
    m.target_seq = -1;
    m.target_utime = 1766300000000001;
    m.path_row = 1999;
    m.status = hrik_lcm::joint_command_t::STATUS_RECONFIGURATION;
    m.holding = false;
    m.reconfiguring = true;
    m.iterations = 31;
    m.restarts = 2;
    m.solve_time_us = 4.3f;
    m.tcp_position_error = 1e-9f;
    m.tcp_rotation_error = -0.0f;
    Fields f;
    f.add("utime", m.utime);
    f.add("tick", m.tick);
    f.add("num_joints", m.num_joints);
    f.add("joint_name", m.joint_name);
    f.add("joint_position", m.joint_position);
    f.add("joint_velocity", m.joint_velocity);
    f.add("target_seq", m.target_seq);
    f.add("target_utime", m.target_utime);
    f.add("path_row", m.path_row);
    f.add("status", m.status);
    f.add("holding", static_cast<bool>(m.holding));
    f.add("reconfiguring", static_cast<bool>(m.reconfiguring));
    f.add("iterations", m.iterations);
    f.add("restarts", m.restarts);
    f.add("solve_time_us", m.solve_time_us);
    f.add("tcp_position_error", m.tcp_position_error);
    f.add("tcp_rotation_error", m.tcp_rotation_error);
    ok = write(dir, "joint_command_t", m, f) && ok;
  }
  {
    const hrik_lcm::latency_histogram_t m = histogram("ik_compute", 0);
    Fields f;
    addHistogram(f, "", m);
    ok = write(dir, "latency_histogram_t", m, f) && ok;
  }
  {
    hrik_lcm::rt_stats_t m;
    m.utime = 1766300001000000;
    m.uptime_s = 600.001;
    m.realtime_scheduling = true;
    m.memory_locked = false;
    m.holding = true;
    m.num_histograms = 2;
    m.histogram = {histogram("loop_jitter", 1), histogram("end_to_end", 2)};
    m.num_counters = 2;
    m.counter_name = {"targets_received", "socket_drops"};
    m.counter_value = {60003, 0};
    Fields f;
    f.add("utime", m.utime);
    f.add("uptime_s", m.uptime_s);
    f.add("realtime_scheduling", static_cast<bool>(m.realtime_scheduling));
    f.add("memory_locked", static_cast<bool>(m.memory_locked));
    f.add("holding", static_cast<bool>(m.holding));
    f.add("num_histograms", m.num_histograms);
    for (int i = 0; i < m.num_histograms; ++i) addHistogram(f, "histogram[" + std::to_string(i) + "].", m.histogram[i]);
    f.add("num_counters", m.num_counters);
    f.add("counter_name", m.counter_name);
    f.add("counter_value", m.counter_value);
    ok = write(dir, "rt_stats_t", m, f) && ok;
  }
  if (!ok) std::fprintf(stderr, "encode_messages: could not write the messages into %s\n", dir.c_str());
  return ok ? 0 : 2;
}
