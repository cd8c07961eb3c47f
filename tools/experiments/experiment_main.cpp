// The reachability experiment (docs/experiments.md): N reachable TCP
// frames from random valid joint vectors q_valid; for each deviation eps the
// initial guess q_init = q_valid + U[-1, 1] * eps per joint (or a uniformly
// random one, "none"); every solver (experiment_cases.h) on the same targets
// and guesses, interleaved so host noise hits all alike; an error is a result
// checkValidity rejects. Writes <out>/<model>_runs.csv (every solve) and
// <out>/<model>_summary.md, and with --plots the figures
// (plot_experiment.py, run with the project's .venv).
//
//   hrik_experiment [--model justin|lwr|iiwa14|FILE.yaml] [--targets 5000] [--eps 0,2,...,none] [--n 5,10,...]
//                   [--iterative-n LIST] [--iterative-restarts LIST] [--kdl-targets M] [--out DIR] [--plots] [--quick]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "../bench/bench_common.h"
#include "experiment_cases.h"
#include "experiment_options.h"
#include "experiment_report.h"
#include "experiment_workload.h"
#include "hrik/model/validity.h"
#include "main_guard.h"
#include "progress.h"

namespace {

using namespace hrik;
using namespace hrik::experiment;

// A generator per eps from the seed and eps alone, so adding or dropping an
// eps does not change the guesses of the others.
std::mt19937_64 guessGenerator(unsigned long long seed, double eps_deg) {
  return std::mt19937_64(seed * 1000003ull + static_cast<unsigned long long>(1000.0 * (eps_deg + 1.0)));
}

int runPlots(const Options& o) {
  const std::string src = HRIK_SOURCE_DIR;
  const std::string python = src + "/.venv/bin/python";
  if (!std::filesystem::exists(python)) {
    std::fprintf(stderr, "error: --plots needs %s (tools/setup.sh creates it)\n", python.c_str());
    return 1;
  }
  const std::string cmd =
      "'" + python + "' '" + src + "/tools/experiments/plot_experiment.py' --out '" + o.out_dir + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) std::fprintf(stderr, "error: plot_experiment.py failed (%d)\n", rc);
  return rc == 0 ? 0 : 1;
}

}  // namespace

int run(int argc, char** argv) {
  const Options o = parseOptions(argc, argv);
  const auto model = bench::loadOrExit(o.model_path);
  const Model& m = *model;
  const std::string name = m.name.c_str();
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  const std::string csv_path = o.out_dir + "/" + name + "_runs.csv";
  const std::string summary_path = o.out_dir + "/" + name + "_summary.md";
  CsvWriter csv(csv_path, name);
  if (!csv.ok()) {
    std::fprintf(stderr, "error: cannot write %s\n", csv_path.c_str());
    return 1;
  }

  auto cases = makeCases(m, o.n, o.iterative_n, o.iterative_restarts, o.search_levels);
  for (const auto& c : cases)
    if (!c->ready()) {
      std::fprintf(stderr, "error: %s does not cover %s\n", caseLabel(c->solver(), c->n()).c_str(), name.c_str());
      return 1;
    }
  const std::vector<Sample> samples = drawSamples(m, o.targets, o.seed, o.target_kind);
  const int kdl_count = o.kdl_targets < 0 ? o.targets : std::min(o.targets, o.kdl_targets);
  std::fprintf(stderr, "%s: %d targets, %zu eps values, %zu solvers (KDL on %d targets per eps)\n", name.c_str(),
               o.targets, o.eps_deg.size(), cases.size(), kdl_count);

  Cells cells;
  std::array<const Pose<double>*, kMaxArms> active{};
  Progress progress(static_cast<long>(o.eps_deg.size()) * o.targets);
  for (double eps : o.eps_deg) {
    std::mt19937_64 rng = guessGenerator(o.seed, eps);
    const std::string phase = "eps " + epsLabel(eps);
    for (int i = 0; i < o.targets; ++i) {
      const Sample& s = samples[i];
      const JointVector<double> q_init = initialGuess(m, s, eps, rng);
      for (int a = 0; a < m.num_arms; ++a) active[a] = &s.targets[a];
      for (const auto& c : cases) {
        if (c->isKdl() && i >= kdl_count) continue;
        const Attempt at = c->solve(s.targets, q_init);
        const ValidityReport v = checkValidity(m, at.q.data(), active.data());
        Run r;
        r.solver = c->solver(), r.n = c->n(), r.eps_deg = eps, r.target = i;
        r.valid = v.valid, r.time_us = at.time_us;
        r.position_error = v.finite ? v.position_error : INFINITY;
        r.rotation_error = v.finite ? v.rotation_error : INFINITY;
        r.limit_violation = v.finite ? v.limit_violation : INFINITY;
        r.iterations = at.iterations, r.restarts = at.restarts;
        for (int j = 0; j < m.num_joints; ++j)
          if (!m.joints[j].passive) r.max_motion = std::max(r.max_motion, std::abs(at.q[j] - q_init[j]));
        csv.write(r);
        addRun(cells, r);
      }
      progress.step(phase);
    }
  }
  progress.finish();
  csv.close();

  std::vector<std::pair<std::string, int>> rows;
  for (const auto& c : cases) rows.push_back({c->solver(), c->n()});
  const std::string summary =
      summaryMarkdown(o.target_kind.empty() ? name : name + ", " + o.target_kind + " targets", o.targets, cells, rows, o.eps_deg);
  std::ofstream(summary_path) << summary;
  std::fputs(summary.c_str(), stdout);
  std::fprintf(stderr, "wrote %s and %s\n", csv_path.c_str(), summary_path.c_str());
  return o.plots ? runPlots(o) : 0;
}

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_experiment", argc, argv, run); }
