// A whole target path known ahead, planned (hrik/plan/whole_body_path_planner.h:
// the placing joints of a torso by a stream blended across its gaps, each
// arm along them), against the same path streamed to the solver one target
// at a time, each solve warm from the last (q_init the motion continued),
// both from the path's own first configuration. Per model and kind, over
// --paths paths:
//   - flagged steps (beyond the step bound), per minute, and the largest step
//     over its bound (p99, max);
//   - the goals' acceleration (second differences of the 100 Hz goals, the
//     largest joint's, rad/s^2: what the interpolator must follow at its
//     8 rad/s^2);
//   - the commands (the interpolator at 1 kHz, followGoal for a step within
//     the bound, setGoal for a flagged one), their TCP's distance from the
//     path, lag excluded (workloads::PathTcps, the last 0.5 s): share within
//     1 mm, p99, p99.9, max;
//   - the time to plan a path, and the stream's solve times.
//
//   hrik_bench_arm_path_planner [--model FILE.yaml]... [--kinds tame,full-range,singular]
//       [--paths N] [--duration S] [--seed S] [--arm-angles N] [--refined-arm-angles N]
//       [--threads N] [--markdown FILE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hrik/loader/model_loader.h"
#include "hrik/plan/path_retiming.h"
#include "hrik/plan/whole_body_path_planner.h"
#include "hrik/solve/continuity.h"
#include "hrik/solve/solver.h"
#include "hrik/workloads/tracking_paths.h"
#include "hrik_rt/joint_interpolator.h"
#include "latency_stats.h"
#include "main_guard.h"
#include "options.h"
#include "tracking_options.h"
#include "parallel_for.h"
#include "tracking_metrics.h"

namespace {

using namespace hrik;
using namespace hrik::workloads;

constexpr double kPeriod = 0.01;     // the targets' (and IK's) period
constexpr double kLoopPeriod = 1e-3; // the commands'
constexpr double kWindow = 0.5;      // lag excluded: the path's last 0.5 s

struct Options {
  std::vector<std::string> models;
  std::vector<PathKind> kinds{PathKind::kTame, PathKind::kFullRange};
  int paths = 8;
  double duration = 20;
  std::uint64_t seed = 1;
  int arm_angles = ArmPathPlanOptions().arm_angles;
  int refined = ArmPathPlanOptions().refined_arm_angles;
  int threads = 0;
  std::string markdown;
};

constexpr const char* kUsage =
    "usage: hrik_bench_arm_path_planner [--model FILE.yaml]... [--kinds tame,full-range,singular]\n"
    "         [--paths N] [--duration S] [--seed S] [--arm-angles N] [--refined-arm-angles N] [--threads N]\n"
    "         [--markdown FILE]\n";

Options parse(int argc, char** argv) {
  Options o;
  tools::Options cli("hrik_bench_arm_path_planner", kUsage);
  tools::addModelsOption(cli, &o.models);
  tools::addKindsOption(cli, &o.kinds);
  cli.integer("--paths", &o.paths, 1, 100000);
  cli.number("--duration", &o.duration, 1.0, 3600.0);
  cli.unsignedInteger("--seed", &o.seed);
  cli.integer("--arm-angles", &o.arm_angles, 8, 100000);
  cli.integer("--refined-arm-angles", &o.refined, 0, 1000000);
  cli.integer("--threads", &o.threads, 0, 256);
  cli.text("--markdown", &o.markdown);
  cli.parse(argc, argv);
  if (o.models.empty()) o.models = {std::string(HRIK_MODEL_DIR) + "/lwr.yaml", std::string(HRIK_MODEL_DIR) + "/iiwa14.yaml"};
  return o;
}

// One way of commanding a path, over every path of a row.
struct Figures {
  int steps = 0, flagged = 0, saturated = 0, held = 0, gaps = 0, blended = 0, retries = 0, retries_kept = 0;
  double lag_s = 0;  // the most a retimed plan is behind the path's clock
  std::vector<double> step;          // largest step over its bound, per step
  std::vector<double> acceleration;  // the goals' largest second difference, rad/s^2
  std::vector<double> tcp_mm;        // every command's distance from the path
  std::vector<double> time_us;       // per path (plan) or per solve (stream)

  void merge(const Figures& f) {
    steps += f.steps;
    flagged += f.flagged;
    saturated += f.saturated;
    held += f.held;
    gaps += f.gaps;
    blended += f.blended;
    retries += f.retries;
    retries_kept += f.retries_kept;
    lag_s = std::max(lag_s, f.lag_s);
    step.insert(step.end(), f.step.begin(), f.step.end());
    acceleration.insert(acceleration.end(), f.acceleration.begin(), f.acceleration.end());
    tcp_mm.insert(tcp_mm.end(), f.tcp_mm.begin(), f.tcp_mm.end());
    time_us.insert(time_us.end(), f.time_us.begin(), f.time_us.end());
  }
};

// The goals' steps, accelerations and the commands the interpolator makes
// of them (goals[0] the start, at rest).
void measureGoals(const Model& m, const Continuity& c, const JointPath& path, const std::vector<JointVector<double>>& goals,
                  Figures& f) {
  const PathTcps tcps(m, path);
  rt::JointInterpolator ip(m, rt::InterpolatorOptions());
  ip.reset(goals[0].data());
  const int ticks = static_cast<int>(std::lround(kPeriod / kLoopPeriod));
  for (std::size_t k = 1; k < goals.size(); ++k) {
    const double step = largestStep(m, goals[k].data(), goals[k - 1].data(), c);
    f.step.push_back(step);
    ++f.steps;
    const bool flagged = !withinStepBound(step);
    f.flagged += flagged;
    if (k >= 2) {
      double worst = 0;
      for (int j = 0; j < m.num_joints; ++j)
        worst = std::max(worst, std::abs(goals[k][j] - 2 * goals[k - 1][j] + goals[k - 2][j]) / (kPeriod * kPeriod));
      f.acceleration.push_back(worst);
    }
    if (flagged)
      ip.setGoal(goals[k].data());
    else
      ip.followGoal(goals[k].data(), kPeriod);
    for (int i = 0; i < ticks; ++i) {
      ip.step(kLoopPeriod);
      const double now = static_cast<double>(k) * kPeriod + (i + 1) * kLoopPeriod;
      f.tcp_mm.push_back(1e3 * tcps.distance(ip.position(), std::min(now, path.duration()), kWindow));
    }
  }
}

struct Worker {
  std::unique_ptr<Solver> solver;
  std::unique_ptr<WholeBodyPathPlanner> planner;
  std::unique_ptr<PathRetiming> retiming;
};

void onePath(const Model& m, const Options& o, PathKind kind, int p, Worker& w, Figures& stream, Figures& planned,
             Figures& retimed) {
  PathOptions po;
  po.kind = kind;
  po.duration_s = o.duration;
  po.seed = o.seed + p;
  const JointPath path(m, po);
  const int n = path.numSamples();
  std::vector<std::array<Pose<double>, kMaxArms>> targets(n);
  for (int k = 0; k < n; ++k) targets[k] = tcpPoses(m, path.sample(k));
  const Continuity& c = w.solver->settings().continuity;

  // The stream: each target solved warm from the last command.
  std::vector<JointVector<double>> goals(n);
  goals[0] = path.sample(0);
  JointVector<double> step{}, q_init{};
  for (int k = 1; k < n; ++k) {
    std::array<const Pose<double>*, kMaxArms> now{}, before{};
    for (int a = 0; a < m.num_arms; ++a) now[a] = &targets[k][a], before[a] = &targets[k - 1][a];
    continueMotion(m, goals[k - 1].data(), step.data(), now.data(), q_init.data());
    const auto t0 = std::chrono::steady_clock::now();
    const SolveResult& r = w.solver->solve(now.data(), q_init.data(), goals[k - 1].data(), before.data());
    stream.time_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    goals[k] = isValid(r.status) ? r.q : goals[k - 1];
    for (int j = 0; j < m.num_joints; ++j) step[j] = goals[k][j] - goals[k - 1][j];
  }
  measureGoals(m, c, path, goals, stream);

  // The plan: the whole path at once, from the same start (the placing
  // joints by the stream blended across its gaps, each arm along them).
  std::vector<Pose<double>> plan_targets(static_cast<std::size_t>(n - 1) * m.num_arms);
  for (int k = 1; k < n; ++k)
    for (int a = 0; a < m.num_arms; ++a) plan_targets[(k - 1) * m.num_arms + a] = targets[k][a];
  std::vector<double> rows(static_cast<std::size_t>(n - 1) * m.num_joints);
  const JointVector<double> start = path.sample(0);
  const auto t0 = std::chrono::steady_clock::now();
  const WholeBodyPathPlanResult r = w.planner->plan(start.data(), true, plan_targets.data(), n - 1, rows.data());
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  planned.saturated += r.refinement_saturated;
  planned.held += r.held;
  planned.gaps += r.placement.gaps;
  planned.blended += r.placement.blended;
  planned.retries += r.retries;
  planned.retries_kept += r.retries_kept;
  for (int k = 1; k < n; ++k)
    std::copy(rows.data() + (k - 1) * m.num_joints, rows.data() + k * m.num_joints, goals[k].begin());
  planned.time_us.push_back(us);
  measureGoals(m, c, path, goals, planned);

  // The plan played at the pace its rows allow (hrik/plan/path_retiming.h).
  std::vector<double> plan_rows(static_cast<std::size_t>(n) * m.num_joints);
  for (int k = 0; k < n; ++k) std::copy(goals[k].begin(), goals[k].begin() + m.num_joints, plan_rows.begin() + k * m.num_joints);
  std::vector<double> schedule(w.retiming->scheduleCapacity(n));
  const auto r0 = std::chrono::steady_clock::now();
  const rt::JointInterpolator limits(m, rt::InterpolatorOptions());
  const int steps = w.retiming->retime(m, c, plan_rows.data(), n, kPeriod, limits.velocityLimits().data(),
                                       limits.accelerationLimits().data(), schedule.data(), static_cast<int>(schedule.size()));
  retimed.time_us.push_back(us + std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - r0).count());
  std::vector<JointVector<double>> played(steps);
  for (int k = 0; k < steps; ++k) rowAt(m, plan_rows.data(), n, schedule[k], played[k].data());
  for (int k = 0; k < steps; ++k) retimed.lag_s = std::max(retimed.lag_s, (k - schedule[k]) * kPeriod);
  measureGoals(m, c, path, played, retimed);
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string row(const std::string& model, const char* kind, const char* how, const Figures& f, bool per_path_time) {
  const double minutes = f.steps * kPeriod / 60.0;
  const bench::LatencySummary s = bench::summarize(f.step), a = bench::summarize(f.acceleration),
                              d = bench::summarize(f.tcp_mm), t = bench::summarize(f.time_us);
  const double within = 100.0 * std::count_if(f.tcp_mm.begin(), f.tcp_mm.end(), [](double x) { return x <= 1.0; }) /
                        std::max<std::size_t>(1, f.tcp_mm.size());
  std::string r = "| " + model + " | " + kind + " | " + how + " | " + std::to_string(f.flagged) + " (" +
                  fmt("%.1f", f.flagged / minutes) + ") | " + fmt("%.2f", s.p99) + " / " + fmt("%.2f", s.max) + " | " +
                  fmt("%.1f", a.p99) + " / " + fmt("%.0f", a.max) + " | " + fmt("%.1f %%", within) + " | " +
                  fmt("%.2f", d.p99) + " / " + fmt("%.1f", d.p999) + " / " + fmt("%.0f", d.max) + " | ";
  r += per_path_time ? fmt("%.1f s a path (median), ", t.median / 1e6) + fmt("%.1f max", t.max / 1e6) +
                           (f.saturated > 0 ? "; refinement used up at " + std::to_string(f.saturated) + " targets" : "") +
                           (f.held > 0 ? "; " + std::to_string(f.held) + " arm targets held" : "") +
                           (f.gaps > 0 ? "; placement gaps " + std::to_string(f.gaps) + ", blended " + std::to_string(f.blended) : "") +
                           (f.retries > 0 ? "; other placements tried " + std::to_string(f.retries) + ", kept " + std::to_string(f.retries_kept) : "") +
                           (f.lag_s > 0 ? fmt("; up to %.2f s behind the path", f.lag_s) : "")
                     : fmt("%.1f us a solve (median), ", t.median) + fmt("%.0f p99.9", t.p999);
  return r + " |\n";
}

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::string out =
      "| model | kind | commanded | flagged steps (per min) | largest step / bound: p99 / max | goals' "
      "acceleration (rad/s^2): p99 / max | commands within 1 mm | commands' TCP to path (mm): p99 / p99.9 / max | "
      "time |\n|---|---|---|---:|---|---|---:|---|---|\n";
  for (const std::string& file : o.models) {
    LoadError err;
    const std::unique_ptr<Model> model = loadModel(file, &err);
    if (!model) {
      std::fprintf(stderr, "error: %s\n", err.what().c_str());
      return 2;
    }
    const Model& m = *model;
    const int workers = tools::workerCount(o.threads);
    const int n = static_cast<int>(std::lround(o.duration / kPeriod));
    ArmPathPlanOptions po;
    po.arm_angles = o.arm_angles;
    po.refined_arm_angles = o.refined;
    std::vector<Worker> w(workers);
    for (Worker& x : w) {
      x.solver = std::make_unique<Solver>(m, SolverSettings());
      WholeBodyPathPlanOptions wo;
      wo.arm = po;
      x.planner = std::make_unique<WholeBodyPathPlanner>(m, SolverSettings(), n + 1, wo);
      x.retiming = std::make_unique<PathRetiming>(n + 1);
    }
    for (const PathKind kind : o.kinds) {
      std::vector<Figures> stream(o.paths), planned(o.paths), retimed(o.paths);
      tools::parallelFor(workers, o.paths, [&](int worker, std::size_t p) {
        onePath(m, o, kind, static_cast<int>(p), w[worker], stream[p], planned[p], retimed[p]);
      });
      Figures s, pl, rt;
      for (int p = 0; p < o.paths; ++p) {
        s.merge(stream[p]);
        pl.merge(planned[p]);
        rt.merge(retimed[p]);
      }
      const std::string name = m.name.c_str();
      const std::string rows = row(name, toString(kind), "stream", s, false) + row(name, toString(kind), "plan", pl, true) +
                             row(name, toString(kind), "plan, retimed", rt, true);
      std::fputs(rows.c_str(), stdout);
      std::fflush(stdout);
      out += rows;
    }
  }
  if (!o.markdown.empty()) {
    FILE* f = std::fopen(o.markdown.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "error: %s: cannot write\n", o.markdown.c_str());
      return 2;
    }
    std::fputs(out.c_str(), f);
    std::fclose(f);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_bench_arm_path_planner", argc, argv, run); }
