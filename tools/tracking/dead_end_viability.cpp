// Could a look-ahead avoid one arm's flagged reconfigurations along the
// tracking paths? (docs/tracking.md, section "Looking ahead".) The solver
// tracks each path directly (q_init its last solution moved on by its last
// step, continueMotion, as the IK task predicts; it starts on the path's own
// first configuration). After every solve that is not itself flagged, the
// result is continued along the target's last motion extrapolated for
// --horizon periods, each predicted period the way a warm start continues
// (armAngleNearestShoulder, a crossing's flipped signs by the motion
// continued), then the nearest of nine arm angles 0.01 rad apart. Where that
// continuation first falls short of the horizon (an alarm), the tool asks:
//   - does the path's own configuration, continued the same way, last the
//     horizon, on the extrapolated targets and on the path's true ones?
//   - given the true targets (which no IK task has), does a continuation
//     within the bound and the limits run through every period of the
//     horizon (viability, backwards over a grid of arm angles, every
//     branch), from the solver's result itself, from any solution within the
//     bound of its last one, and from the path's own configuration?
// --every-period asks the second of those at every period in alarm too.
// --plan (the same oracle) instead makes the commands follow a viable plan
// through the horizon at each alarm on the true targets (from the viable
// solution nearest the solver's result, each period the nearest viable
// successor), then the solver again; what is counted are the solver's
// flagged episodes that remain.
//
//   hrik_dead_end_viability --model FILE.yaml [--kind tame|full-range|singular]
//       [--paths N] [--duration S] [--seed S] [--horizon H] [--window RAD] [--spacing RAD]
//       [--every-period] [--plan]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hrik/loader/model_loader.h"
#include "hrik/solve/continuity.h"
#include "hrik/solve/limit_room.h"
#include "hrik/solve/solver.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/arm_continuation.h"
#include "hrik/workloads/tracking_paths.h"
#include "main_guard.h"
#include "options.h"

namespace {

using namespace hrik;
using namespace hrik::workloads;

// Grid points per period at most: beyond this a run takes hours.
constexpr int kMaxGridAngles = 2001;

struct Options {
  std::string model;
  PathKind kind = PathKind::kTame;
  int paths = 4;
  double duration = 20;
  std::uint64_t seed = 1;
  int horizon = 20;           // periods
  double window = 0.6;        // radians of arm angle either side of each period's centre
  double spacing = 0.01;      // radians between the grid's arm angles
  bool every_period = false;  // viability at every period in alarm too (slow)
  bool plan = false;          // an oracle: follow a viable plan through each alarm
};

constexpr const char* kUsage =
    "usage: hrik_dead_end_viability --model FILE.yaml [--kind tame|full-range|singular] [--paths N]\n"
    "          [--duration S] [--seed S] [--horizon H] [--window RAD] [--spacing RAD] [--every-period]\n"
    "          [--plan]\n";

Options parse(int argc, char** argv) {
  Options o;
  tools::Options cli("hrik_dead_end_viability", kUsage);
  std::string kind = "tame";
  cli.text("--model", &o.model);
  cli.text("--kind", &kind);
  cli.integer("--paths", &o.paths, 1, 10000);
  cli.number("--duration", &o.duration, 1.0, 1e5);
  cli.unsignedInteger("--seed", &o.seed);
  cli.integer("--horizon", &o.horizon, 1, 1000);
  cli.number("--window", &o.window, 0.0, kPi);
  cli.number("--spacing", &o.spacing, 1e-4, 1.0);
  cli.flag("--every-period", &o.every_period);
  cli.flag("--plan", &o.plan);
  cli.parse(argc, argv);
  if (o.model.empty()) cli.fail("--model is required");
  if (!pathKindFromName(kind, &o.kind)) cli.fail("--kind: '" + kind + "' is not tame, full-range or singular");
  if (2.0 * o.window / o.spacing + 1.0 > kMaxGridAngles)
    cli.fail("--window / --spacing: more than " + std::to_string(kMaxGridAngles) + " arm angles per period");
  return o;
}

// The target's last motion, continued: period j's pose (0: the current one).
struct Extrapolation {
  Pose<double> now;
  Vec3<double> velocity, axis;
  double angle = 0.0;
  Extrapolation(const Pose<double>& before, const Pose<double>& current) : now(current) {
    velocity = current.p - before.p;
    const Eigen::AngleAxisd turn(Mat3<double>(current.R * before.R.transpose()));
    axis = turn.axis();
    angle = turn.angle();
  }
  Pose<double> ahead(int j) const { return {rotationAbout<double>(axis, j * angle) * now.R, now.p + j * velocity}; }
};

// One arm's fixed frame, limits and step bounds.
struct ArmSetting {
  const SrsGeometry* g;
  Pose<double> base;
  ArmLimits limits;
  ArmContinuation bounds;  // inv_step_bound only

  // The step from joints `from` to s, as armStep measures it.
  double stepFrom(const double* from, const ArmSolution<double>& s) const {
    ArmContinuation c = bounds;
    std::copy(from, from + kArmJoints, c.reference.begin());
    return armStep(s, c);
  }
};

struct Prediction {
  int periods = 0;          // continued within the bound and the limits
  bool left_reach = false;  // stopped where a predicted target is beyond the arm's reach
};

// How many of the targets ahead[1..] the arm continues from s (after
// `previous`) within the bound and the limits. A predicted target beyond
// the arm's reach ends the count as lasting: there the extrapolation runs
// on straight past full reach, where a path can only turn back, so it says
// nothing about this arm's configuration.
Prediction periodsAhead(const ArmSetting& a, const std::vector<Pose<double>>& ahead, const ArmSolution<double>& s,
                        const double* previous) {
  // Each predicted period: the nearest of these arm angles around the warm
  // start's, a cheap stand-in for the trade LM makes in a solve.
  constexpr int kScan = 4;
  constexpr double kScanSpacing = 0.01;
  const int steps = static_cast<int>(ahead.size()) - 1;
  ArmContinuation last = a.bounds;
  std::copy(previous, previous + kArmJoints, last.reference.begin());
  ArmSolution<double> current = s;
  ArmBranch branch = branchOf(*a.g, ArmAlgorithm::kArmAngle, s.q.data());
  for (int j = 1; j <= steps; ++j) {
    double predicted[kArmJoints];
    for (int k = 0; k < kArmJoints; ++k) predicted[k] = 2.0 * current.q[k] - last.reference[k];
    std::copy(current.q.begin(), current.q.end(), last.reference.begin());
    double psi = armAngleNearestShoulder(*a.g, a.base, ahead[j], current.q.data());
    seedNearReference(*a.g, a.base, ahead[j], last, psi, branch, predicted);
    const ArmAngleTarget<double> at = prepareArmAngleTarget(*a.g, a.base, ahead[j]);
    double best = INFINITY;
    bool reached = false;
    ArmSolution<double> next;
    for (int i = -kScan; i <= kScan; ++i) {
      ArmSolution<double> t = solveArmAtAngle(*a.g, at, wrapAngle(psi + i * kScanSpacing), branch);
      reached = reached || reachesTarget(t.status);
      if (!fitArmToLimits(t, a.limits)) continue;
      const double d = armStep(t, last);
      if (d < best) {
        best = d;
        next = t;
      }
    }
    if (!reached) return {steps, true};
    if (!withinStepBound(best)) return {j - 1, false};
    current = next;
  }
  return {steps, false};
}

// Viability over the horizon, backwards: which solutions of each period
// continue within the bound and the limits through the last period. Each
// period's grid is centred where `centre` continues (the arm angle nearest
// its shoulder, which near axis 1's line turns fast with the target).
class Viability {
 public:
  Viability(const ArmSetting& a, const std::vector<Pose<double>>& ahead, const ArmSolution<double>& centre,
            const Options& o)
      : a_(a),
        G_(2 * static_cast<int>(std::lround(o.window / o.spacing)) + 1),
        H_(static_cast<int>(ahead.size()) - 1),
        q_((H_ + 1) * G_),
        ok_((H_ + 1) * G_ * kB),
        v_((H_ + 1) * G_ * kB) {
    const ArmBranch branch = branchOf(*a.g, ArmAlgorithm::kArmAngle, centre.q.data());
    ArmSolution<double> c = centre;
    double psi = armAngleOf(*a.g, centre.q.data());
    for (int j = 0; j <= H_; ++j) {
      const ArmAngleTarget<double> at = prepareArmAngleTarget(*a.g, a.base, ahead[j]);
      if (j > 0) {
        psi = armAngleNearestShoulder(*a.g, a.base, ahead[j], c.q.data());
        const ArmSolution<double> next = solveArmAtAngle(*a.g, at, psi, branch);
        if (reachesTarget(next.status)) c = next;
      }
      for (int i = 0; i < G_; ++i) {
        solveArmAtAngleAllBranches(*a.g, at, wrapAngle(psi + (i - G_ / 2) * o.spacing), q_[j * G_ + i]);
        for (int b = 0; b < kB; ++b) ok_[(j * G_ + i) * kB + b] = fitArmToLimits(q_[j * G_ + i][b], a.limits);
      }
    }
    for (int s = 0; s < G_ * kB; ++s) v_[H_ * G_ * kB + s] = ok_[H_ * G_ * kB + s];
    for (int j = H_ - 1; j >= 0; --j)
      for (int s = 0; s < G_ * kB; ++s) {
        const int id = j * G_ * kB + s;
        v_[id] = ok_[id] && successor(j, state(j, s).q.data(), false) >= 0;
      }
  }
  // A viable state of period j + 1 within the bound of `from` (the nearest,
  // or the first found), or -1.
  int successor(int j, const double* from, bool nearest = true) const {
    int best = -1;
    double least = INFINITY;
    for (int t = 0; t < G_ * kB; ++t) {
      if (!v_[(j + 1) * G_ * kB + t]) continue;
      const double d = a_.stepFrom(from, state(j + 1, t));
      if (withinStepBound(d) && d < least) {
        least = d;
        best = t;
        if (!nearest) break;
      }
    }
    return best;
  }
  // Does s itself (a solution of period 0) continue through the horizon?
  bool continues(const ArmSolution<double>& s) const { return successor(0, s.q.data(), false) >= 0; }
  // The viable solution of period 0 within the bound of `previous` nearest
  // `preferred`, or -1.
  int start(const double* previous, const ArmSolution<double>& preferred) const {
    int best = -1;
    double least = INFINITY;
    for (int s = 0; s < G_ * kB; ++s) {
      if (!v_[s] || !withinStepBound(a_.stepFrom(previous, state(0, s)))) continue;
      const double d = a_.stepFrom(preferred.q.data(), state(0, s));
      if (d < least) {
        least = d;
        best = s;
      }
    }
    return best;
  }
  const ArmSolution<double>& state(int j, int s) const { return q_[j * G_ + s / kB][s % kB]; }
  int horizon() const { return H_; }

 private:
  static constexpr int kB = kNumArmBranches;
  const ArmSetting& a_;
  int G_, H_;
  std::vector<std::array<ArmSolution<double>, kNumArmBranches>> q_;
  std::vector<char> ok_, v_;
};

struct Tally {
  int solves = 0, flagged = 0, episodes = 0, warned_episodes = 0, warned_periods = 0, periods = 0;
  int alarms = 0, left_reach = 0, own_lasts_extrapolated = 0, own_lasts_true = 0;
  int result_viable = 0, any_viable = 0, own_viable = 0;
  int alarm_periods = 0, alarm_periods_viable = 0;
  int plans = 0, planned = 0;
};

// One period's arm: the solver's result, the path's own configuration, and
// the targets ahead of them.
struct Period {
  ArmSetting arm;
  ArmSolution<double> solved, own;
  double previous[kArmJoints], own_previous[kArmJoints];
  std::vector<Pose<double>> extrapolated, truth;
};

Period periodAt(const Model& m, const Continuity& continuity, const JointPath& path,
                const std::vector<Pose<double>>& targets, int k, const JointVector<double>& q,
                const JointVector<double>& last, int horizon) {
  const Arm& arm = m.arms[0];
  LinkFrames<double> frames;
  forwardKinematics(m, q.data(), frames.data());
  Period p{{&arm.geometry, frames[arm.base_link], armLimitsAt(m, arm, q.data()), {}}, {}, {}, {}, {}, {}, {}};
  p.solved.status = p.own.status = ArmStatus::kSolved;
  const JointVector<double> own = path.sample(k), own_before = path.sample(k - 1);
  for (int i = 0; i < kArmJoints; ++i) {
    const int j = arm.joint[i];
    p.arm.bounds.inv_step_bound[i] = 1.0 / stepBound(m, j, continuity);
    p.solved.q[i] = q[j];
    p.previous[i] = last[j];
    p.own.q[i] = own[j];
    p.own_previous[i] = own_before[j];
  }
  const Extrapolation motion(targets[k - 1], targets[k]);
  const int n = static_cast<int>(targets.size());
  p.extrapolated.resize(horizon + 1);
  p.truth.resize(horizon + 1);
  for (int j = 0; j <= horizon; ++j) {
    p.extrapolated[j] = motion.ahead(j);
    p.truth[j] = targets[std::min(k + j, n - 1)];
  }
  return p;
}

// The questions of the header at one period (fresh: the first of an alarm).
void askAlarmQuestions(const Period& p, bool fresh, const Options& o, Tally& t) {
  if (o.every_period) {
    ++t.alarm_periods;
    const Viability v(p.arm, p.truth, p.solved, o);
    t.alarm_periods_viable += v.start(p.previous, p.solved) >= 0;
  }
  if (!fresh) return;
  ++t.alarms;
  t.own_lasts_extrapolated += periodsAhead(p.arm, p.extrapolated, p.own, p.own_previous).periods >= o.horizon;
  t.own_lasts_true += periodsAhead(p.arm, p.truth, p.own, p.own_previous).periods >= o.horizon;
  const Viability from_result(p.arm, p.truth, p.solved, o);
  t.result_viable += from_result.continues(p.solved);
  t.any_viable += from_result.start(p.previous, p.solved) >= 0;
  t.own_viable += Viability(p.arm, p.truth, p.own, o).continues(p.own);
}

// --plan: where the result's continuation on the true targets falls short,
// the plan from the viable solution nearest it (its first state is this
// period's command); empty if there is none.
std::vector<ArmSolution<double>> planThrough(const Period& p, const Options& o) {
  std::vector<ArmSolution<double>> plan;
  if (periodsAhead(p.arm, p.truth, p.solved, p.previous).periods >= o.horizon) return plan;
  const Viability v(p.arm, p.truth, p.solved, o);
  int state = v.start(p.previous, p.solved);
  if (state < 0) return plan;
  plan.push_back(v.state(0, state));
  for (int j = 0; j < v.horizon(); ++j) {
    state = v.successor(j, v.state(j, state).q.data());
    plan.push_back(v.state(j + 1, state));
  }
  return plan;
}

// False if a target of the path was not solved (the paths are made of
// valid configurations, so that is the solver's failure).
bool trackPath(const Model& m, Solver& solver, const JointPath& path, const Options& o, Tally& t) {
  const Arm& arm = m.arms[0];
  const int n = path.numSamples();
  std::vector<Pose<double>> targets(n);
  for (int k = 0; k < n; ++k) targets[k] = tcpPoses(m, path.sample(k))[0];
  JointVector<double> last = path.sample(0), step{}, q_init{};
  bool alarmed = false, was_flagged = false;
  int warned_until = -1;
  std::vector<ArmSolution<double>> plan;
  std::size_t plan_next = 0;
  const auto command = [&](JointVector<double> q, const ArmSolution<double>* s) {
    if (s)
      for (int i = 0; i < kArmJoints; ++i) q[arm.joint[i]] = s->q[i];
    for (int j = 0; j < m.num_joints; ++j) step[j] = q[j] - last[j];
    last = q;
  };
  for (int k = 1; k < n; ++k) {
    ++t.periods;
    t.warned_periods += k <= warned_until;
    if (plan_next < plan.size()) {
      ++t.planned;
      was_flagged = false;
      command(last, &plan[plan_next++]);
      continue;
    }
    const Pose<double>* now[1] = {&targets[k]};
    const Pose<double>* before[1] = {&targets[k - 1]};
    continueMotion(m, last.data(), step.data(), now, q_init.data());
    const SolveResult& r = solver.solve(now, q_init.data(), last.data(), before);
    if (!isValid(r.status)) {
      std::fprintf(stderr, "error: path sample %d not solved: %s\n", k, toString(r.status));
      return false;
    }
    ++t.solves;
    const bool flagged = r.status == SolveStatus::kReconfiguration;
    if (flagged) {
      ++t.flagged;
      if (!was_flagged) {
        ++t.episodes;
        t.warned_episodes += k <= warned_until;
      }
    }
    was_flagged = flagged;
    const JointVector<double> q = r.q;  // the solver's own result, overwritten by its next solve
    if (flagged) {  // a reconfiguration already: nothing left to foresee
      alarmed = false;
      command(q, nullptr);
      continue;
    }
    const Period p = periodAt(m, solver.settings().continuity, path, targets, k, q, last, o.horizon);
    if (o.plan) {
      plan = planThrough(p, o);
      plan_next = 1;
      if (!plan.empty()) {
        ++t.plans;
        warned_until = k + o.horizon;
      }
      command(q, plan.empty() ? nullptr : &plan[0]);
      continue;
    }
    const Prediction ahead = periodsAhead(p.arm, p.extrapolated, p.solved, p.previous);
    t.left_reach += ahead.left_reach;
    const bool alarm = ahead.periods < o.horizon;
    if (alarm) {
      warned_until = k + o.horizon;
      askAlarmQuestions(p, !alarmed, o, t);
    }
    alarmed = alarm;
    command(q, nullptr);
  }
  return true;
}

void report(const Model& m, const Options& o, const Tally& t) {
  std::printf("%s, %d %s paths of %.0f s (seeds %llu..%llu), horizon %d periods, grid +-%.3g rad at %.3g rad\n",
              m.name.c_str(), o.paths, toString(o.kind), o.duration, static_cast<unsigned long long>(o.seed),
              static_cast<unsigned long long>(o.seed + o.paths - 1), o.horizon, o.window, o.spacing);
  std::printf("solves %d, flagged %d in %d episodes", t.solves, t.flagged, t.episodes);
  if (o.plan) {
    std::printf("; plans followed %d (%d periods commanded by a plan)\n", t.plans, t.planned);
    return;
  }
  std::printf(" (%d within a horizon after an alarm; %.1f %% of all periods are)\n", t.warned_episodes,
              100.0 * t.warned_periods / std::max(1, t.periods));
  std::printf("predictions that left the arm's reach (counted as lasting) %d\n", t.left_reach);
  std::printf("fresh alarms %d: the path's own configuration continued lasts the horizon on the extrapolated "
              "targets %d, on the true ones %d\n",
              t.alarms, t.own_lasts_extrapolated, t.own_lasts_true);
  std::printf("with the true targets, viable: the solver's result %d, some solution within the bound of its last "
              "%d, the path's own configuration %d\n",
              t.result_viable, t.any_viable, t.own_viable);
  if (o.every_period)
    std::printf("every period in alarm %d: some solution within the bound of the solver's last viable %d\n",
                t.alarm_periods, t.alarm_periods_viable);
}

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
  LoadError err;
  const std::unique_ptr<Model> model = loadModel(o.model, &err);
  if (!model) {
    std::fprintf(stderr, "error: %s\n", err.what().c_str());
    return 2;
  }
  const Model& m = *model;
  const SolverSettings settings;
  Solver solver(m, settings);
  if (!solver.valid() || !solver.singleArm()) {
    std::fprintf(stderr, "error: %s: the look-ahead analysis is for one arm on a fixed base\n", o.model.c_str());
    return 2;
  }
  Tally t;
  for (int p = 0; p < o.paths; ++p) {
    PathOptions po;
    po.kind = o.kind;
    po.duration_s = o.duration;
    po.seed = o.seed + p;
    if (!trackPath(m, solver, JointPath(m, po), o, t)) return 1;
  }
  report(m, o, t);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_dead_end_viability", argc, argv, run); }
