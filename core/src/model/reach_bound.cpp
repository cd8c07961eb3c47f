#include "hrik/model/reach_bound.h"

#include <algorithm>
#include <cmath>

#include "hrik/model/kinematics.h"

namespace hrik {

ReachRange elbowReachRange(const SrsGeometry& g, double q4_lower, double q4_upper) {
  ReachRange out{g.min_reach, g.max_reach};
  if (!(q4_upper - q4_lower < 2.0 * kPi)) return out;  // every elbow angle
  const double a = q4_lower - g.reach_phase, b = q4_upper - g.reach_phase;
  // cos over [a, b]: 1 where the interval holds a multiple of 2 pi, -1 where
  // it holds an odd multiple of pi, else the larger (smaller) end.
  const bool has_max = std::floor(b / (2.0 * kPi)) >= std::ceil(a / (2.0 * kPi));
  const bool has_min = std::floor((b - kPi) / (2.0 * kPi)) >= std::ceil((a - kPi) / (2.0 * kPi));
  const double cos_hi = has_max ? 1.0 : std::max(std::cos(a), std::cos(b));
  const double cos_lo = has_min ? -1.0 : std::min(std::cos(a), std::cos(b));
  auto distance = [&g](double c) { return std::sqrt(std::max(0.0, g.reach_k0 + g.reach_amp * c)); };
  out.lower = std::max(out.lower, distance(cos_lo));
  out.upper = std::min(out.upper, distance(cos_hi));
  return out;
}

namespace {

// Where the shoulder can be relative to a joint origin, over every value of
// that joint and those below it: within a cylinder about the joint axis
// (axial range, radius) while consecutive axes stay parallel (Justin's q2,
// q3 and q4), within a ball once they do not.
struct ShoulderSet {
  bool ball = false;
  double radius = 0;    // the ball's, or the cylinder's
  double zlo = 0, zhi = 0;
  double ballRadius() const { return ball ? radius : std::hypot(std::max(-zlo, zhi), radius); }
};

// The radius of the ball about the origin of chain[0] that holds the
// shoulder s for every value of the n joints of chain (root first); f at any
// configuration.
double shoulderSetRadius(const Model& m, const LinkFrames<double>& f, const int* chain, int n, const Eigen::Vector3d& s) {
  auto axisOf = [&](int l) { return Eigen::Vector3d(f[l].R * m.links[l].axis); };
  ShoulderSet set;
  {  // the deepest joint: a circle about its axis
    const Eigen::Vector3d w = axisOf(chain[n - 1]), r = s - f[chain[n - 1]].p;
    set.zlo = set.zhi = w.dot(r);
    set.radius = (r - w * w.dot(r)).norm();
  }
  for (int i = n - 2; i >= 0; --i) {
    // The set relative to joint i + 1's origin, moved to joint i's origin,
    // then turned about joint i's axis.
    const Eigen::Vector3d w = axisOf(chain[i]), w_below = axisOf(chain[i + 1]);
    const Eigen::Vector3d a = f[chain[i + 1]].p - f[chain[i]].p;
    if (!set.ball && w.cross(w_below).norm() <= 1e-12) {
      const double sign = w.dot(w_below) > 0 ? 1.0 : -1.0;
      const double za = w.dot(a), lo = sign > 0 ? set.zlo : -set.zhi, hi = sign > 0 ? set.zhi : -set.zlo;
      set.zlo = za + lo, set.zhi = za + hi;
      set.radius += (a - w * za).norm();
    } else {
      set.radius = a.norm() + set.ballRadius();
      set.ball = true;
    }
  }
  return set.ballRadius();
}

}  // namespace

ArmReachBound armReachBound(const Model& m, int a) {
  const Arm& arm = m.arms[a];
  ArmReachBound out;
  // Any configuration: the bound only uses lengths and incidences, which
  // no joint changes.
  JointVector<double> q{};
  LinkFrames<double> f;
  forwardKinematics(m, q.data(), f.data());
  // The revolute links from the root down to the arm base.
  std::array<int, kMaxLinks> chain{};
  int n = 0;
  for (int l = arm.base_link; l > 0; l = m.links[l].parent)
    if (m.links[l].kind == JointKind::kRevolute) chain[n++] = l;
  std::reverse(chain.begin(), chain.begin() + n);
  const Eigen::Vector3d shoulder = f[arm.base_link].p + f[arm.base_link].R * arm.geometry.shoulder;
  auto axisOf = [&](int l) { return Eigen::Vector3d(f[l].R * m.links[l].axis); };
  // The deepest joint origin on every axis above it; the root's origin if
  // there is no revolute joint.
  int fixed = -1;
  out.centre = n > 0 ? f[chain[0]].p : shoulder;
  for (int i = 0; i < n; ++i) {
    bool on_axes = true;
    for (int k = 0; k < i && on_axes; ++k) {
      const Eigen::Vector3d w = axisOf(chain[k]), r = f[chain[i]].p - f[chain[k]].p;
      on_axes = (r - w * w.dot(r)).norm() <= 1e-12;
    }
    if (!on_axes) break;
    fixed = i;
  }
  if (fixed >= 0) {
    out.centre = f[chain[fixed]].p;
    out.shoulder_radius = shoulderSetRadius(m, f, chain.data() + fixed, n - fixed, shoulder);
  }
  const Joint& elbow = m.joints[arm.joint[3]];
  out.reach = elbowReachRange(arm.geometry, elbow.lower, elbow.upper);
  return out;
}

Eigen::Vector3d wristCentreOf(const Arm& arm, const Pose<double>& target) {
  return target.p + target.R * arm.geometry.wrist_in_tcp;
}

}  // namespace hrik
