// hrik_tracking_client: a user's program tracking a path through hrikd over
// LCM, as an outsider sees it. Streams the TCP targets of one tracking path
// (tracking_paths.h) at 100 Hz, records every 1 kHz joint command the daemon
// sends back, and reports what the robot would have done: how many targets
// were solved or reported as reconfigurations, when tracking began and when
// the command was first in step (unflagged), the share of commands flagged
// `reconfiguring`, the jumps of the commanded motion (a joint moving beyond
// its step bound over one IK period) flagged and unflagged, and how far the
// commanded TCPs (forward kinematics of each command) were from the target
// path, lag excluded: the distance to the nearest point of the last 0.5 s of
// the path, every arm at the same instant, over the unflagged commands and
// over every command. Also checks every command's limits.
//
// With --ahead the path is sent as one message (tcp_path_t) instead: the
// daemon plans it, then plays it one target per IK period from its first
// row, once the command is there. Times then count from the first command
// playing it, a command's place on the path by the row it answers; the
// time before (planning) is reported.
//
//   hrik_tracking_client [--model FILE] [--kind tame|full-range|singular] [--seed S]
//       [--duration S] [--lcm-url URL] [--settle S] [--ahead [--plan-timeout S]] [--markdown FILE] [--label TEXT]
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
#include "hrik_lcm/tcp_path_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/clock.h"
#include "hrik_rt/lcm_bridge.h"
#include "hrik_rt/target_message.h"
#include "latency_stats.h"
#include "main_guard.h"
#include "model_dir.h"
#include "options.h"
#include "tracking_metrics.h"
#include "hrik/loader/model_loader.h"
#include "hrik/solve/continuity.h"
#include "hrik/workloads/tracking_paths.h"

namespace {

using namespace hrik;
using namespace hrik::workloads;

struct Options {
  std::string model = tools::shippedModelDir() + "/justin.yaml";
  PathKind kind = PathKind::kTame;
  std::uint64_t seed = 1;
  double duration = 60, settle = 1.0, window = 0.5;
  bool ahead = false;
  double plan_timeout = 600;
  std::string url = rt::kDefaultLcmUrl, markdown, label;
};

constexpr const char* kUsage =
    "usage: hrik_tracking_client [--model FILE] [--kind tame|full-range|singular] [--seed S]\n"
    "         [--duration S] [--lcm-url URL] [--settle S] [--ahead [--plan-timeout S]] [--markdown FILE]\n"
    "         [--label TEXT]\n";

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
  cli.flag("--ahead", &o.ahead);
  cli.number("--plan-timeout", &o.plan_timeout, 1.0, 1e5);
  cli.text("--markdown", &o.markdown);
  cli.text("--label", &o.label);
  cli.parse(argc, argv);
  return o;
}

struct Command {
  std::int64_t utime, tick;
  JointVector<double> q, v;
  std::int64_t target_seq;
  int path_row;
  int status;
  bool holding, reconfiguring;
};

class Recorder {
 public:
  static void onRaw(const lcm::ReceiveBuffer* rbuf, const std::string&, Recorder* self) {
    hrik_lcm::joint_command_t c;
    const int size = static_cast<int>(rbuf->data_size);
    if (c.decode(rbuf->data, 0, size) != size) return;
    Command k{c.utime, c.tick, {}, {}, c.target_seq, c.path_row, c.status, c.holding != 0, c.reconfiguring != 0};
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
  // The highest path row a command answered (-1: none).
  int lastRow() {
    std::lock_guard<std::mutex> l(m_);
    int row = -1;
    for (auto it = commands_.rbegin(); it != commands_.rend() && row < 0; ++it) row = it->path_row;
    return row;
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
  double planning_s = -1;  // --ahead: from sending the path to its first row's command
  if (o.ahead) {
    const std::vector<Pose<double>> poses = pathTargets(m, path);
    hrik_lcm::tcp_path_t whole;
    const std::int64_t sent = rt::realtimeUs();
    rt::encodePath(m, poses.data(), n, 1, sent, static_cast<std::int32_t>(period_ns / 1000), whole);
    sender.publish("HRIK_TCP_PATH", &whole);
    // Planned and played: wait for the last row, then settle.
    const std::int64_t give_up = rt::monotonicNs() + static_cast<std::int64_t>(o.plan_timeout * 1e9);
    while (recorder.lastRow() < n - 1 && rt::monotonicNs() < give_up) rt::sleepUntil(rt::monotonicNs() + 10000000);
    for (const Command& c : recorder.take())
      if (c.path_row == 0) {
        // Row k's goal is commanded from then on, as target k of a stream sent one IK period before.
        for (int k = 0; k < n; ++k) sent_utime[k] = c.utime - period_ns / 1000 + k * (period_ns / 1000);
        planning_s = (c.utime - sent) * 1e-6;
        break;
      }
    if (planning_s < 0) std::fprintf(stderr, "hrik_tracking_client: the path was not played within %g s\n", o.plan_timeout);
  }
  for (int k = 0; k < n && !o.ahead; ++k) {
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

  const PathTcps path_tcps(m, path);

  // Per target: the status of the last command that answered it.
  using C = hrik_lcm::joint_command_t;
  std::map<std::int64_t, int> status_of;
  std::int64_t acquired_utime = -1, in_step_utime = -1;
  int flagged_commands = 0;
  std::size_t considered = 0;
  int last_row = -1;
  for (const Command& c : commands) {
    if (o.ahead && c.path_row < 0) continue;  // before the path: the daemon's start
    ++considered;
    flagged_commands += c.reconfiguring;
    if (c.target_seq < 1) continue;
    // Rows a played path passed within a period (catching up) are answered
    // by the command that passed them (its status covers them).
    if (o.ahead)
      for (int r = last_row + 1; r < c.path_row; ++r) status_of[r + 1] = c.status;
    if (o.ahead) last_row = std::max(last_row, c.path_row);
    status_of[o.ahead ? c.path_row + 1 : c.target_seq] = c.status;
    if (acquired_utime < 0 && c.status == C::STATUS_SOLVED) acquired_utime = c.utime;
    if (acquired_utime >= 0 && in_step_utime < 0 && !c.reconfiguring) in_step_utime = c.utime;
  }
  int solved = 0, reconfiguration = 0, unreachable = 0, answered = 0;
  for (const auto& [seq, status] : status_of) {
    ++answered;
    solved += status == C::STATUS_SOLVED;
    reconfiguration += status == C::STATUS_RECONFIGURATION;
    unreachable += status == C::STATUS_UNREACHABLE;
  }

  // Jumps of the commanded motion: a joint moving further over one IK
  // period (10 loop ticks) than its step bound, the one the solvers keep.
  // Each run of such windows is one jump, unflagged if any command in it
  // was not flagged (reconfiguring): the robot program was not told.
  const Continuity continuity;
  const int ticks_per_period = static_cast<int>(std::lround(continuity.period / 1e-3));
  int flagged_jumps = 0, unflagged_jumps = 0;
  bool in_jump = false, jump_unflagged = false;
  auto endJump = [&] {
    if (in_jump) (jump_unflagged ? unflagged_jumps : flagged_jumps) += 1;
    in_jump = jump_unflagged = false;
  };
  for (std::size_t i = static_cast<std::size_t>(ticks_per_period); i < commands.size(); ++i) {
    const Command &c = commands[i], &before = commands[i - ticks_per_period];
    if (c.tick - before.tick != ticks_per_period) {  // a command lost in between: no window here
      endJump();
      continue;
    }
    const bool jump = workloads::stepBetween(m, before.q, c.q, continuity).jump;
    if (!jump) {
      endJump();
      continue;
    }
    in_jump = true;
    for (std::size_t k = i - ticks_per_period; k <= i; ++k) jump_unflagged = jump_unflagged || !commands[k].reconfiguring;
  }
  endJump();

  // When each row of a played path was first answered.
  std::vector<std::int64_t> row_first_utime(n, -1);
  for (const Command& c : commands)
    if (c.path_row >= 0 && c.path_row < n && row_first_utime[c.path_row] < 0) row_first_utime[c.path_row] = c.utime;
  // The commanded TCPs against the path, from the first solved target on:
  // every command, and the commands not flagged.
  std::vector<double> all_mm, unflagged_mm, tracking_mm;
  double worst_speed = 0, worst_limit = 0;
  int over_1mm = 0, over_20mm = 0;
  for (const Command& c : commands) {
    if (o.ahead && (planning_s < 0 || c.utime < sent_utime[0])) continue;
    for (int j = 0; j < m.num_joints; ++j) {
      const double vmax = m.joints[j].velocity;
      if (std::isfinite(vmax) && vmax > 0) worst_speed = std::max(worst_speed, std::abs(c.v[j]) / vmax);
    }
    worst_limit = std::max(worst_limit, limitViolation(m, c.q.data()));
    if (acquired_utime < 0 || c.utime < acquired_utime) continue;
    // A played path's time is its rows': the daemon holds its first row until
    // the command is there, so row k is at k periods, plus the time since it
    // was first answered, up to a period but after the last row (longer is
    // the wait at the first row; after the last the path has ended, as a
    // stream's does).
    const double period_s = period_ns * 1e-9;
    const double since = c.path_row >= 0 ? (c.utime - row_first_utime[c.path_row]) * 1e-6 : 0.0;
    const double t = o.ahead && c.path_row >= 0
                         ? c.path_row * period_s + (c.path_row < n - 1 ? std::min(since, period_s) : since)
                         : (c.utime - sent_utime[0]) * 1e-6;
    if (t > o.duration + o.window) continue;  // the path has ended
    const double best = path_tcps.distance(c.q, t, o.window);
    if (!std::isfinite(best)) continue;
    all_mm.push_back(1e3 * best);
    if (c.reconfiguring) continue;
    unflagged_mm.push_back(1e3 * best);
    // What the daemon calls tracking: its answer solved, no flagged move,
    // no watchdog stop (a held reconfiguration stands still, off the path).
    if (c.status == C::STATUS_SOLVED && !c.holding) tracking_mm.push_back(1e3 * best);
    over_1mm += best > 1e-3;
    over_20mm += best > 20e-3;
  }

  const auto seconds = [&](std::int64_t utime) {
    return utime < 0 ? std::string("never") : fmt("%.2f", (utime - sent_utime[0]) * 1e-6);
  };
  const auto distances = [&](const std::vector<double>& mm) {
    if (mm.empty()) return std::string("-");
    const bench::LatencySummary d = bench::summarize(mm);
    return fmt("%.3f", d.median) + " / " + fmt("%.3f", d.p99) + " / " + fmt("%.3f", d.p999) + " / " + fmt("%.1f", d.max);
  };
  const auto share = [&](int k, std::size_t n) { return n == 0 ? std::string("-") : fmt("%.2f %%", 100.0 * k / n); };
  const std::string row =
      "| " + (o.label.empty() ? std::string(m.name.c_str()) : o.label) + " | " + toString(o.kind) + " " +
      std::to_string(o.seed) + " | " + std::to_string(n) + " | " + fmt("%.2f %%", 100.0 * solved / std::max(1, n)) +
      " | " + std::to_string(reconfiguration) + " | " + std::to_string(unreachable) + " | " + seconds(acquired_utime) +
      " | " + seconds(in_step_utime) + " | " + share(flagged_commands, considered) + " | " +
      std::to_string(flagged_jumps) + " / " + std::to_string(unflagged_jumps) + " | " + distances(unflagged_mm) +
      " | " + share(over_1mm, unflagged_mm.size()) + " | " + share(over_20mm, unflagged_mm.size()) + " | " +
      distances(all_mm) + " | " + distances(tracking_mm) + " | " + fmt("%.3f", worst_speed) + " | " + fmt("%.1e", worst_limit) + " |\n";
  const std::string header =
      "| model | path | targets | solved | reconfiguration | unreachable | tracking from (s) | in step from (s) | "
      "flagged commands | commanded jumps: flagged / unflagged | commanded TCP to path (mm), unflagged commands: "
      "median / p99 / p99.9 / max | > 1 mm | > 20 mm | every command: median / p99 / p99.9 / max | "
      "tracking (solved, unflagged, not held): median / p99 / p99.9 / max | "
      "max speed / limit | max limit violation (rad) |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---|---|---:|---:|\n";
  std::fputs((header + row).c_str(), stdout);
  if (!o.markdown.empty()) {
    const bool fresh = !std::ifstream(o.markdown).good();
    std::ofstream f(o.markdown, std::ios::app);
    if (fresh) f << header;
    f << row;
  }
  std::fprintf(stderr, "hrik_tracking_client: %zu commands, %d targets answered", commands.size(), answered);
  if (o.ahead) {
    // How late the rows were commanded on the path's own clock, from the
    // first row answered on the path (after the move onto it, if any).
    double late_s = 0;
    int on_row = -1;
    std::int64_t on_utime = 0;
    for (const Command& c : commands)
      if (c.path_row >= 1 && c.path_row < n && !c.reconfiguring) {
        on_row = c.path_row, on_utime = c.utime;
        break;
      }
    for (int r = on_row + 1; on_row >= 0 && r < n; ++r)
      if (row_first_utime[r] >= 0)
        late_s = std::max(late_s, (row_first_utime[r] - on_utime) * 1e-6 - (r - on_row) * period_ns * 1e-9);
    std::fprintf(stderr, ", the path's first row commanded %.2f s after it was sent, its rows up to %.2f s late", planning_s,
                 late_s);
  }
  std::fprintf(stderr, "\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::guardedMain("hrik_tracking_client", argc, argv, run); }
