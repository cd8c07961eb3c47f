// hrik_tracking_client: a user's program tracking a path through hrikd over
// LCM, as an outsider sees it. Streams the TCP targets of one tracking path
// (tracking_paths.h) at 100 Hz, records every 1 kHz joint command the daemon
// sends back, and reports what the robot would have done: how many targets
// were solved, when tracking began, and how far the commanded TCPs (forward
// kinematics of each command) were from the target path, lag excluded: the
// distance to the nearest point of the last 0.5 s of the path, every arm at
// the same instant. Also checks every command's limits.
//
//   hrik_tracking_client [--model FILE] [--kind tame|full-range|singular] [--seed S]
//       [--duration S] [--lcm-url URL] [--settle S] [--markdown FILE] [--label TEXT]
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hrik_lcm/joint_command_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/clock.h"
#include "hrik_rt/lcm_bridge.h"
#include "latency_stats.h"
#include "main_guard.h"
#include "model_dir.h"
#include "options.h"
#include "hrik/loader/model_loader.h"
#include "hrik/workloads/tracking_paths.h"

namespace {

using namespace hrik;
using namespace hrik::workloads;

struct Options {
  std::string model = tools::shippedModelDir() + "/justin.yaml";
  PathKind kind = PathKind::kTame;
  std::uint64_t seed = 1;
  double duration = 60, settle = 1.0, window = 0.5;
  std::string url = rt::kDefaultLcmUrl, markdown, label;
};

constexpr const char* kUsage =
    "usage: hrik_tracking_client [--model FILE] [--kind tame|full-range|singular] [--seed S]\n"
    "         [--duration S] [--lcm-url URL] [--settle S] [--markdown FILE] [--label TEXT]\n";

Options parse(int argc, char** argv) {
  Options o;
  tools::Options cli("hrik_tracking_client", kUsage);
  cli.text("--model", &o.model);
  cli.custom("--kind", [&](const std::string& v, std::string* error) {
    if (pathKindFromName(v, &o.kind)) return true;
    *error = "tame, full-range or singular";
    return false;
  });
  cli.unsignedInteger("--seed", &o.seed);
  cli.number("--duration", &o.duration, 1.0, 1e6);
  cli.number("--settle", &o.settle, 0.0, 60.0);
  cli.text("--lcm-url", &o.url);
  cli.text("--markdown", &o.markdown);
  cli.text("--label", &o.label);
  cli.parse(argc, argv);
  return o;
}

struct Command {
  std::int64_t utime;
  JointVector<double> q, v;
  std::int64_t target_seq;
  int status;
  bool holding;
};

class Recorder {
 public:
  static void onRaw(const lcm::ReceiveBuffer* rbuf, const std::string&, Recorder* self) {
    hrik_lcm::joint_command_t c;
    const int size = static_cast<int>(rbuf->data_size);
    if (c.decode(rbuf->data, 0, size) != size) return;
    Command k{c.utime, {}, {}, c.target_seq, c.status, c.holding};
    for (int j = 0; j < c.num_joints && j < kMaxJoints; ++j) k.q[j] = c.joint_position[j], k.v[j] = c.joint_velocity[j];
    std::lock_guard<std::mutex> l(self->m_);
    self->commands_.push_back(k);
  }
  std::vector<Command> take() {
    std::lock_guard<std::mutex> l(m_);
    return commands_;
  }
  std::size_t count() {
    std::lock_guard<std::mutex> l(m_);
    return commands_.size();
  }

 private:
  std::mutex m_;
  std::vector<Command> commands_;
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
  LoadError err;
  const auto model = loadModel(o.model, &err);
  if (!model) {
    std::fprintf(stderr, "hrik_tracking_client: %s\n", err.what().c_str());
    return 2;
  }
  const Model& m = *model;
  PathOptions po;
  po.kind = o.kind;
  po.seed = o.seed;
  po.duration_s = o.duration;
  const JointPath path(m, po);

  lcm::LCM lcm(o.url);
  if (!lcm.good()) {
    std::fprintf(stderr, "hrik_tracking_client: LCM: cannot open '%s'\n", o.url.c_str());
    return 2;
  }
  Recorder recorder;
  lcm.subscribeFunction("HRIK_JOINT_COMMAND", &Recorder::onRaw, &recorder);
  std::atomic<bool> stop{false};
  std::thread listener([&] {
    while (!stop) lcm.handleTimeout(5);
  });
  // The daemon is up once it commands.
  for (int i = 0; i < 1000 && recorder.count() == 0; ++i) rt::sleepUntil(rt::monotonicNs() + 10000000);
  if (recorder.count() == 0) {
    stop = true;
    listener.join();
    std::fprintf(stderr, "hrik_tracking_client: no joint command from the daemon within 10 s\n");
    return 1;
  }

  // Stream: target k at t0 + 10 k ms, stamped when sent.
  lcm::LCM sender(o.url);
  hrik_lcm::tcp_targets_t msg{};
  msg.num_arms = static_cast<int8_t>(m.num_arms);
  for (int a = 0; a < m.num_arms; ++a) {
    msg.arm_name.push_back(std::string(m.arms[a].name.view()));
    msg.active.push_back(true);
    msg.position.push_back(std::vector<double>(3));
    msg.orientation.push_back(std::vector<double>(4));
  }
  const int n = path.numSamples();
  std::vector<std::int64_t> sent_utime(n);
  const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / po.rate_hz);
  const std::int64_t t0 = rt::monotonicNs() + 20000000;
  for (int k = 0; k < n; ++k) {
    rt::sleepUntil(t0 + k * period_ns);
    const auto poses = tcpPoses(m, path.sample(k));
    for (int a = 0; a < m.num_arms; ++a) {
      const Eigen::Quaterniond q(poses[a].R);
      for (int i = 0; i < 3; ++i) msg.position[a][i] = poses[a].p[i];
      msg.orientation[a] = {q.w(), q.x(), q.y(), q.z()};
    }
    msg.seq = k + 1;
    msg.utime = sent_utime[k] = rt::realtimeUs();
    sender.publish("HRIK_TCP_TARGETS", &msg);
  }
  rt::sleepUntil(rt::monotonicNs() + static_cast<std::int64_t>(o.settle * 1e9));
  stop = true;
  listener.join();
  const std::vector<Command> commands = recorder.take();

  // The path's TCPs at 1 kHz, for the nearest-point search.
  const double fine = 1e-3;
  const int nf = static_cast<int>(o.duration / fine) + 1;
  std::vector<std::array<Pose<double>, kMaxArms>> tcp(nf);
  for (int i = 0; i < nf; ++i) tcp[i] = tcpPoses(m, path.at(i * fine));

  // Per target: the status of the last command that answered it.
  std::map<std::int64_t, int> status_of;
  std::int64_t acquired_utime = -1;
  for (const Command& c : commands) {
    if (c.target_seq < 1) continue;
    status_of[c.target_seq] = c.status;
    if (acquired_utime < 0 && c.status == hrik_lcm::joint_command_t::STATUS_SOLVED) acquired_utime = c.utime;
  }
  int solved = 0, unreachable = 0, answered = 0;
  for (const auto& [seq, status] : status_of) {
    ++answered;
    solved += status == hrik_lcm::joint_command_t::STATUS_SOLVED;
    unreachable += status == hrik_lcm::joint_command_t::STATUS_UNREACHABLE;
  }

  std::vector<double> distance_mm;
  double worst_speed = 0, worst_limit = 0;
  int over_1mm = 0, over_20mm = 0;
  const Command* before = nullptr;
  for (const Command& c : commands) {
    for (int j = 0; j < m.num_joints; ++j) {
      const double vmax = m.joints[j].velocity;
      if (std::isfinite(vmax) && vmax > 0) worst_speed = std::max(worst_speed, std::abs(c.v[j]) / vmax);
    }
    worst_limit = std::max(worst_limit, limitViolation(m, c.q.data()));
    before = &c;
    if (acquired_utime < 0 || c.utime < acquired_utime) continue;
    const double t = (c.utime - sent_utime[0]) * 1e-6;
    if (t > o.duration + o.window) continue;  // the path has ended
    const auto at = tcpPoses(m, c.q);
    const int hi = std::min(nf - 1, static_cast<int>(t / fine));
    const int lo = std::max(0, static_cast<int>((t - o.window) / fine));
    double best = INFINITY;
    for (int i = lo; i <= hi; ++i) {
      double worst = 0;
      for (int a = 0; a < m.num_arms; ++a) worst = std::max(worst, (at[a].p - tcp[i][a].p).norm());
      best = std::min(best, worst);
    }
    if (!std::isfinite(best)) continue;
    distance_mm.push_back(1e3 * best);
    over_1mm += best > 1e-3;
    over_20mm += best > 20e-3;
  }
  (void)before;

  std::string row = "| " + (o.label.empty() ? std::string(m.name.c_str()) : o.label) + " | " + toString(o.kind) + " " +
                    std::to_string(o.seed) + " | " + std::to_string(n) + " | " +
                    fmt("%.2f %%", 100.0 * solved / std::max(1, n)) + " | " + std::to_string(unreachable) + " | " +
                    (acquired_utime < 0 ? std::string("never") : fmt("%.2f", (acquired_utime - sent_utime[0]) * 1e-6)) +
                    " | ";
  if (distance_mm.empty()) {
    row += "- | - | - |";
  } else {
    const bench::LatencySummary d = bench::summarize(distance_mm);
    row += fmt("%.3f", d.median) + " / " + fmt("%.3f", d.p99) + " / " + fmt("%.3f", d.p999) + " / " +
           fmt("%.1f", d.max) + " | " + fmt("%.2f %%", 100.0 * over_1mm / distance_mm.size()) + " | " +
           fmt("%.2f %%", 100.0 * over_20mm / distance_mm.size()) + " |";
  }
  row += " " + fmt("%.3f", worst_speed) + " | " + fmt("%.1e", worst_limit) + " |\n";
  const std::string header =
      "| model | path | targets | solved | unreachable | tracking from (s) | commanded TCP to path (mm): median / p99 / "
      "p99.9 / max | > 1 mm | > 20 mm | max speed / limit | max limit violation (rad) |\n"
      "|---|---|---:|---:|---:|---:|---|---:|---:|---:|---:|\n";
  std::fputs((header + row).c_str(), stdout);
  if (!o.markdown.empty()) {
    const bool fresh = !std::ifstream(o.markdown).good();
    std::ofstream f(o.markdown, std::ios::app);
    if (fresh) f << header;
    f << row;
  }
  std::fprintf(stderr, "hrik_tracking_client: %zu commands, %d targets answered\n", commands.size(), answered);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::guardedMain("hrik_tracking_client", argc, argv, run); }
