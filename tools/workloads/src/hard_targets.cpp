#include "hrik/workloads/hard_targets.h"

#include <algorithm>

#include "hrik/model/reach_bound.h"

namespace hrik::workloads {

const char* toString(HardKind k) {
  switch (k) {
    case HardKind::kStretchedElbows: return "stretched-elbows";
    case HardKind::kTorsoNearLimit: return "torso-near-limit";
    case HardKind::kVariableLimit: return "variable-limit";
    case HardKind::kSingularWrists: return "singular-wrists";
    case HardKind::kSingularShoulders: return "singular-shoulders";
    case HardKind::kUniform: return "uniform";
    case HardKind::kOutOfReach: return "out-of-reach";
  }
  return "?";
}

bool hardKindFromName(std::string_view name, HardKind* out) {
  for (HardKind k : kHardKinds) {
    if (name == toString(k)) {
      *out = k;
      return true;
    }
  }
  return false;
}

namespace {

double uniform(Random& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

// Within `fraction` of the range [lo, hi] of one limit, the side drawn.
double nearLimit(Random& rng, double lo, double hi, double fraction) {
  const double span = std::min(hi, kPi) - std::max(lo, -kPi), width = fraction * span;
  return uniform(rng, 0.0, 1.0) < 0.5 ? std::max(lo, -kPi) + uniform(rng, 0.0, width)
                                      : std::min(hi, kPi) - uniform(rng, 0.0, width);
}

bool inArm(const Model& m, int j) {
  for (int a = 0; a < m.num_arms; ++a)
    for (int k = 0; k < kArmJoints; ++k)
      if (m.arms[a].joint[k] == j) return true;
  return false;
}

// The kind's pins on a uniform configuration; passive joints recoupled after.
void pin(const Model& m, HardKind k, Random& rng, JointVector<double>& q) {
  for (int a = 0; a < m.num_arms; ++a) {
    const std::array<int, kArmJoints>& jn = m.arms[a].joint;
    switch (k) {
      case HardKind::kStretchedElbows: q[jn[3]] = uniform(rng, -0.08, 0.08); break;
      case HardKind::kSingularWrists: q[jn[5]] = uniform(rng, -0.03, 0.03); break;
      case HardKind::kSingularShoulders:
        q[jn[1]] = uniform(rng, -0.03, 0.03);
        for (int i : {0, 2, 4, 6}) q[jn[i]] = nearLimit(rng, m.joints[jn[i]].lower, m.joints[jn[i]].upper, 0.05);
        break;
      default: break;
    }
  }
  if (k == HardKind::kTorsoNearLimit) {
    int torso = 0, chosen = -1;
    for (int j = 0; j < m.num_joints && torso < 3; ++j)
      if (!m.joints[j].passive && !inArm(m, j)) chosen = j, ++torso;
    if (chosen >= 0) q[chosen] = nearLimit(rng, m.joints[chosen].lower, m.joints[chosen].upper, 0.05);
  }
  if (k == HardKind::kVariableLimit) {
    for (int v = 0; v < m.num_variable_limits; ++v) {
      const int j = m.variable_limits[v].joint;
      const JointRange lim = jointLimits(m, j, q.data());
      q[j] = uniform(rng, 0.0, 1.0) < 0.5 ? lim.lower + uniform(rng, 0.0, 0.01) : lim.upper - uniform(rng, 0.0, 0.01);
    }
  }
  applyPassiveCouplings(m, q.data());
}

}  // namespace

HardTarget hardTarget(const Model& m, HardKind k, Random& rng) {
  HardTarget out;
  for (;;) {
    out.q = randomConfiguration(m, rng);
    pin(m, k, rng, out.q);
    if (limitViolation(m, out.q.data()) <= 0.0) break;
  }
  out.targets = tcpTargets(m, out.q);
  if (k == HardKind::kOutOfReach && m.num_arms > 0) {
    const int a = std::uniform_int_distribution<int>(0, m.num_arms - 1)(rng);
    const ArmReachBound bound = armReachBound(m, a);
    Pose<double>& t = out.targets.pose[a];
    const Eigen::Vector3d w = wristCentreOf(m.arms[a], t);
    Eigen::Vector3d dir = w - bound.centre;
    dir = dir.norm() > 1e-9 ? Eigen::Vector3d(dir.normalized()) : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d moved = bound.centre + (bound.wristRadius() + uniform(rng, 0.01, 0.5)) * dir;
    t.p += moved - w;
    out.reachable = false;
  }
  return out;
}

}  // namespace hrik::workloads
