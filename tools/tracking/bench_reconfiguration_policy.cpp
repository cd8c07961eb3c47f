// The daemon's IK task (hrik_rt/ik_task.h) along tracking paths, offline and
// deterministic: one target every 10 ms, a deadline that never passes, the
// task starting where hrikd starts (the model's home) and acquiring the
// first target, as the daemon does. What it reports is what the task hands
// the interpolator, per policy and follow limit: answers followed in step,
// near misses followed flagged, reconfigurations held (the command standing
// still while the path moves on), flagged moves and how far they go (in step
// bounds, summed and largest), and unreachable answers. Then the whole
// runtime (IK task, interpolator, 1 kHz loop) on a clock of its own
// (Runtime::runCycle, targets between IK cycles), for what the robot gets:
// the share of commands flagged `reconfiguring`, the share answering a held
// reconfiguration, and the commanded TCPs' distance from the path, lag
// excluded (workloads::PathTcps: the path every 1 ms over its last 0.5 s,
// every arm at the same instant), over every command and over the tracking
// ones (answer solved, not flagged, not held), with the share of those
// beyond 1 mm whose interpolator setpoint was on the path. Over LCM the same
// sequence depends on when each answer arrives; this one does not, so it is
// the figure to compare policies by (docs/tracking.md).
//
//   hrik_bench_reconfiguration_policy [--model FILE.yaml]... [--kinds tame,full-range,singular]
//       [--paths N] [--duration S] [--policy hold|move] [--hold-seconds S]
//       [--follow-steps N[,N...]] [--hold-end nearest|roomiest] [--config SOLVER.yaml] [--markdown FILE]
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "hrik/loader/model_loader.h"
#include "hrik/loader/solver_config.h"
#include "hrik/solve/continuity.h"
#include "hrik/workloads/tracking_paths.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/ik_task.h"
#include "hrik_rt/runtime.h"
#include "main_guard.h"
#include "options.h"
#include "tracking_options.h"
#include "tracking_metrics.h"

namespace {

using namespace hrik;
using namespace hrik::workloads;

struct Options {
  std::vector<std::string> models;
  std::vector<PathKind> kinds{PathKind::kTame, PathKind::kFullRange};
  int paths = 12;
  double duration = 20;
  rt::ReconfigurationPolicy policy = rt::ReconfigurationPolicy::kHold;
  std::int64_t hold_ns = rt::kDefaultHoldNs;
  std::vector<double> follow_steps{1.0, rt::kDefaultFollowSteps};
  rt::HoldEnd hold_end = rt::HoldEnd::kRoomiest;
  std::string config;  // solver configuration, as hrikd's --config; empty: the defaults
  std::string markdown;
};

constexpr const char* kUsage =
    "usage: hrik_bench_reconfiguration_policy [--model FILE.yaml]... [--kinds tame,full-range,singular]\n"
    "         [--paths N] [--duration S] [--policy hold|move] [--hold-seconds S]\n"
    "         [--follow-steps N[,N...]] [--hold-end nearest|roomiest] [--config SOLVER.yaml] [--markdown FILE]\n";

Options parse(int argc, char** argv) {
  Options o;
  tools::Options cli("hrik_bench_reconfiguration_policy", kUsage);
  tools::addModelsOption(cli, &o.models);
  tools::addKindsOption(cli, &o.kinds);
  cli.integer("--paths", &o.paths, 1, 100000);
  cli.number("--duration", &o.duration, 1.0, 1e6);
  cli.custom("--policy", [&](const std::string& v, std::string* error) {
    return rt::reconfigurationPolicyFromName(v.c_str(), &o.policy) || (*error = "hold or move", false);
  });
  cli.custom("--hold-seconds", [&](const std::string& v, std::string* error) {
    double s;
    if (!tools::parseNumber(v, &s) || !(s >= 0 && s <= 1e6)) return *error = "a number in [0, 1000000]", false;
    o.hold_ns = static_cast<std::int64_t>(s * 1e9);
    return true;
  });
  cli.custom("--follow-steps", [&](const std::string& v, std::string* error) {
    const bool in_range = tools::parseNumberList(v, &o.follow_steps) &&
                          std::all_of(o.follow_steps.begin(), o.follow_steps.end(),
                                      [](double x) { return x >= 1 && x <= rt::kMaxFollowSteps; });
    return in_range || (*error = "comma-separated numbers in [1, 2]", false);
  });
  cli.custom("--hold-end", [&](const std::string& v, std::string* error) {
    return rt::holdEndFromName(v.c_str(), &o.hold_end) || (*error = "nearest or roomiest", false);
  });
  cli.text("--config", &o.config);
  cli.text("--markdown", &o.markdown);
  cli.parse(argc, argv);
  if (o.models.empty())
    for (const char* m : {"justin", "lwr", "iiwa14"}) o.models.push_back(std::string(HRIK_MODEL_DIR) + "/" + m + ".yaml");
  return o;
}

// A command this close to the path (mm) counts as on it; a setpoint within
// the second, as on it for telling why a command is not.
constexpr double kOnPathMm = 1.0, kSetpointOnPathMm = 0.1;

// What the task handed the interpolator over some paths.
struct Tally {
  long answers = 0, followed = 0, near_misses = 0, held = 0, moves = 0, unreachable = 0, holds = 0;
  double move_steps = 0, largest_move = 0;  // flagged moves after the first acquisition, in step bounds
  long commands = 0, flagged_commands = 0, held_commands = 0;
  std::vector<double> tcp_mm;  // every command after the first solved answer: distance from the path
  std::vector<double> tracking_mm;  // of those, the tracking ones: answer solved, not flagged, not held
  // Tracking commands beyond 1 mm of the path, and those of them whose
  // interpolator setpoint was on it (within 0.1 mm): the command behind the
  // setpoint, not the goals or the setpoint off the path.
  long tracking_off = 0, tracking_off_setpoint_on = 0;
};

// The whole runtime along the path: 10 loop ticks of 1 ms per target, each
// target sent between IK cycles, as the daemon's LCM thread would.
void runRuntime(const Model& m, const SolverSettings& settings, const JointPath& path, const Options& o,
                double follow, Tally* t) {
  const rt::TrayDemo demo(m);
  rt::RuntimeOptions ro;
  ro.lock_memory = false;
  ro.on_reconfiguration = o.policy;
  ro.hold_ns = o.hold_ns;
  ro.follow_steps = follow;
  ro.hold_end = o.hold_end;
  const auto runtime = std::make_unique<rt::Runtime>(m, settings, ro, demo.home().data());
  const rt::NeverDeadline never;
  const PathTcps path_tcps(m, path);
  constexpr std::int64_t kMs = 1000000, kT0 = 1000000 * kMs;
  bool answered = false;
  int sent = -1;
  for (std::int64_t tick = 0; tick < 10LL * path.numSamples() + 10; ++tick) {
    if (tick % 10 == 5 && sent + 1 < path.numSamples()) {
      ++sent;
      const auto poses = tcpPoses(m, path.sample(sent));
      rt::TargetFrame& f = runtime->targetInput().writeSlot();
      f = rt::TargetFrame();
      f.seq = sent + 1;
      f.arrival_ns = kT0 + tick * kMs;
      for (int a = 0; a < m.num_arms; ++a) f.active[a] = true, f.pose[a] = poses[a];
      runtime->targetInput().publish();
    }
    runtime->runCycle(tick, kT0 + tick * kMs, never);
    rt::CommandFrame c;
    if (!runtime->popCommand(c)) continue;
    answered = answered || c.status == rt::TargetStatus::kSolved;
    if (!answered || sent < 0) continue;  // the start and the first acquisition are not tracking
    ++t->commands;
    if (c.reconfiguring) ++t->flagged_commands;
    else if (c.status == rt::TargetStatus::kReconfiguration) ++t->held_commands;
    // Against the path up to the last target sent, its last 0.5 s.
    const double mm = 1e3 * path_tcps.distance(c.q, path.timeOf(sent), 0.5);
    t->tcp_mm.push_back(mm);
    if (c.status != rt::TargetStatus::kSolved || c.reconfiguring || c.holding) continue;
    t->tracking_mm.push_back(mm);
    if (mm <= kOnPathMm) continue;
    ++t->tracking_off;
    const rt::JointInterpolator& ip = runtime->interpolator();
    if (ip.following() && 1e3 * path_tcps.distance(ip.setpoint(), path.timeOf(sent), 0.5) <= kSetpointOnPathMm)
      ++t->tracking_off_setpoint_on;
  }
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

void runPath(const Model& m, const SolverSettings& settings, const JointPath& path, const Options& o, double follow,
             Tally* t) {
  const rt::TrayDemo demo(m);
  rt::IkTask task(m, settings, demo.home().data(), o.policy, o.hold_ns, follow, o.hold_end);
  const rt::NeverDeadline never;
  rt::TargetFrame target;
  rt::IkOutput out;
  JointVector<double> goal = demo.home();
  bool acquired = false, was_holding = false;
  for (int k = 0; k < path.numSamples(); ++k) {
    const auto poses = tcpPoses(m, path.sample(k));
    for (int a = 0; a < m.num_arms; ++a) target.active[a] = true, target.pose[a] = poses[a];
    target.seq = k + 1;
    target.arrival_ns = 1000000000LL + k * 10000000LL;  // 100 Hz
    task.run(target, nullptr, never, out);
    ++t->answers;
    const double step = largestStep(m, out.q.data(), goal.data(), Continuity());
    if (!out.valid) ++t->unreachable;
    switch (out.goal) {
      case rt::GoalChange::kNone:
        if (out.status == rt::TargetStatus::kReconfiguration) ++t->held;
        break;
      case rt::GoalChange::kFollow: ++t->followed; break;
      case rt::GoalChange::kFollowFlagged: ++t->near_misses; break;
      case rt::GoalChange::kMove:
        if (acquired) {
          ++t->moves;
          t->move_steps += step;
          t->largest_move = std::max(t->largest_move, step);
        }
        break;
    }
    acquired = acquired || out.valid;
    if (task.holding() && !was_holding) ++t->holds;
    was_holding = task.holding();
    goal = out.q;
  }
}

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::string report = "solver configuration: " + (o.config.empty() ? std::string("the defaults") : o.config) +
      ", hold end: " + rt::toString(o.hold_end) + "\n\n" +
      "| model | kind | paths x s | follow steps | followed in step | near misses followed | held answers (holds) "
      "| flagged moves: count / summed / largest (step bounds) | unreachable | commands flagged / held "
      "| commanded TCP to path (mm): median / p99 / within 1 mm "
      "| tracking commands (solved, not flagged, not held) | their TCP to path (mm): median / p99 / p99.9 / within 1 mm "
      "| of theirs beyond 1 mm: setpoint on the path |\n"
      "|---|---|---|---:|---:|---:|---:|---|---:|---|---|---:|---|---:|\n";
  SolverConfig config;
  LoadError err;
  if (!o.config.empty() && !loadSolverConfig(o.config, &config, &err)) {
    std::fprintf(stderr, "error: %s\n", err.what().c_str());
    return 2;
  }
  for (const std::string& file : o.models) {
    const std::unique_ptr<Model> model = loadModel(file, &err);
    if (!model) {
      std::fprintf(stderr, "error: %s\n", err.what().c_str());
      return 2;
    }
    // As hrikd: the solvers' own defaults unless a configuration is given.
    SolverSettings settings;
    if (!o.config.empty() && !toSolverSettings(config, *model, &settings, &err)) {
      std::fprintf(stderr, "error: %s\n", err.what().c_str());
      return 2;
    }
    for (PathKind kind : o.kinds)
      for (double follow : o.follow_steps) {
        Tally t;
        for (int p = 1; p <= o.paths; ++p) {
          PathOptions po;
          po.kind = kind;
          po.duration_s = o.duration;
          po.seed = p;
          const JointPath path(*model, po);
          runPath(*model, settings, path, o, follow, &t);
          runRuntime(*model, settings, path, o, follow, &t);
        }
        char row[896];
        const double n = static_cast<double>(t.answers), nc = static_cast<double>(std::max(1L, t.commands));
        const auto share_within_1mm = [](const std::vector<double>& mm) {
          const auto k = std::count_if(mm.begin(), mm.end(), [](double d) { return d <= kOnPathMm; });
          return 100.0 * static_cast<double>(k) / static_cast<double>(std::max<std::size_t>(1, mm.size()));
        };
        std::snprintf(row, sizeof row,
                      "| %s | %s | %d x %.0f | %.1f | %.2f %% | %.2f %% | %.2f %% (%ld) | %ld / %.0f / %.0f | %.2f %% "
                      "| %.1f %% / %.1f %% | %.3f / %.0f / %.1f %% | %.1f %% | %.3f / %.2f / %.1f / %.1f %% | %.1f %% |\n",
                      model->name.c_str(), toString(kind), o.paths, o.duration, follow, 100 * t.followed / n,
                      100 * t.near_misses / n, 100 * t.held / n, t.holds, t.moves, t.move_steps, t.largest_move,
                      100 * t.unreachable / n, 100 * t.flagged_commands / nc, 100 * t.held_commands / nc,
                      quantile(t.tcp_mm, 0.5), quantile(t.tcp_mm, 0.99), share_within_1mm(t.tcp_mm),
                      100 * static_cast<double>(t.tracking_mm.size()) / nc, quantile(t.tracking_mm, 0.5),
                      quantile(t.tracking_mm, 0.99), quantile(t.tracking_mm, 0.999), share_within_1mm(t.tracking_mm),
                      100.0 * static_cast<double>(t.tracking_off_setpoint_on) /
                          static_cast<double>(std::max(1L, t.tracking_off)));
        report += row;
        std::fputs(row, stdout);
        std::fflush(stdout);
      }
  }
  std::printf("\n%s", report.c_str());
  if (!o.markdown.empty()) {
    std::ofstream out(o.markdown, std::ios::app);
    out << "\n" << report;
    if (!out) {
      std::fprintf(stderr, "error: %s: could not write\n", o.markdown.c_str());
      return 2;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::guardedMain("hrik_bench_reconfiguration_policy", argc, argv, run); }
