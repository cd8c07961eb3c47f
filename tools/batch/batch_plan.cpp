#include "batch_plan.h"

#include <cmath>
#include <iostream>
#include <vector>

#include "hrik/model/kinematics.h"
#include "hrik/plan/arm_path_planner.h"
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
  Pose<double> target;
};

}  // namespace

int planArmPath(const Model& m, int arm, const Continuity& c, std::istream& in, const std::string& in_name,
                const std::function<FILE*()>& open_output) {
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
    } else if (!t.active[arm]) {
      l.error = "no pose for the planned arm '" + std::string(m.arms[arm].name.view()) + "'";
    } else {
      for (int a = 0; a < m.num_arms; ++a)
        if (a != arm && t.active[a]) l.error = "a pose for arm '" + std::string(m.arms[a].name.view()) + "': only the planned arm moves ('-' for the others)";
      if (t.has_init && !first) l.error = "'init' after the first target: the path starts once";
    }
    if (l.error.empty()) {
      l.target = t.target[arm];
      if (first && t.has_init) start = t.q_init, has_start = true;
      first = false;
    }
    lines.push_back(l);
  }
  std::vector<Pose<double>> targets;
  for (const PathLine& l : lines)
    if (l.error.empty()) targets.push_back(l.target);
  const int n = static_cast<int>(targets.size());
  if (n > kMaxPlannedTargets) {
    std::cerr << "hrik_batch: " << in_name << ": " << n << " targets: at most " << kMaxPlannedTargets
              << " are planned at once (the planner's storage grows with the path)\n";
    return 2;
  }
  applyPassiveCouplings(m, start.data());  // as a solve's initial configuration
  std::vector<ArmJoints> plan(n);
  ArmPathPlanner planner(n);
  const ArmPathPlanResult r = planner.plan(m, arm, c, start.data(), has_start, targets.data(), n, plan.data());

  FILE* out = open_output();
  std::fprintf(out, "# hrik_batch: model %s, arm %s planned along %d targets: %d steps beyond the step bound, %d held\n",
               m.name.c_str(), m.arms[arm].name.c_str(), n, r.flagged, r.unreachable);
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
    JointVector<double> q = start;
    for (int k = 0; k < kArmJoints; ++k) q[m.arms[arm].joint[k]] = plan[t][k];
    const Pose<double> tcp = workloads::tcpPoses(m, q)[arm];
    const double position_error = (tcp.p - targets[t].p).norm();
    const double rotation_error = Eigen::AngleAxisd(Mat3<double>(tcp.R.transpose() * targets[t].R)).angle();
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

void makeArmPath(const Model& m, int arm, const Continuity& c, double seconds, std::uint64_t seed, FILE* out) {
  workloads::PathOptions o;
  o.kind = workloads::PathKind::kTame;
  o.duration_s = seconds;
  o.rate_hz = 1.0 / c.period;
  o.seed = seed;
  const workloads::JointPath path(m, o);
  const JointVector<double> start = path.sample(0);
  std::fprintf(out, "# hrik_batch --make-path %g --seed %llu for model %s, arm %s (a tame path, %g Hz)\n", seconds,
               static_cast<unsigned long long>(seed), m.name.c_str(), m.arms[arm].name.c_str(), o.rate_hz);
  for (int k = 0; k < path.numSamples(); ++k) {
    JointVector<double> q = start;  // the other joints held where the path starts
    const JointVector<double> s = path.sample(k);
    for (int i = 0; i < kArmJoints; ++i) q[m.arms[arm].joint[i]] = s[m.arms[arm].joint[i]];
    const Pose<double> tcp = workloads::tcpPoses(m, q)[arm];
    for (int a = 0; a < m.num_arms; ++a) {
      if (a == arm)
        writePose(out, tcp);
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
