// Whole-body IK benchmark on Justin: ours (closed-form arms inside LM over
// torso and arm angles) against the nonlinear baseline (plain LM
// over all joints, NonlinearSolver) and Orocos KDL's TreeIkSolverPos_NR_JL on
// the same tree, targets and initial guesses, in the same process. Every result
// goes through the same validity check (both TCPs within 1e-6 m / 1e-6 rad,
// passive joint on its coupling, all joints within their limits, q2 within
// its q1-dependent limits). KDL knows neither the passive coupling nor the
// variable limits: its torso_4 is recoupled before the check. The baseline
// returns its joints recoupled too; for both, "coupling ignored" checks the
// solver's own joint vector with torso_4 free.
// Workloads:
//   tray: the daemon's demo. The base drives a 0.2 m circle (turning with
//         it) while both hands hold a tray fixed in the world: in the base
//         frame both TCP targets move; each solver warm-starts from its last result
//         (and, in the "motion continued" rows, ours as hrikd's IK task does: from the
//         last result moved on by its last step, continueMotion).
//   paths: smooth random joint-space paths (their TCPs are the targets), tracked.
//   (tracking: 100,000 solves each for ours, with the implicit and the
//   finite-difference Jacobian; the first 1000 for the baseline and KDL)
//   nearby: random valid configurations, guess within 0.05 rad of them.
//
//   hrik_bench_whole_body [--model models/justin.yaml] [--targets N] [--quick] [--markdown FILE]
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeiksolverpos_nr_jl.hpp>
#include <kdl/treeiksolvervel_wdls.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bench_common.h"
#include "main_guard.h"
#include "hrik/solve/continuity.h"
#include "hrik/solve/nonlinear_solver.h"
#include "hrik/solve/solver.h"
#include "hrik/solve/whole_body_solver.h"
#include "hrik/workloads/configurations.h"
#include "hrik/workloads/paths.h"
#include "hrik/workloads/targets.h"
#include "hrik_rt/demo_targets.h"
#include "kdl_from_model.h"
#include "latency_stats.h"

namespace {

using namespace hrik;
using Clock = std::chrono::steady_clock;
using Targets = std::array<Pose<double>, kMaxArms>;

struct Outcome {
  Outcome(std::string s, std::string w) : solver(std::move(s)), workload(std::move(w)) {}
  std::string solver, workload;
  int runs = 0, valid = 0;
  int valid_uncoupled = -1;  // KDL, baseline: valid when torso_4 may move freely (coupling not checked)
  std::vector<double> us;
  std::vector<double> tcp_error;  // worst of position (m) and rotation (rad) over both arms
  std::vector<double> criteria;    // ours: each result's criteria total (twice the LM cost)
};

Targets tcpTargets(const Model& m, const JointVector<double>& q) { return workloads::tcpTargets(m, q).pose; }

}  // namespace

int run(int argc, char** argv) {
  const bench::Args args = bench::parseArgs(argc, argv, "justin.yaml", "targets", 20000, 300);
  const auto model = bench::loadOrExit(args.model_path);
  const Model& m = *model;
  WholeBodySolver ours(m);
  WholeBodyOptions iterative_options;
  iterative_options.restarts = kDefaultIterativeRestarts;  // the iterative variant's default
  WholeBodySolver ours_iterative(m, iterative_options);
  NonlinearSolver baseline(m);
  if (!ours.valid() || !baseline.valid()) {
    std::fprintf(stderr, "error: %s is not covered by the whole-body solver\n", args.model_path.c_str());
    return 1;
  }

  // KDL: the whole tree, the TCPs as endpoints, the static limits.
  const KDL::Tree tree = kdlTree(m);
  const KDL::Tree numbered = tree;  // copies number their joints as the solvers' copies do
  std::vector<int> kdl_to_ours(numbered.getNrOfJoints(), -1);
  for (const auto& [name, element] : numbered.getSegments())
    if (element.segment.getJoint().getType() != KDL::Joint::None)
      kdl_to_ours[element.q_nr] = m.links[m.findLink(name)].joint;
  const unsigned nj = numbered.getNrOfJoints();
  KDL::JntArray lo(nj), hi(nj), kq(nj), kq_init(nj);
  for (unsigned k = 0; k < nj; ++k) lo(k) = m.joints[kdl_to_ours[k]].lower, hi(k) = m.joints[kdl_to_ours[k]].upper;
  std::vector<std::string> endpoints;
  for (int a = 0; a < m.num_arms; ++a) endpoints.push_back(m.links[m.arms[a].tcp_link].name.c_str());
  KDL::TreeFkSolverPos_recursive kdl_fk(tree);
  KDL::TreeIkSolverVel_wdls kdl_vel(tree, endpoints);
  KDL::TreeIkSolverPos_NR_JL kdl_ik(tree, endpoints, lo, hi, kdl_fk, kdl_vel, 100, 1e-6);  // KDL's defaults
  {  // the joint mapping is right: KDL's FK of a configuration gives our TCPs
    std::mt19937_64 check(1);
    const JointVector<double> q = workloads::randomConfiguration(m, check);
    LinkFrames<double> f;
    forwardKinematics(m, q.data(), f.data());
    for (unsigned k = 0; k < nj; ++k) kq(k) = q[kdl_to_ours[k]];
    KDL::Frame tcp;
    kdl_fk.JntToCart(kq, tcp, endpoints[0]);
    std::printf("KDL mapping check: TCP difference %.2g m\n", (fromKdl(tcp).p - f[m.arms[0].tcp_link].p).norm());
  }

  std::array<const Pose<double>*, kMaxArms> active{};
  auto record = [&](Outcome& o, const Targets& t, const JointVector<double>& q, double us) {
    for (int a = 0; a < m.num_arms; ++a) active[a] = &t[a];
    ++o.runs;
    const ValidityReport report = checkValidity(m, q.data(), active.data());
    o.valid += report.valid;
    o.tcp_error.push_back(report.finite ? std::max(report.position_error, report.rotation_error)
                                        : std::numeric_limits<double>::infinity());  // no error measured: NaN joints
    o.us.push_back(us);
  };
  auto runOurs = [&](Outcome& o, const Targets& t, const JointVector<double>& init, const Targets* previous,
                     WholeBodySolver* solver = nullptr) {
    std::array<const Pose<double>*, kMaxArms> tp{}, pp{};
    for (int a = 0; a < m.num_arms; ++a) tp[a] = &t[a], pp[a] = previous ? &(*previous)[a] : nullptr;
    const auto t0 = Clock::now();
    const SolveResult& r =
        // Tracking rows continue the previous command (init); the guess rows
        // are cold: a q_previous would bound every joint's step from the guess.
        (solver ? *solver : ours).solve(tp.data(), init.data(), previous ? init.data() : nullptr,
                                        previous ? pp.data() : nullptr);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    record(o, t, r.q, us);
    o.criteria.push_back(r.criteria.total());
    return r.q;
  };
  auto runBaseline = [&](Outcome& o, const Targets& t, const JointVector<double>& init) {
    std::array<const Pose<double>*, kMaxArms> tp{};
    for (int a = 0; a < m.num_arms; ++a) tp[a] = &t[a];
    const auto t0 = Clock::now();
    const SolveResult& r = baseline.solve(tp.data(), init.data(), init.data());
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    ValidityTolerances uncoupled;
    uncoupled.coupling = 1e300;
    if (o.valid_uncoupled < 0) o.valid_uncoupled = 0;
    o.valid_uncoupled += checkValidity(m, baseline.iterate().data(), tp.data(), uncoupled).valid;
    record(o, t, r.q, us);
    return r.q;
  };
  auto runKdl = [&](Outcome& o, const Targets& t, const JointVector<double>& init) {
    for (int a = 0; a < m.num_arms; ++a) active[a] = &t[a];
    for (unsigned k = 0; k < nj; ++k) kq_init(k) = init[kdl_to_ours[k]];
    KDL::Frames goal;
    for (int a = 0; a < m.num_arms; ++a) goal[endpoints[a]] = toKdl(t[a]);
    const auto t0 = Clock::now();
    kdl_ik.CartToJnt(kq_init, goal, kq);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    JointVector<double> q = init;
    for (unsigned k = 0; k < nj; ++k) q[kdl_to_ours[k]] = kq(k);
    ValidityTolerances uncoupled;
    uncoupled.coupling = 1e300;
    if (o.valid_uncoupled < 0) o.valid_uncoupled = 0;
    o.valid_uncoupled += checkValidity(m, q.data(), active.data(), uncoupled).valid;
    applyPassiveCouplings(m, q.data());
    record(o, t, q, us);
    return q;
  };

  std::mt19937_64 rng(11);
  const int n = args.count;
  Outcome tray_ours("hrik subchains", "tray (base drives a circle)"), tray_kdl("KDL TreeIkSolverPos_NR_JL", "tray (base drives a circle)");
  Outcome path_ours("hrik subchains", "smooth joint paths"), path_kdl("KDL TreeIkSolverPos_NR_JL", "smooth joint paths");
  Outcome near_ours("hrik subchains", "guess within 0.05 rad"), near_kdl("KDL TreeIkSolverPos_NR_JL", "guess within 0.05 rad");
  Outcome cold_ours("hrik subchains", "random guess"), cold_kdl("KDL TreeIkSolverPos_NR_JL", "random guess");
  const char* base_name = "hrik nonlinear (baseline)";
  Outcome tray_base(base_name, "tray (base drives a circle)"), path_base(base_name, "smooth joint paths");
  Outcome near_base(base_name, "guess within 0.05 rad"), cold_base(base_name, "random guess");
  Outcome near_iter("hrik subchains-iterative (" + std::to_string(kDefaultIterativeRestarts) + " restarts)", "guess within 0.05 rad");
  Outcome cold_iter("hrik subchains-iterative (" + std::to_string(kDefaultIterativeRestarts) + " restarts)", "random guess");
  // Tracking: 100,000 solves per workload for ours (its p99.9 rests on 100), the
  // first kCompared of the same steps for the baseline and KDL (KDL takes
  // ~60 ms a solve). Each solver runs the whole sequence on its own, so none
  // finds its caches evicted by another between two steps.
  const int n_track = n <= 300 ? n : 100000;
  const int n_compared = std::min(n_track, 1000);
  struct Step {
    Targets t, previous;
    bool restart = false;         // a new path: every solver starts again from `start`
    JointVector<double> start{};
  };
  std::vector<Step> tray(n_track), paths(n_track);
  {
    // Tray: the daemon's demo (hrik_rt/demo_targets.h), one lap per 2000 steps.
    const rt::TrayDemo demo(m);
    Targets previous = tcpTargets(m, demo.home());
    for (int i = 0; i < n_track; ++i) {
      Step& st = tray[i];
      demo.targetsAtAngle(2.0 * kPi * i / 2000.0, st.t.data());
      st.previous = previous;
      st.restart = i == 0;
      st.start = demo.home();
      previous = st.t;
    }
  }
  for (int done = 0; done < n_track;) {
    // Smooth random joint-space paths of 500 steps (their TCPs are the targets).
    const workloads::SmoothPath path = workloads::smoothPath(m, rng);
    auto at = [&](int step) { return path.at(step); };
    Targets previous = tcpTargets(m, at(0));
    for (int step = 1; step <= 500 && done < n_track; ++step, ++done) {
      Step& st = paths[done];
      st.t = tcpTargets(m, at(step));
      st.previous = previous;
      st.restart = step == 1;
      st.start = at(0);
      previous = st.t;
    }
  }
  // Runs `solve(step, q_init) -> q` over the first `count` steps, warm-started.
  auto track = [&](const std::vector<Step>& steps, int count, auto&& solve) {
    JointVector<double> q{};
    for (int i = 0; i < count; ++i) {
      if (steps[i].restart) q = steps[i].start;
      q = solve(steps[i], q);
    }
  };
  WholeBodyOptions fd_options;
  fd_options.derivatives = Derivatives::kFiniteDifferences;
  WholeBodySolver ours_fd(m, fd_options);
  WholeBodyOptions tight_options;  // the stop rule's trade: criteria against time
  tight_options.cost_change_tolerance = 1e-10;
  WholeBodySolver ours_tight(m, tight_options);
  Outcome tray_tight("hrik subchains, cost-change tolerance 1e-10", "tray (base drives a circle)");
  Outcome path_tight("hrik subchains, cost-change tolerance 1e-10", "smooth joint paths");
  Outcome tray_fd("hrik subchains, finite-difference Jacobian", "tray (base drives a circle)");
  Outcome path_fd("hrik subchains, finite-difference Jacobian", "smooth joint paths");
  Outcome tray_own("hrik subchains, own time (min of 3 runs of each solve)", "tray (base drives a circle)");
  Outcome path_own("hrik subchains, own time (min of 3 runs of each solve)", "smooth joint paths");
  Outcome tray_continued("hrik subchains, motion continued (as hrikd)", "tray (base drives a circle)");
  Outcome path_continued("hrik subchains, motion continued (as hrikd)", "smooth joint paths");
  Outcome tray_continued_own("hrik subchains, motion continued, own time", "tray (base drives a circle)");
  Outcome path_continued_own("hrik subchains, motion continued, own time", "smooth joint paths");
  // As hrikd's IK task: each solve continues the last result (q_previous) from
  // where its last step, continued, leads (q_init); a step that was not solved
  // within the bound is not continued.
  auto trackContinued = [&](const std::vector<Step>& steps, int count, Outcome& o, Outcome& own) {
    JointVector<double> last{}, last_step{};
    for (int i = 0; i < count; ++i) {
      const Step& st = steps[i];
      if (st.restart) last = st.start, last_step = JointVector<double>{};
      std::array<const Pose<double>*, kMaxArms> tp{}, pp{};
      for (int a = 0; a < m.num_arms; ++a) tp[a] = &st.t[a], pp[a] = &st.previous[a];
      JointVector<double> predicted{};
      continueMotion(m, last.data(), last_step.data(), tp.data(), predicted.data());
      // Three runs from the same inputs (bit-identical results): the first
      // is the single-shot row's, the fastest the own time's.
      JointVector<double> q{};
      bool solved = false;
      double criteria = 0, first_us = 0, fastest = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        const auto t0 = Clock::now();
        const SolveResult& r = ours.solve(tp.data(), predicted.data(), last.data(), pp.data());
        const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        fastest = std::min(fastest, us);
        if (k == 0) q = r.q, solved = r.status == SolveStatus::kSolved, criteria = r.criteria.total(), first_us = us;
      }
      record(o, st.t, q, first_us);
      record(own, st.t, q, fastest);
      o.criteria.push_back(criteria);
      own.criteria.push_back(criteria);
      for (int j = 0; j < m.num_joints; ++j) last_step[j] = solved ? q[j] - last[j] : 0.0;
      last = q;
    }
  };
  for (auto [steps, o_ours, o_fd, o_tight, o_own, o_continued, o_continued_own, o_base, o_kdl] :
       {std::make_tuple(&tray, &tray_ours, &tray_fd, &tray_tight, &tray_own, &tray_continued, &tray_continued_own,
                        &tray_base, &tray_kdl),
        std::make_tuple(&paths, &path_ours, &path_fd, &path_tight, &path_own, &path_continued, &path_continued_own,
                        &path_base, &path_kdl)}) {
    track(*steps, n_track, [&](const Step& st, const JointVector<double>& q) { return runOurs(*o_ours, st.t, q, &st.previous); });
    track(*steps, n_track,
          [&](const Step& st, const JointVector<double>& q) { return runOurs(*o_fd, st.t, q, &st.previous, &ours_fd); });
    track(*steps, n_track,
          [&](const Step& st, const JointVector<double>& q) { return runOurs(*o_tight, st.t, q, &st.previous, &ours_tight); });
    // The solver's own time: each solve three times from the same inputs
    // (bit-identical results), the fastest kept; what remains of the tail is
    // the solver's, not the host's interruptions.
    track(*steps, n_track, [&](const Step& st, const JointVector<double>& q) {
      Outcome scratch("", "");
      JointVector<double> r = runOurs(*o_own, st.t, q, &st.previous);
      for (int k = 0; k < 2; ++k) {
        runOurs(scratch, st.t, q, &st.previous);
        o_own->us.back() = std::min(o_own->us.back(), scratch.us.back());
      }
      return r;
    });
    track(*steps, n_compared, [&](const Step& st, const JointVector<double>& q) { return runBaseline(*o_base, st.t, q); });
    trackContinued(*steps, n_track, *o_continued, *o_continued_own);
    track(*steps, n_compared, [&](const Step& st, const JointVector<double>& q) { return runKdl(*o_kdl, st.t, q); });
  }
  for (int i = 0; i < n; ++i) {
    const JointVector<double> q = workloads::validConfiguration(m, rng);
    const Targets t = tcpTargets(m, q);
    const JointVector<double> guess = workloads::nearbyGuess(m, q, 0.05, rng);
    runOurs(near_ours, t, guess, nullptr);
    runOurs(near_iter, t, guess, nullptr, &ours_iterative);
    runBaseline(near_base, t, guess);
    runKdl(near_kdl, t, guess);
    const JointVector<double> random_guess = workloads::randomConfiguration(m, rng);
    runOurs(cold_ours, t, random_guess, nullptr);
    runOurs(cold_iter, t, random_guess, nullptr, &ours_iterative);
    runBaseline(cold_base, t, random_guess);
    runKdl(cold_kdl, t, random_guess);
  }

  std::string table;
  char line[512];
  std::snprintf(line, sizeof line, "%s: tracking %d solves per workload for hrik, the first %d of them for the baseline and KDL; "
                "nearby and random guesses %d targets per solver; valid = both TCPs within 1e-6 m / 1e-6 rad, "
                "passive joint on its coupling, every joint within its (variable) limits; TCP error: the worse of metres and radians; "
                "criteria: the median over the results of the criteria total (sum of squared weighted residuals, ours only)\n\n",
                m.name.c_str(), n_track, n_compared, n);
  table += line;
  table += "| workload | solver | valid | valid, coupling ignored | median TCP error | criteria, median | median (us) | p99 (us) | p99.9 (us) | max (us) |\n"
           "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Outcome* o :
       {&tray_ours, &tray_own, &tray_continued, &tray_continued_own, &tray_fd, &tray_tight, &tray_base, &tray_kdl,
        &path_ours, &path_own, &path_continued, &path_continued_own, &path_fd, &path_tight, &path_base, &path_kdl,
        &near_ours, &near_iter, &near_base,
        &near_kdl, &cold_ours, &cold_iter, &cold_base, &cold_kdl}) {
    const bench::LatencySummary s = bench::summarize(o->us);
    char uncoupled[32] = "-";
    if (o->valid_uncoupled >= 0) std::snprintf(uncoupled, sizeof uncoupled, "%.3f %%", 100.0 * o->valid_uncoupled / o->runs);
    std::vector<double> err = o->tcp_error;
    std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
    char criteria[32] = "-";
    if (!o->criteria.empty()) {
      std::vector<double> c = o->criteria;
      std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
      std::snprintf(criteria, sizeof criteria, "%.3g", c[c.size() / 2]);
    }
    std::snprintf(line, sizeof line, "| %s | %s | %.3f %% | %s | %.1e | %s | %.2f | %.2f | %.2f | %.2f |\n",
                  o->workload.c_str(), o->solver.c_str(), 100.0 * o->valid / o->runs, uncoupled, err[err.size() / 2],
                  criteria, s.median, s.p99, s.p999, s.max);
    table += line;
  }
  std::fputs(table.c_str(), stdout);
  if (!args.markdown.empty()) std::ofstream(args.markdown) << table;
  return 0;
}

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_bench_whole_body", argc, argv, run); }
