#include "batch_plan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <vector>

#include "hrik/model/kinematics.h"
#include "hrik/plan/arm_path_planner.h"
#include "hrik/plan/whole_body_path_planner.h"
#include "hrik/workloads/configurations.h"
#include "hrik/workloads/tracking_paths.h"
#include "target_line.h"

namespace hrik::batch {

namespace {

void writePose(FILE* out, const Pose<double>& p) {
  const Eigen::Quaterniond q(p.R);
  std::fprintf(out, " %.17g %.17g %.17g %.17g %.17g %.17g %.17g", p.p.x(), p.p.y(), p.p.z(), q.w(), q.x(), q.y(),
               q.z());
}

// About 90 KB of planner storage per target: 20,000 targets (200 s at
// 100 Hz) take about 1.8 GB.
constexpr int kMaxPlannedTargets = 20000;

struct PathLine {
  long line = 0;
  std::string error;  // non-empty: malformed, not part of the path
  std::array<Pose<double>, kMaxArms> target;
};

// Whether arm a moves in this plan (every arm, or the one planned).
bool moves(int planned, int a) { return planned < 0 || planned == a; }

// What is wrong with a parsed line for this plan ("" if nothing).
std::string pathLineError(const Model& m, int planned, const TargetLine& t, bool first) {
  for (int a = 0; a < m.num_arms; ++a) {
    const std::string name(m.arms[a].name.view());
    if (moves(planned, a) && !t.active[a])
      return planned < 0 ? "no pose for arm '" + name + "': the whole robot is planned, every arm moves"
                         : "no pose for the planned arm '" + name + "'";
    if (!moves(planned, a) && t.active[a]) return "a pose for arm '" + name + "': only the planned arm moves ('-' for the others)";
  }
  if (t.has_init && !first) return "'init' after the first target: the path starts once";
  return "";
}

}  // namespace

int planPath(const Model& m, const SolverSettings& settings, int planned, std::istream& in, const std::string& in_name,
             const std::function<FILE*()>& open_output) {
  const Continuity& c = settings.continuity;
  std::vector<PathLine> lines;
  JointVector<double> start = workloads::midConfiguration(m);
  bool first = true, has_start = false;
  std::string text;
  for (long number = 1; std::getline(in, text); ++number) {
    if (isBlankOrComment(text)) continue;
    PathLine l;
    l.line = number;
    TargetLine t;
    if (!parseTargetLine(m, text, &t, &l.error)) {
      if (l.error.empty()) l.error = "malformed";
    } else {
      l.error = pathLineError(m, planned, t, first);
    }
    if (l.error.empty()) {
      l.target = t.target;
      if (first && t.has_init) start = t.q_init, has_start = true;
      first = false;
    }
    lines.push_back(l);
  }
  const int na = m.num_arms;
  std::vector<Pose<double>> targets;  // per target: the planned arm's pose, or every arm's
  for (const PathLine& l : lines)
    if (l.error.empty())
      for (int a = 0; a < na; ++a)
        if (moves(planned, a)) targets.push_back(l.target[a]);
  const int n = static_cast<int>(targets.size()) / (planned < 0 ? na : 1);
  if (n > kMaxPlannedTargets) {
    std::cerr << "hrik_batch: " << in_name << ": " << n << " targets: at most " << kMaxPlannedTargets
              << " are planned at once (the planner's storage grows with the path)\n";
    return 2;
  }
  applyPassiveCouplings(m, start.data());  // as a solve's initial configuration
  // The planned configurations, one row of every joint per target.
  std::vector<double> rows(static_cast<std::size_t>(n) * m.num_joints);
  int flagged = 0, held = 0;
  if (planned < 0) {
    WholeBodyPathPlanner planner(m, settings, n);
    const WholeBodyPathPlanResult r = planner.plan(start.data(), has_start, targets.data(), n, rows.data());
    flagged = r.flagged;
    held = r.held;
  } else {
    std::vector<ArmJoints> plan(n);
    ArmPathPlanner planner(n);
    const ArmPathPlanResult r = planner.plan(m, planned, c, start.data(), has_start, targets.data(), n, plan.data());
    flagged = r.flagged;
    held = r.unreachable;
    for (int t = 0; t < n; ++t) {
      double* row = &rows[static_cast<std::size_t>(t) * m.num_joints];
      std::copy(start.begin(), start.begin() + m.num_joints, row);
      for (int k = 0; k < kArmJoints; ++k) row[m.arms[planned].joint[k]] = plan[t][k];
    }
  }

  FILE* out = open_output();
  if (planned < 0)
    std::fprintf(out, "# hrik_batch: model %s planned along %d targets: %d steps beyond the step bound, %d arm targets held\n",
                 m.name.c_str(), n, flagged, held);
  else
    std::fprintf(out, "# hrik_batch: model %s, arm %s planned along %d targets: %d steps beyond the step bound, %d held\n",
                 m.name.c_str(), m.arms[planned].name.c_str(), n, flagged, held);
  std::fprintf(out, "# line status iterations restarts time_us position_error rotation_error");
  for (int j = 0; j < m.num_joints; ++j) std::fprintf(out, " %s", m.joints[j].name.c_str());
  std::fprintf(out, " reach c1_elbow c2_limits c3_c4_motion c5_singular\n");
  bool all = true;
  int t = 0;
  JointVector<double> before = start;
  for (const PathLine& l : lines) {
    if (!l.error.empty()) {
      std::cerr << "hrik_batch: " << in_name << " line " << l.line << ": " << l.error << "\n";
      std::fprintf(out, "%ld malformed 0 0 nan nan nan", l.line);
      for (int j = 0; j < m.num_joints + 5; ++j) std::fprintf(out, " nan");
      std::fprintf(out, "\n");
      all = false;
      continue;
    }
    JointVector<double> q{};
    std::copy(&rows[static_cast<std::size_t>(t) * m.num_joints], &rows[static_cast<std::size_t>(t) * m.num_joints] + m.num_joints, q.begin());
    // The worst planned arm's errors.
    const auto tcps = workloads::tcpPoses(m, q);
    double position_error = 0.0, rotation_error = 0.0;
    for (int a = 0; a < na; ++a) {
      if (!moves(planned, a)) continue;
      position_error = std::max(position_error, (tcps[a].p - l.target[a].p).norm());
      rotation_error = std::max(rotation_error, Eigen::AngleAxisd(Mat3<double>(tcps[a].R.transpose() * l.target[a].R)).angle());
    }
    // A held target is not reached; a step beyond the bound is a reconfiguration.
    const bool reached = position_error < 1e-6 && rotation_error < 1e-6;
    // Without a start the first configuration is where the plan begins: no step.
    const bool step_within = (t == 0 && !has_start) || withinStepBound(largestStep(m, q.data(), before.data(), c));
    const char* status = !reached      ? toString(SolveStatus::kNoValidSolution)
                         : step_within ? toString(SolveStatus::kSolved)
                                       : toString(SolveStatus::kReconfiguration);
    all = all && std::string(status) == toString(SolveStatus::kSolved);
    std::fprintf(out, "%ld %s 0 0 nan %.17g %.17g", l.line, status, position_error, rotation_error);
    for (int j = 0; j < m.num_joints; ++j) std::fprintf(out, " %.17g", q[j]);
    std::fprintf(out, " nan nan nan nan nan\n");
    before = q;
    ++t;
  }
  return all ? 0 : 1;
}

void makePath(const Model& m, int planned, const Continuity& c, double seconds, std::uint64_t seed, FILE* out) {
  workloads::PathOptions o;
  o.kind = workloads::PathKind::kTame;
  o.duration_s = seconds;
  o.rate_hz = 1.0 / c.period;
  o.seed = seed;
  const workloads::JointPath path(m, o);
  const JointVector<double> start = path.sample(0);
  if (planned < 0)
    std::fprintf(out, "# hrik_batch --make-path %g --seed %llu for model %s, every joint (a tame path, %g Hz)\n", seconds,
                 static_cast<unsigned long long>(seed), m.name.c_str(), o.rate_hz);
  else
    std::fprintf(out, "# hrik_batch --make-path %g --seed %llu for model %s, arm %s (a tame path, %g Hz)\n", seconds,
                 static_cast<unsigned long long>(seed), m.name.c_str(), m.arms[planned].name.c_str(), o.rate_hz);
  for (int k = 0; k < path.numSamples(); ++k) {
    JointVector<double> q = path.sample(k);
    if (planned >= 0) {  // the other joints held where the path starts
      q = start;
      const JointVector<double> s = path.sample(k);
      for (int i = 0; i < kArmJoints; ++i) q[m.arms[planned].joint[i]] = s[m.arms[planned].joint[i]];
    }
    const auto tcps = workloads::tcpPoses(m, q);
    for (int a = 0; a < m.num_arms; ++a) {
      if (moves(planned, a))
        writePose(out, tcps[a]);
      else
        std::fprintf(out, " -");
    }
    if (k == 0) {
      std::fprintf(out, " init");
      for (int j = 0; j < m.num_joints; ++j) std::fprintf(out, " %.17g", start[j]);
    }
    std::fprintf(out, "\n");
  }
}

}  // namespace hrik::batch
