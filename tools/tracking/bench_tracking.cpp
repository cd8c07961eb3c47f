// Tracking benchmark: smooth joint-space paths (tracking_paths.h) mapped to
// 100 Hz TCP targets, solved one after the other as a user's program would
// embed the core: each solve warm-started from the previous command. What is
// reported is the sequence a robot would see (tracking_metrics.h): solved
// share, the largest joint step per solve, jumps, the time to reacquire
// after a failure, the steps needed to acquire the first target from the
// start configuration, and the solve times. For one-arm models KDL's
// ChainIkSolverPos_LMA and _NR_JL run the same paths warm-started the same way.
//
//   hrik_bench_tracking [--model FILE.yaml]... [--kinds tame,full-range,singular]
//       [--paths N] [--duration S] [--seed S] [--config FILE] [--deadline-us US] [--quick]
//       [--markdown FILE]
// --deadline-us: each of our solves stops searching that long after it began
// (the daemon's anytime deadline, on this process's clock); none by default.
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hrik/solve/solver.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/forecast_deadline.h"
#include "kdl_from_model.h"
#include "latency_stats.h"
#include "main_guard.h"
#include "options.h"
#include "tracking_options.h"
#include "hrik/loader/model_loader.h"
#include "hrik/loader/solver_config.h"
#include "tracking_metrics.h"
#include "hrik/workloads/tracking_paths.h"

namespace {

using namespace hrik;
using namespace hrik::workloads;
using Clock = std::chrono::steady_clock;

constexpr double kPeriod = 0.01;  // the IK period the paths are sampled at

struct Options {
  std::vector<std::string> models;
  std::vector<PathKind> kinds{kPathKinds, kPathKinds + 3};
  int paths = 5;
  double duration = 60;
  std::uint64_t seed = 1;
  std::string config, markdown;
  double deadline_us = 0.0;  // 0: none
  bool kdl = true;
};

constexpr const char* kUsage =
    "usage: hrik_bench_tracking [--model FILE.yaml]... [--kinds tame,full-range,singular] [--paths N]\n"
    "          [--duration S] [--seed S] [--config FILE] [--deadline-us US] [--no-kdl] [--quick]\n"
    "          [--markdown FILE]\n";

Options parse(int argc, char** argv) {
  Options o;
  tools::Options cli("hrik_bench_tracking", kUsage);
  bool quick = false, no_kdl = false;
  tools::addModelsOption(cli, &o.models);
  tools::addKindsOption(cli, &o.kinds);
  cli.integer("--paths", &o.paths, 1, 100000);
  cli.number("--duration", &o.duration, 1.0, 1e6);
  cli.unsignedInteger("--seed", &o.seed);
  cli.text("--config", &o.config);
  cli.number("--deadline-us", &o.deadline_us, 0.0, 1e7);
  cli.text("--markdown", &o.markdown);
  cli.flag("--no-kdl", &no_kdl);
  cli.flag("--quick", &quick);
  cli.parse(argc, argv);
  o.kdl = !no_kdl;
  if (quick) o.paths = 1, o.duration = 5;
  if (o.models.empty())
    for (const char* m : {"justin", "lwr", "iiwa14"}) o.models.push_back(std::string(HRIK_MODEL_DIR) + "/" + m + ".yaml");
  return o;
}

// One solver as a tracking loop sees it: the targets and the last command
// in, a configuration and whether it is valid out.
struct Tracker {
  std::string name;
  // acquire: the first target, or the first after a failure: solved cold
  // with the acquisition budget, as the daemon does; otherwise the solve
  // continues last.
  std::function<bool(const Pose<double>* const* targets, const Pose<double>* const* previous_targets,
                     const JointVector<double>& last, bool acquire, JointVector<double>* out,
                     bool* reconfiguration)>
      solve;
};

// Every path's statistics for one solver and kind, merged.
struct Row {
  std::string solver, kind;
  int paths = 0, steps = 0, solved = 0, unsolved = 0, jumps = 0, flagged = 0, not_acquired = 0;
  std::vector<double> largest, reacquire, acquire_s, us;
  void add(const SequenceStats& s) {
    ++paths;
    steps += s.steps();
    solved += s.solvedAfterAcquisition();
    unsolved += s.unsolvedAfterAcquisition();
    jumps += s.jumps();
    flagged += s.flagged();
    if (!s.acquired()) ++not_acquired;
    else acquire_s.push_back(s.acquireSteps() * s.period());
    largest.insert(largest.end(), s.largestSteps().begin(), s.largestSteps().end());
    reacquire.insert(reacquire.end(), s.reacquireSeconds().begin(), s.reacquireSeconds().end());
    us.insert(us.end(), s.solveMicroseconds().begin(), s.solveMicroseconds().end());
  }
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string table(const Model& m, const std::vector<Row>& rows, const Options& o) {
  std::string out = std::string("### ") + m.name.c_str() + "\n\n" + std::to_string(o.paths) + " paths of " +
                    fmt("%.0f", o.duration) + " s per kind at 100 Hz, seeds " + std::to_string(o.seed) + ".." +
                    std::to_string(o.seed + o.paths - 1) +
                    "; each solve warm-started from the previous command; the start configuration is the tray "
                    "demo's home. Solved and steps count from the first solved target on." +
                    (o.deadline_us > 0.0 ? " Our solves stop searching " + fmt("%.0f", o.deadline_us) +
                                               " us after they begin (the anytime deadline)."
                                         : std::string()) +
                    "\n\n";
  out += "| kind | solver | solved | acquire (s): median / max | largest step (rad): median / p99 / max | jumps "
         "(per min) | flagged | reacquire (s): median / max | solve (us): median / p99 / p99.9 / max |\n"
         "|---|---|---:|---|---|---:|---:|---|---|\n";
  for (const Row& r : rows) {
    const double minutes = (r.solved + r.unsolved) * kPeriod / 60.0;
    const double solved_pct = r.solved + r.unsolved > 0 ? 100.0 * r.solved / (r.solved + r.unsolved) : 0.0;
    std::string acquire = r.acquire_s.empty() ? "never" : [&] {
      const bench::LatencySummary a = bench::summarize(r.acquire_s);
      return fmt("%.2f", a.median) + " / " + fmt("%.2f", a.max);
    }();
    if (r.not_acquired > 0) acquire += " (" + std::to_string(r.not_acquired) + " never)";
    std::string step = "-";
    if (!r.largest.empty()) {
      const bench::LatencySummary s = bench::summarize(r.largest);
      step = fmt("%.4f", s.median) + " / " + fmt("%.4f", s.p99) + " / " + fmt("%.3f", s.max);
    }
    std::string reacq = "-";
    if (!r.reacquire.empty()) {
      const bench::LatencySummary s = bench::summarize(r.reacquire);
      reacq = fmt("%.2f", s.median) + " / " + fmt("%.2f", s.max);
    }
    const bench::LatencySummary t = bench::summarize(r.us);
    out += "| " + r.kind + " | " + r.solver + " | " + fmt("%.2f %%", solved_pct) + " | " + acquire + " | " + step +
           " | " + std::to_string(r.jumps) + " (" + fmt("%.1f", minutes > 0 ? r.jumps / minutes : 0.0) + ") | " +
           std::to_string(r.flagged) + " | " + reacq + " | " + fmt("%.1f", t.median) + " / " + fmt("%.1f", t.p99) +
           " / " + fmt("%.1f", t.p999) + " / " + fmt("%.0f", t.max) + " |\n";
  }
  return out + "\n";
}

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
  SolverConfig config;
  LoadError err;
  if (!o.config.empty() && !loadSolverConfig(o.config, &config, &err)) {
    std::fprintf(stderr, "error: %s\n", err.what().c_str());
    return 2;
  }
  std::string report;
  for (const std::string& path : o.models) {
    const std::unique_ptr<Model> model = loadModel(path, &err);
    if (!model) {
      std::fprintf(stderr, "error: %s\n", err.what().c_str());
      return 2;
    }
    const Model& m = *model;
    SolverSettings settings;
    if (!toSolverSettings(config, m, &settings, &err)) {
      std::fprintf(stderr, "error: %s\n", err.what().c_str());
      return 2;
    }
    std::vector<Tracker> trackers;
    auto ours = [&](const std::string& name, const SolverSettings& s) {
      auto solver = std::make_shared<Solver>(m, s);
      const double deadline_us = o.deadline_us;
      trackers.push_back({name, [solver, deadline_us](const Pose<double>* const* t, const Pose<double>* const* prev,
                                         const JointVector<double>& last, bool acquire, JointVector<double>* out,
                                         bool* flagged) {
                            SolveBudget budget;
                            budget.acquire = acquire;
                            // The daemon's deadline, counted from this solve's start.
                            rt::MonotonicForecastDeadline deadline;
                            const std::int64_t now = rt::monotonicNs();
                            deadline.start(now, now + static_cast<std::int64_t>(deadline_us * 1e3));
                            if (deadline_us > 0.0) budget.deadline = &deadline;
                            solver->setBudget(budget);
                            const SolveResult& r = acquire ? solver->solve(t, last.data())
                                                           : solver->solve(t, last.data(), last.data(), prev);
                            *out = r.q;
                            // An acquisition moves as a flagged reconfiguration too (the daemon's).
                            *flagged = acquire || r.status == SolveStatus::kReconfiguration;
                            return isValid(r.status);
                          }});
    };
    ours(std::string("hrik ") + toString(settings.variant), settings);
    if (m.num_arms > 1 && settings.variant == SolverVariant::kSubchains) {
      SolverSettings iterative = settings;
      iterative.variant = SolverVariant::kSubchainsIterative;
      iterative.whole_body.restarts = 200;
      ours("hrik subchains-iterative, 200 restarts", iterative);
    }
    if (o.kdl && m.num_arms == 1) {
      // KDL's solvers keep references to the chain and to each other: one
      // object owns them all for as long as the trackers live.
      struct Kdl {
        KDL::Chain chain;
        std::vector<int> joints;
        std::unique_ptr<KDL::ChainIkSolverPos_LMA> lma;
        std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
        std::unique_ptr<KDL::ChainIkSolverVel_pinv> vel;
        std::unique_ptr<KDL::ChainIkSolverPos_NR_JL> nrjl;
      };
      auto k = std::make_shared<Kdl>();
      k->chain = kdlChain(m, 0, m.arms[0].tcp_link, &k->joints);
      const unsigned nj = k->chain.getNrOfJoints();
      KDL::JntArray lo(nj), hi(nj);
      for (unsigned i = 0; i < nj; ++i) lo(i) = m.joints[k->joints[i]].lower, hi(i) = m.joints[k->joints[i]].upper;
      k->lma = std::make_unique<KDL::ChainIkSolverPos_LMA>(k->chain, 1e-9, 500, 1e-15);
      k->fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(k->chain);
      k->vel = std::make_unique<KDL::ChainIkSolverVel_pinv>(k->chain);
      k->nrjl = std::make_unique<KDL::ChainIkSolverPos_NR_JL>(k->chain, lo, hi, *k->fk, *k->vel, 500, 1e-9);
      auto kdl = [&m, k, nj](auto* ik) {
        return [&m, k, nj, ik](const Pose<double>* const* t, const Pose<double>* const*,
                               const JointVector<double>& last, bool, JointVector<double>* out, bool* flagged) {
          KDL::JntArray init(nj), q(nj);
          for (unsigned i = 0; i < nj; ++i) init(i) = last[k->joints[i]];
          ik->CartToJnt(init, toKdl(*t[0]), q);
          *out = last;
          for (unsigned i = 0; i < nj; ++i) (*out)[k->joints[i]] = q(i);
          *flagged = false;
          return checkValidity(m, out->data(), t).valid;
        };
      };
      trackers.push_back({"KDL ChainIkSolverPos_LMA", kdl(k->lma.get())});
      trackers.push_back({"KDL ChainIkSolverPos_NR_JL", kdl(k->nrjl.get())});
    }

    const rt::TrayDemo demo(m);
    std::vector<Row> rows;
    for (PathKind kind : o.kinds) {
      // The paths' targets once; each solver runs them all on its own.
      std::vector<std::vector<std::array<Pose<double>, kMaxArms>>> targets;
      for (int p = 0; p < o.paths; ++p) {
        PathOptions po;
        po.kind = kind;
        po.duration_s = o.duration;
        po.seed = o.seed + p;
        const JointPath jp(m, po);
        std::vector<std::array<Pose<double>, kMaxArms>> t(jp.numSamples());
        for (int k = 0; k < jp.numSamples(); ++k) {
          const JointVector<double> q = jp.sample(k);
          if (limitViolation(m, q.data()) > 0) {
            std::fprintf(stderr, "internal error: path %d of kind %s leaves the limits at sample %d\n", p,
                         toString(kind), k);
            return 1;
          }
          t[k] = tcpPoses(m, q);
        }
        targets.push_back(std::move(t));
      }
      for (const Tracker& tr : trackers) {
        Row row;
        row.solver = tr.name;
        row.kind = toString(kind);
        for (const auto& path : targets) {
          SequenceStats stats(kPeriod);
          JointVector<double> last = demo.home(), q;
          std::array<const Pose<double>*, kMaxArms> now{}, before{};
          bool have_before = false, failed = true;
          for (const auto& poses : path) {
            for (int a = 0; a < m.num_arms; ++a) now[a] = &poses[a];
            bool flagged = false;
            const auto t0 = Clock::now();
            const bool ok =
                tr.solve(now.data(), have_before ? before.data() : nullptr, last, failed, &q, &flagged);
            failed = !ok;
            const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
            const Step step = stepBetween(m, last, q, Continuity{kPeriod});
            stats.add(ok, step, us, flagged);
            if (ok) {
              last = q;
              before = now;
              have_before = true;
            }
          }
          stats.finish();
          row.add(stats);
        }
        rows.push_back(std::move(row));
      }
    }
    const std::string t = table(m, rows, o);
    std::fputs(t.c_str(), stdout);
    std::fflush(stdout);
    report += t;
  }
  if (!o.markdown.empty()) std::ofstream(o.markdown) << report;
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tools::guardedMain("hrik_bench_tracking", argc, argv, run); }
