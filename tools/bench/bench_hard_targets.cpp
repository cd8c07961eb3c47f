// Cold whole-body solves of the hard target kinds (hrik/workloads/hard_targets.h)
// from uniformly random initial guesses, with the restart variant's two torso
// searches in the same run: the feasible-region search (the default) and the
// older uniform draws with rejection. Both get the same targets and guesses.
// Valid = the shared validity check (both TCPs within 1e-6 m / 1e-6 rad,
// passive joint on its coupling, every joint within its variable limits).
// Out-of-reach targets count as answered when the solver says kOutOfReach.
// Times are each solve's own: the fastest of three identical runs.
//
//   hrik_bench_hard_targets [--model models/justin.yaml] [--targets N per kind] [--quick] [--markdown FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "bench_common.h"
#include "latency_stats.h"
#include "main_guard.h"
#include "hrik/solve/solver.h"
#include "hrik/solve/whole_body_solver.h"
#include "hrik/workloads/hard_targets.h"

namespace {

using namespace hrik;
using Clock = std::chrono::steady_clock;

struct Row {
  int runs = 0, answered = 0, out_of_reach = 0, spent_all = 0;
  long restarts = 0;
  int most_restarts = 0;
  std::vector<double> us;
};

}  // namespace

int run(int argc, char** argv) {
  const bench::Args args = bench::parseArgs(argc, argv, "justin.yaml", "targets", 300, 50);
  const auto model = bench::loadOrExit(args.model_path);
  const Model& m = *model;
  WholeBodyOptions regions = defaultWholeBodySettings();
  regions.restart_search = RestartSearch::kFeasibleRegions;
  WholeBodyOptions uniform = regions;
  uniform.restart_search = RestartSearch::kUniform;
  WholeBodySolver new_search(m, regions), old_search(m, uniform);
  if (!new_search.valid()) {
    std::fprintf(stderr, "error: %s is not covered by the whole-body solver\n", args.model_path.c_str());
    return 1;
  }
  std::string table, all;
  char line[512];
  std::snprintf(line, sizeof line,
                "%s: %d targets per kind from uniformly random guesses, subchains-iterative with %d restarts; "
                "answered = valid (out-of-reach: reported kOutOfReach); spent = restarts all spent without a valid "
                "result\n\n",
                m.name.c_str(), args.count, regions.restarts);
  table += line;
  table += "| kind | torso search | answered | reported out of reach | spent | restarts, mean | restarts, max | median (us) | p99 (us) | "
           "p99.9 (us) | max (us) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (int ki = 0; ki < static_cast<int>(std::size(workloads::kHardKinds)); ++ki) {
    const workloads::HardKind kind = workloads::kHardKinds[ki];
    workloads::Random rng(1000 + ki);  // one fixed seed per kind
    Row rows[2];
    for (int i = 0; i < args.count; ++i) {
      const workloads::HardTarget t = workloads::hardTarget(m, kind, rng);
      const JointVector<double> guess = workloads::randomConfiguration(m, rng);
      WholeBodySolver* solvers[2] = {&new_search, &old_search};
      for (int s = 0; s < 2; ++s) {
        // The solver's own time: the fastest of three identical solves
        // (bit-identical results), so what remains of the tail is the
        // solver's, not the shared host's preemptions.
        double us = 1e300;
        for (int repeat = 0; repeat < 3; ++repeat) {
          const auto t0 = Clock::now();
          solvers[s]->solve(t.targets.ptr.data(), guess.data());
          us = std::min(us, std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        }
        const SolveResult& r = solvers[s]->solve(t.targets.ptr.data(), guess.data());
        Row& row = rows[s];
        ++row.runs;
        row.us.push_back(us);
        row.restarts += r.restarts;
        row.most_restarts = std::max(row.most_restarts, r.restarts);
        const bool out = r.status == SolveStatus::kOutOfReach;
        row.out_of_reach += out;
        const bool valid = checkValidity(m, r.q.data(), t.targets.ptr.data()).valid;
        row.answered += t.reachable ? valid : out;
        row.spent_all += !valid && !out && r.restarts == r.restarts_allowed;
      }
    }
    for (int s = 0; s < 2; ++s) {
      const Row& row = rows[s];
      const bench::LatencySummary l = bench::summarize(row.us);
      std::snprintf(line, sizeof line, "| %s | %s | %.2f %% | %d | %d | %.1f | %d | %.1f | %.1f | %.1f | %.1f |\n",
                    workloads::toString(kind), s == 0 ? "feasible regions" : "uniform (older)",
                    100.0 * row.answered / row.runs, row.out_of_reach, row.spent_all,
                    static_cast<double>(row.restarts) / row.runs, row.most_restarts, l.median, l.p99, l.p999, l.max);
      table += line;
    }
    std::fputs(table.c_str(), stdout);  // kind by kind: a long run shows progress
    std::fflush(stdout);
    all += table;
    table.clear();
  }
  if (!args.markdown.empty()) std::ofstream(args.markdown) << all;
  return 0;
}

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_bench_hard_targets", argc, argv, run); }
