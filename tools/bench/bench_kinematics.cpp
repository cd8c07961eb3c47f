// Kinematics benchmark: tree forward kinematics (ours and Orocos KDL's, same
// robot, same configurations, same process) and the closed-form S-R-S
// solutions, one branch and all 8. Prints median, p99, p99.9 and max.
//
//   hrik_bench_kinematics [--model models/justin.yaml] [--samples N] [--quick]
//                         [--markdown FILE]
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/jntarray.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "hrik/model/kinematics.h"
#include "hrik/srs/analysis.h"
#include "hrik/workloads/configurations.h"
#include "kdl_from_model.h"
#include "bench_common.h"
#include "main_guard.h"
#include "latency_stats.h"

namespace {

using namespace hrik;
using Clock = std::chrono::steady_clock;

// A pool of distinct inputs small enough to stay in cache, as the real-time
// solver's data does: the benchmark measures compute, not memory misses.
constexpr int kPool = 1024;

// Per-call time of fn(i) over the input pool: each timing sample is a batch
// of `batch` consecutive calls (batch 1 includes the clock's own overhead).
std::vector<double> timeCalls(int samples, int batch, const std::function<void(int)>& fn) {
  std::vector<double> ns;
  ns.reserve(samples);
  for (int s = 0; s < samples; ++s) {
    const auto t0 = Clock::now();
    for (int b = 0; b < batch; ++b) fn((s * batch + b) % kPool);
    const auto t1 = Clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / batch);
  }
  return ns;
}

struct Row {
  std::string what;
  bench::LatencySummary batched, single;
};

volatile double g_sink = 0;  // keeps results alive

}  // namespace

int run(int argc, char** argv) {
  const bench::Args args = bench::parseArgs(argc, argv, "justin.yaml", "samples", 20000, 500);
  const int samples = args.count;
  const std::string& markdown = args.markdown;
  const auto model = bench::loadOrExit(args.model_path);
  const Model& m = *model;
  const Arm& arm = m.arms[0];
  const SrsGeometry& g = arm.geometry;

  // Random configurations within the limits, and the arm targets they give.
  std::mt19937_64 rng(42);
  std::vector<JointVector<double>> configs(kPool);
  std::vector<Pose<double>> bases(kPool), targets(kPool);
  std::vector<double> values(kPool);
  std::vector<ArmBranch> branches(kPool);
  for (int s = 0; s < kPool; ++s) {
    const JointVector<double>& q = configs[s] = workloads::randomConfiguration(m, rng);
    LinkFrames<double> f;
    forwardKinematics(m, q.data(), f.data());
    bases[s] = f[arm.base_link];
    targets[s] = f[arm.tcp_link];
    double qa[kArmJoints];
    for (int k = 0; k < kArmJoints; ++k) qa[k] = q[arm.joint[k]];
    values[s] = redundancyValueOf(g, ArmAlgorithm::kArmAngle, qa);
    branches[s] = branchOf(g, ArmAlgorithm::kArmAngle, qa);
  }

  // KDL on the same chain: root to this arm's TCP.
  std::vector<int> kdl_joints;
  const KDL::Chain chain = kdlChain(m, 0, arm.tcp_link, &kdl_joints);
  KDL::ChainFkSolverPos_recursive kdl_fk(chain);
  KDL::JntArray kdl_q(chain.getNrOfJoints());
  KDL::Frame kdl_out;

  LinkFrames<double> frames;
  std::array<ArmSolution<double>, kNumArmBranches> all;
  struct Case {
    std::string what;
    std::function<void(int)> fn;
  };
  const std::string arm_name = std::string(m.name.c_str()) + " " + arm.name.c_str();
  const std::vector<Case> cases = {
      {"FK, whole tree (" + std::to_string(m.num_links) + " links), ours",
       [&](int s) {
         forwardKinematics(m, configs[s].data(), frames.data());
         g_sink = g_sink + frames[arm.tcp_link].p.x();
       }},
      {"FK, root to " + arm_name + " TCP, KDL ChainFkSolverPos_recursive",
       [&](int s) {
         for (size_t k = 0; k < kdl_joints.size(); ++k) kdl_q(k) = configs[s][kdl_joints[k]];
         kdl_fk.JntToCart(kdl_q, kdl_out);
         g_sink = g_sink + kdl_out.p.x();
       }},
      {"closed form " + arm_name + ", arm angle, 1 branch",
       [&](int s) {
         const ArmSolution<double> r = solveArm(g, bases[s], targets[s], ArmAlgorithm::kArmAngle, values[s], branches[s]);
         g_sink = g_sink + r.q[6];
       }},
      {"closed form " + arm_name + ", fixed joint 3, 1 branch",
       [&](int s) {
         const ArmSolution<double> r = solveArm(g, bases[s], targets[s], ArmAlgorithm::kFixedJoint3,
                                                configs[s][arm.joint[2]], ArmBranch());
         g_sink = g_sink + r.q[6];
       }},
      {"closed form " + arm_name + ", fixed joint 1, 1 branch",
       [&](int s) {
         const ArmSolution<double> r = solveArm(g, bases[s], targets[s], ArmAlgorithm::kFixedJoint1,
                                                configs[s][arm.joint[0]], ArmBranch());
         g_sink = g_sink + r.q[6];
       }},
      {"closed form " + arm_name + ", arm angle, all 8 branches",
       [&](int s) {
         solveArmAllBranches(g, bases[s], targets[s], ArmAlgorithm::kArmAngle, values[s], all);
         g_sink = g_sink + all[7].q[6];
       }},
  };

  const auto overhead = bench::summarize(timeCalls(samples, 1, [](int) {}));
  std::vector<Row> rows;
  for (const Case& c : cases) {
    timeCalls(samples / 10, 16, c.fn);  // warm caches and clocks
    rows.push_back({c.what, bench::summarize(timeCalls(samples, 16, c.fn)), bench::summarize(timeCalls(samples, 1, c.fn))});
  }

  char line[512];
  std::string table;
  std::snprintf(line, sizeof line, "%s: %d timing samples over %d distinct random configurations within the limits; "
                "batched = mean of 16 consecutive calls per sample; single = one call per sample, clock overhead "
                "included (median %.0f ns, p99 %.0f ns)\n\n",
                m.name.c_str(), samples, kPool, overhead.median, overhead.p99);
  table += line;
  table += "| what | median (ns) | p99 (ns) | p99.9 (ns) | max (ns) | single median | single p99 | single max |\n";
  table += "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line, "| %s | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f |\n", r.what.c_str(),
                  r.batched.median, r.batched.p99, r.batched.p999, r.batched.max, r.single.median, r.single.p99,
                  r.single.max);
    table += line;
  }
  std::fputs(table.c_str(), stdout);
  if (!markdown.empty()) std::ofstream(markdown) << table;
  return 0;
}

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_bench_kinematics", argc, argv, run); }
