// The tray demo's stream solved as hrikd's IK task solves it (hrik::Solver
// with its default settings; each solve continues the last result from where
// its last step, continued, leads: continueMotion), nothing else in the
// process: the probe for counting the
// work of a tracking solve, e.g. under callgrind with collection only in
// solveTray:
//
//   valgrind --tool=callgrind --toggle-collect='*solveTray*' build/tools/hrik_tray_solves --solves 2000
//
// Prints how many were solved (and how many needed the local search), the median and p99 solve time, and a hash of
// every result's joints: a change meant to leave the results bit-identical
// must leave the hash as it was.
//
//   hrik_tray_solves [--model models/justin.yaml] [--solves N]   (any model: a
//   one-arm model's hand holds its pose while the base drives the circle)
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "bench_common.h"
#include "hrik/solve/continuity.h"
#include "hrik/solve/solver.h"
#include "hrik/workloads/targets.h"
#include "hrik_rt/demo_targets.h"
#include "main_guard.h"

namespace {

using namespace hrik;
using Targets = std::array<Pose<double>, kMaxArms>;

struct Run {
  std::vector<double> us;
  int solved = 0;
  int searched_locally = 0;  // solves whose warm start left the limits or the bound
  std::uint64_t hash = 1469598103934665603ULL;  // FNV-1a over the joints' bits
};

void hashJoints(const double* q, int n, std::uint64_t& h) {
  for (int i = 0; i < n; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &q[i], sizeof bits);
    h = (h ^ bits) * 1099511628211ULL;
  }
}

// Out of line, so that a profiler can collect this and nothing else.
__attribute__((noinline)) void solveTray(Solver& solver, const Model& m, const JointVector<double>& home,
                                         const std::vector<Targets>& stream, Run& run) {
  JointVector<double> last = home, last_step{};
  for (std::size_t i = 1; i < stream.size(); ++i) {
    std::array<const Pose<double>*, kMaxArms> targets{}, previous{};
    for (int a = 0; a < m.num_arms; ++a) targets[a] = &stream[i][a], previous[a] = &stream[i - 1][a];
    JointVector<double> predicted{};
    continueMotion(m, last.data(), last_step.data(), targets.data(), predicted.data());
    const auto t0 = std::chrono::steady_clock::now();
    const SolveResult& r = solver.solve(targets.data(), predicted.data(), last.data(), previous.data());
    run.us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    const bool solved = r.status == SolveStatus::kSolved;
    run.solved += solved;
    run.searched_locally += r.searched_locally;
    hashJoints(r.q.data(), m.num_joints, run.hash);
    for (int j = 0; j < m.num_joints; ++j) last_step[j] = solved ? r.q[j] - last[j] : 0.0;
    last = r.q;
  }
}

int run(int argc, char** argv) {
  const bench::Args args = bench::parseArgs(argc, argv, "justin.yaml", "solves", 20000, 300);
  const auto model = bench::loadOrExit(args.model_path);
  const Model& m = *model;
  // The stream as the bench's tray rows: one lap per 2000 steps, from home.
  const rt::TrayDemo demo(m);
  std::vector<Targets> stream(args.count + 1);
  stream[0] = workloads::tcpTargets(m, demo.home()).pose;
  for (int i = 1; i <= args.count; ++i) demo.targetsAtAngle(2.0 * kPi * (i - 1) / 2000.0, stream[i].data());
  Solver solver(m);
  Run r;
  r.us.reserve(args.count);
  solveTray(solver, m, demo.home(), stream, r);
  std::sort(r.us.begin(), r.us.end());
  std::printf("tray solves: %d of %d solved (%d searched locally); median %.2f us, p99 %.2f us; joints hash %016" PRIx64
              "\n",
              r.solved, args.count, r.searched_locally, r.us[r.us.size() / 2], r.us[r.us.size() * 99 / 100], r.hash);
  return r.solved == args.count ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_tray_solves", argc, argv, run); }
