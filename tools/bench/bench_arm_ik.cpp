// Single-arm IK benchmark: ours (arm-angle LM + complete search) against
// Orocos KDL's ChainIkSolverPos_LMA and ChainIkSolverPos_NR_JL on the same
// robot, targets and initial guesses, in the same process. Every result goes
// through the same validity check (TCP within 1e-6 m / 1e-6 rad, joints
// within limits). Two workloads: cold solves from a uniformly random guess,
// and tracking a smooth path warm-started from the previous solution.
//
//   hrik_bench_arm_ik [--model models/lwr.yaml] [--targets N] [--quick] [--markdown FILE]
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bench_common.h"
#include "main_guard.h"
#include "hrik/solve/arm_ik.h"
#include "hrik/workloads/configurations.h"
#include "kdl_from_model.h"
#include "latency_stats.h"

namespace {

using namespace hrik;
using Clock = std::chrono::steady_clock;

struct Outcome {
  Outcome(std::string s, std::string w) : solver(std::move(s)), workload(std::move(w)) {}
  std::string solver, workload;
  int runs = 0, valid = 0;
  std::vector<double> us;
};

}  // namespace

int run(int argc, char** argv) {
  const bench::Args args = bench::parseArgs(argc, argv, "lwr.yaml", "targets", 20000, 300);
  const int targets = args.count;
  const std::string& markdown = args.markdown;
  const auto model = bench::loadOrExit(args.model_path);
  const Model& m = *model;
  const Arm& arm = m.arms[0];
  ArmIkSolver ours(m, 0);
  ArmIkOptions jet_options;
  jet_options.derivatives = Derivatives::kAutomatic;
  ArmIkSolver ours_jets(m, 0, jet_options);

  // KDL on the chain from the root to the arm's TCP, with the same limits.
  std::vector<int> kdl_joints;
  const KDL::Chain chain = kdlChain(m, 0, arm.tcp_link, &kdl_joints);
  const unsigned nj = chain.getNrOfJoints();
  KDL::JntArray lo(nj), hi(nj), kq(nj), kq_init(nj);
  for (unsigned k = 0; k < nj; ++k) lo(k) = m.joints[kdl_joints[k]].lower, hi(k) = m.joints[kdl_joints[k]].upper;
  KDL::ChainIkSolverPos_LMA lma(chain, 1e-9, 500, 1e-15);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv vel(chain);
  KDL::ChainIkSolverPos_NR_JL nrjl(chain, lo, hi, fk, vel, 500, 1e-9);

  std::mt19937_64 rng(7);
  std::vector<Pose<double>> goal(targets);
  std::vector<JointVector<double>> guess(targets);
  for (int i = 0; i < targets; ++i) {
    const JointVector<double> q = workloads::randomConfiguration(m, rng);
    LinkFrames<double> f;
    forwardKinematics(m, q.data(), f.data());
    goal[i] = f[arm.tcp_link];
    guess[i] = workloads::randomConfiguration(m, rng);
  }
  std::array<const Pose<double>*, kMaxArms> active{};

  auto record = [&](Outcome& o, const Pose<double>& target, const JointVector<double>& q, double us) {
    active[0] = &target;
    ++o.runs;
    o.valid += checkValidity(m, q.data(), active.data()).valid;
    o.us.push_back(us);
  };
  auto runKdl = [&](Outcome& o, const std::function<int(const KDL::JntArray&, const KDL::Frame&, KDL::JntArray&)>& ik,
                    const Pose<double>& target, const JointVector<double>& init) {
    for (unsigned k = 0; k < nj; ++k) kq_init(k) = init[kdl_joints[k]];
    const KDL::Frame f = toKdl(target);
    const auto t0 = Clock::now();
    ik(kq_init, f, kq);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    JointVector<double> q = init;
    for (unsigned k = 0; k < nj; ++k) q[kdl_joints[k]] = kq(k);
    record(o, target, q, us);
    return q;
  };
  auto lmaIk = [&](const KDL::JntArray& a, const KDL::Frame& f, KDL::JntArray& out) { return lma.CartToJnt(a, f, out); };
  auto nrjlIk = [&](const KDL::JntArray& a, const KDL::Frame& f, KDL::JntArray& out) { return nrjl.CartToJnt(a, f, out); };
  auto runOurs = [&](Outcome& o, const Pose<double>& target, const JointVector<double>& init, ArmIkSolver& solver) {
    const auto t0 = Clock::now();
    const ArmIkResult& r = solver.solve(target, init.data());
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    record(o, target, r.q, us);
    return r.q;
  };
  // The solver's own time: the same solve three times (bit-identical
  // results), the fastest kept, so that host interruptions drop out of the tail.
  auto runOursOwn = [&](Outcome& o, const Pose<double>& target, const JointVector<double>& init, ArmIkSolver& solver) {
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const auto t0 = Clock::now();
      solver.solve(target, init.data());
      best = std::min(best, std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    const ArmIkResult& r = solver.solve(target, init.data());
    record(o, target, r.q, best);
    return r.q;
  };

  std::vector<Outcome> outcomes;
  // Cold: random target, random guess.
  Outcome cold_jets{"hrik, Jet derivatives", "random guess"};
  Outcome cold_own{"hrik (finite differences), own time (min of 3 runs of each solve)", "random guess"};
  Outcome cold_ours{"hrik (finite differences)", "random guess"}, cold_lma{"KDL ChainIkSolverPos_LMA", "random guess"},
      cold_nrjl{"KDL ChainIkSolverPos_NR_JL", "random guess"};
  // Each solver runs the whole sequence on its own: KDL's millisecond
  // solves between two of ours would evict our caches and time that instead.
  for (int i = 0; i < targets; ++i) runOurs(cold_ours, goal[i], guess[i], ours);
  for (int i = 0; i < targets; ++i) runOursOwn(cold_own, goal[i], guess[i], ours);
  for (int i = 0; i < targets; ++i) runOurs(cold_jets, goal[i], guess[i], ours_jets);
  for (int i = 0; i < targets; ++i) runKdl(cold_lma, lmaIk, goal[i], guess[i]);
  for (int i = 0; i < targets; ++i) runKdl(cold_nrjl, nrjlIk, goal[i], guess[i]);
  // Tracking: the TCP circles (radius 0.1 m, 2 mm steps) about a reachable
  // pose with its orientation held; each solver warm-starts from its own last result.
  Outcome track_jets{"hrik, Jet derivatives", "tracking"};
  Outcome track_own{"hrik (finite differences), own time (min of 3 runs of each solve)", "tracking"};
  Outcome track_ours{"hrik (finite differences)", "tracking"}, track_lma{"KDL ChainIkSolverPos_LMA", "tracking"},
      track_nrjl{"KDL ChainIkSolverPos_NR_JL", "tracking"};
  {
    JointVector<double> start{};
    const double bent[kArmJoints] = {0.2, 0.7, -0.3, 1.3, 0.4, -0.8, 0.1};
    for (int k = 0; k < kArmJoints; ++k) start[arm.joint[k]] = bent[k];
    LinkFrames<double> f;
    forwardKinematics(m, start.data(), f.data());
    const Pose<double> centre = f[arm.tcp_link];
    std::vector<Pose<double>> circle(targets, centre);
    for (int i = 0; i < targets; ++i) {
      const double a = 2.0 * kPi * i * 0.002 / (2.0 * kPi * 0.1);
      circle[i].p += 0.1 * Eigen::Vector3d(std::cos(a) - 1.0, std::sin(a), 0.0);
    }
    auto track = [&](auto&& solve) {  // one solver over the whole circle, warm-started
      JointVector<double> q = start;
      for (int i = 0; i < targets; ++i) q = solve(circle[i], q);
    };
    track([&](const Pose<double>& t, const JointVector<double>& q) { return runOurs(track_ours, t, q, ours); });
    track([&](const Pose<double>& t, const JointVector<double>& q) { return runOursOwn(track_own, t, q, ours); });
    track([&](const Pose<double>& t, const JointVector<double>& q) { return runOurs(track_jets, t, q, ours_jets); });
    track([&](const Pose<double>& t, const JointVector<double>& q) { return runKdl(track_lma, lmaIk, t, q); });
    track([&](const Pose<double>& t, const JointVector<double>& q) { return runKdl(track_nrjl, nrjlIk, t, q); });
  }
  for (Outcome* o : {&cold_ours, &cold_own, &cold_jets, &cold_lma, &cold_nrjl, &track_ours, &track_own, &track_jets,
                     &track_lma, &track_nrjl})
    outcomes.push_back(*o);

  std::string table;
  char line[512];
  std::snprintf(line, sizeof line, "%s: %d targets per workload; valid = TCP within 1e-6 m / 1e-6 rad and every joint within its limits\n\n",
                m.name.c_str(), targets);
  table += line;
  table += "| workload | solver | valid | median (us) | p99 (us) | p99.9 (us) | max (us) |\n|---|---|---:|---:|---:|---:|---:|\n";
  for (const Outcome& o : outcomes) {
    const bench::LatencySummary s = bench::summarize(o.us);
    std::snprintf(line, sizeof line, "| %s | %s | %.3f %% | %.2f | %.2f | %.2f | %.2f |\n", o.workload.c_str(),
                  o.solver.c_str(), 100.0 * o.valid / o.runs, s.median, s.p99, s.p999, s.max);
    table += line;
  }
  std::fputs(table.c_str(), stdout);
  if (!markdown.empty()) std::ofstream(markdown) << table;
  return 0;
}

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_bench_arm_ik", argc, argv, run); }
