#include "hrik/workloads/tracking_paths.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "options.h"

namespace hrik::workloads {

namespace {

// Signals are scaled so each joint's fastest motion is a random fraction of
// max_speed in this range: some joints move briskly, none too fast.
constexpr double kMinSpeedFraction = 0.6;
// Full-range signals: the wave times this gain, clipped to [-1, 1] and
// shaped by sin(pi/2 x), so a joint rests near a limit while the wave is
// beyond 1 / kDwellGain (about a third of the time) and arrives there with
// zero velocity.
constexpr double kDwellGain = 2.0;
// Singular kind: joints 2, 4 and 6 of each arm swing around 0 by this much at most.
constexpr double kMinSwing = 0.05, kMaxSwing = 0.3;

bool isArmJoint(const Model& m, int j, int k) {
  for (int a = 0; a < m.num_arms; ++a)
    if (m.arms[a].joint[k] == j) return true;
  return false;
}

// The static range of a joint, continuous ones as [-pi, pi].
JointRange staticRange(const Joint& joint) {
  return {std::isfinite(joint.lower) ? joint.lower : -kPi, std::isfinite(joint.upper) ? joint.upper : kPi};
}

}  // namespace

const char* toString(PathKind k) {
  switch (k) {
    case PathKind::kTame: return "tame";
    case PathKind::kFullRange: return "full-range";
    case PathKind::kSingular: return "singular";
  }
  return "?";
}

bool pathKindFromName(std::string_view name, PathKind* out) {
  for (PathKind k : kPathKinds) {
    if (name == toString(k)) {
      *out = k;
      return true;
    }
  }
  return false;
}

bool pathKindsFromList(std::string_view list, std::vector<PathKind>* out, std::string* error) {
  out->clear();
  for (const std::string& name : tools::splitList(std::string(list))) {
    PathKind kind;
    if (!pathKindFromName(name, &kind)) {
      *error = "'" + name + "' is not tame, full-range or singular";
      return false;
    }
    out->push_back(kind);
  }
  return true;
}

double JointPath::Wave::value(double tau) const {
  double s = 0;
  for (int i = 0; i < kTerms; ++i) s += amplitude[i] * std::sin(frequency[i] * tau + phase[i]);
  return centre + span * s;
}

JointPath::JointPath(const Model& model, const PathOptions& options) : model_(model), options_(options) {
  std::mt19937_64 rng(options_.seed);
  auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const Model& m = model_;
  const bool full = options_.kind != PathKind::kTame;
  for (int j = 0; j < m.num_joints; ++j) {
    Wave& w = wave_[j];
    double sum = 0;
    for (int i = 0; i < Wave::kTerms; ++i) {
      w.amplitude[i] = uniform(0.3, 1.0);
      w.frequency[i] = uniform(0.4, 1.6);
      w.phase[i] = uniform(-kPi, kPi);
      sum += w.amplitude[i];
    }
    w.span = 1.0 / sum;
    near_zero_[j] = options_.kind == PathKind::kSingular &&
                    (isArmJoint(m, j, 1) || isArmJoint(m, j, 3) || isArmJoint(m, j, 5));
    swing_[j] = uniform(kMinSwing, kMaxSwing);
  }
  // Each joint's own rate: its fastest motion at a random fraction of
  // max_speed, measured on its widest range (a variable range is narrower).
  const double dt = 1e-3;
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive) continue;
    const JointRange r = staticRange(m.joints[j]);
    const double half = near_zero_[j] ? swing_[j] : full ? 0.5 * (r.upper - r.lower) : 0.25 * (r.upper - r.lower);
    gain_[j] = 1.0;
    double fastest = 0;
    for (double tau = 0; tau < options_.duration_s; tau += dt)
      fastest = std::max(fastest, std::abs(normalised(j, tau + dt) - normalised(j, tau)) / dt);
    gain_[j] = fastest > 0 ? uniform(kMinSpeedFraction, 1.0) * options_.max_speed / (half * fastest) : 1.0;
  }
  // Variable limits and couplings make some joints faster than their own
  // signal: slow the whole path down until none is too fast.
  for (int pass = 0; pass < 20; ++pass) {
    double fastest = 0;
    JointVector<double> before = at(0.0);
    for (double t = dt; t <= options_.duration_s; t += dt) {
      const JointVector<double> q = at(t);
      for (int j = 0; j < m.num_joints; ++j)
        if (!m.joints[j].passive) fastest = std::max(fastest, std::abs(q[j] - before[j]) / dt);
      before = q;
    }
    if (fastest <= options_.max_speed) break;
    time_scale_ *= 0.98 * options_.max_speed / fastest;
  }
}

double JointPath::normalised(int j, double tau) const {
  const double u = wave_[j].value(gain_[j] * tau);
  if (options_.kind == PathKind::kTame || near_zero_[j]) return u;
  return std::sin(0.5 * kPi * std::clamp(kDwellGain * u, -1.0, 1.0));
}

JointVector<double> JointPath::at(double t) const {
  const Model& m = model_;
  const double tau = time_scale_ * t;
  JointVector<double> q{};
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive) continue;
    // The range at this point of the path: variable limits at the joints
    // set so far (a table's source joint comes first), and for the last
    // source of a linear coupling, the range that keeps the passive joint
    // within its limits.
    JointRange r = jointLimits(m, j, q.data());
    r.lower = std::max(r.lower, -kPi), r.upper = std::min(r.upper, kPi);
    for (int p = 0; p < m.num_passive; ++p) {
      const PassiveCoupling& c = m.passive[p];
      if (c.function != nullptr || c.num_terms == 0) continue;
      int last = 0;
      for (int i = 1; i < c.num_terms; ++i)
        if (c.source[i] > c.source[last]) last = i;
      if (c.source[last] != j || c.coeff[last] == 0.0) continue;
      double rest = c.offset;
      for (int i = 0; i < c.num_terms; ++i)
        if (i != last) rest += c.coeff[i] * q[c.source[i]];
      const JointRange pr = staticRange(m.joints[c.joint]);
      const double a = (pr.lower - rest) / c.coeff[last], b = (pr.upper - rest) / c.coeff[last];
      r.lower = std::max(r.lower, std::min(a, b)), r.upper = std::min(r.upper, std::max(a, b));
    }
    const double s = normalised(j, tau);
    const double mid = 0.5 * (r.lower + r.upper), half = 0.5 * (r.upper - r.lower);
    if (near_zero_[j]) {
      q[j] = std::clamp(swing_[j] * s, r.lower + options_.limit_gap, r.upper - options_.limit_gap);
    } else if (options_.kind == PathKind::kTame) {
      q[j] = mid + 0.5 * half * s;
    } else {
      q[j] = mid + std::max(0.0, half - options_.limit_gap) * s;
    }
  }
  applyPassiveCouplings(m, q.data());
  return q;
}

std::array<Pose<double>, kMaxArms> tcpPoses(const Model& model, const JointVector<double>& q) {
  LinkFrames<double> f;
  forwardKinematics(model, q.data(), f.data());
  std::array<Pose<double>, kMaxArms> out{};
  for (int a = 0; a < model.num_arms; ++a) out[a] = f[model.arms[a].tcp_link];
  return out;
}

std::vector<Pose<double>> pathTargets(const Model& model, const JointPath& path) {
  const int na = model.num_arms;
  std::vector<Pose<double>> out(static_cast<std::size_t>(path.numSamples()) * na);
  for (int t = 0; t < path.numSamples(); ++t) {
    const auto at = tcpPoses(model, path.sample(t));
    std::copy(at.begin(), at.begin() + na, out.begin() + static_cast<std::ptrdiff_t>(t) * na);
  }
  return out;
}

}  // namespace hrik::workloads
