#include "hrik/srs/analysis.h"

#include <algorithm>
#include <cmath>

namespace hrik {

namespace {

Eigen::Matrix3d jointRotation(const SrsGeometry& g, int i, double angle) {
  const SinCos v = fastSinCos(angle);
  return rotationAbout<double>(g.axis[i], v.cos, v.sin);
}

// v turned by joint i's angle about its axis.
Eigen::Vector3d rotateBy(const SrsGeometry& g, int i, double angle, const Eigen::Vector3d& v) {
  const SinCos a = fastSinCos(angle);
  return rotateVector<double>(g.axis[i], a.cos, a.sin, v);
}

int signOf(double x) { return x >= 0.0 ? 1 : -1; }

// A discriminant that is mathematically >= 0 where the target is reachable:
// rounding below zero (relative to its scale) is clamped, not an empty set.
double nonNegative(double D, double scale) { return D < 0.0 && D > -1e-12 * scale ? 0.0 : D; }

// Arcs of the circle where s(x) = k0 + kc cos x + ks sin x lies in [lo, hi].
FeasibleSet sinusoidBand(double k0, double kc, double ks, double lo, double hi) {
  FeasibleSet f;
  const double rho = std::hypot(kc, ks);
  if (rho < 1e-12) {
    if (k0 >= lo && k0 <= hi) f.count = 1, f.interval[0] = {0.0, kPi};
    return f;
  }
  const double a = (lo - k0) / rho, b = (hi - k0) / rho;
  if (a > 1.0 || b < -1.0 || a > b) return f;
  const double phase = std::atan2(ks, kc);
  const double t_outer = std::acos(std::max(-1.0, a));  // |x - phase| <= t_outer
  const double t_inner = std::acos(std::min(1.0, b));   // |x - phase| >= t_inner
  if (t_inner <= 0.0 && t_outer >= kPi) {
    f.count = 1, f.interval[0] = {0.0, kPi};
  } else if (t_inner <= 0.0) {
    f.count = 1, f.interval[0] = {wrapAngle(phase), t_outer};
  } else if (t_outer >= kPi) {
    f.count = 1, f.interval[0] = {wrapAngle(phase + kPi), kPi - t_inner};
  } else {
    const double mid = 0.5 * (t_outer + t_inner), half = 0.5 * (t_outer - t_inner);
    f.count = 2;
    f.interval[0] = {wrapAngle(phase + mid), half};
    f.interval[1] = {wrapAngle(phase - mid), half};
  }
  return f;
}

}  // namespace

bool FeasibleSet::contains(double angle) const { return margin(angle) >= 0.0; }

double FeasibleSet::margin(double angle) const {
  if (full()) return kPi;  // no boundary anywhere
  double best = -kPi;
  for (int i = 0; i < count; ++i)
    best = std::max(best, interval[i].half_width - std::abs(wrapAngle(angle - interval[i].centre)));
  return best;
}

ArmPosture armPosture(const SrsGeometry& g, const double* q) {
  ArmPosture p;
  p.shoulder_rotation = jointRotation(g, 0, q[0]) * jointRotation(g, 1, q[1]) * jointRotation(g, 2, q[2]);
  p.v = g.e + jointRotation(g, 3, q[3]) * g.u;
  p.d = p.shoulder_rotation * p.v;
  return p;
}

namespace {

// The arm angle of the elbow direction es (from the shoulder) about the
// shoulder-wrist vector d, as solveShoulder(kArmAngle) measures it.
double armAngleAbout(const SrsGeometry& g, const Eigen::Vector3d& d, const Eigen::Vector3d& es) {
  const ArmAngleFrame<double> f = armAngleFrame(g, d);
  return fastAtan2(f.z.dot(es), f.y.dot(es));
}

}  // namespace

double armAngleOf(const SrsGeometry& g, const double* q) {
  // Elbow and wrist centre relative to the shoulder, turned by R1 R2 R3 one
  // axis at a time (the whole-body solver asks at every solve).
  Eigen::Vector3d es = g.e, d = g.e + rotateBy(g, 3, q[3], g.u);
  for (int k = 2; k >= 0; --k) {
    const SinCos v = fastSinCos(q[k]);
    es = rotateVector<double>(g.axis[k], v.cos, v.sin, es);
    d = rotateVector<double>(g.axis[k], v.cos, v.sin, d);
  }
  return armAngleAbout(g, d, es);
}

double armAngleNearestElbow(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                            const double* q) {
  Eigen::Vector3d es = g.e;  // q's elbow relative to the shoulder
  for (int k = 2; k >= 0; --k) {
    const SinCos v = fastSinCos(q[k]);
    es = rotateVector<double>(g.axis[k], v.cos, v.sin, es);
  }
  return armAngleAbout(g, prepareArmTarget(g, base, target).d, es);
}

namespace {
// The sine of the elbow's bend below which its angle about the
// shoulder-wrist line is too ill-conditioned to seed the arm angle with.
constexpr double kStretchedZone = 0.25;
}  // namespace

double armAngleNearestShoulder(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                               const double* q) {
  const Eigen::Vector3d v = g.e + rotateBy(g, 3, q[3], g.u);  // wrist minus shoulder at q1 = q2 = q3 = 0
  const Eigen::Vector3d vh = v.normalized();
  const Eigen::Vector3d ep = g.e - vh * vh.dot(g.e);
  const double epn = ep.norm();
  // Away from the stretched elbow the two agree to first order; the elbow
  // is the one the arm's other callers measure.
  if (epn > kStretchedZone * g.e.norm()) return armAngleNearestElbow(g, base, target, q);
  Eigen::Vector3d bend = bendDirection(g, vh, ep, epn, q[3]);
  for (int k = 2; k >= 0; --k) {
    const SinCos c = fastSinCos(q[k]);
    bend = rotateVector<double>(g.axis[k], c.cos, c.sin, bend);
  }
  return armAngleAbout(g, prepareArmTarget(g, base, target).d, bend);
}

double redundancyValueOf(const SrsGeometry& g, ArmAlgorithm algorithm, const double* q) {
  const int j = fixedJointIndex(algorithm);
  return j >= 0 ? q[j] : armAngleOf(g, q);
}

ArmBranch branchOf(const SrsGeometry& g, ArmAlgorithm algorithm, const double* q) {
  const Eigen::Vector3d* w = g.axis;
  // Each two-axis subproblem picks c = alpha wa + beta wb + gamma (wa x wb);
  // the branch is the sign of gamma, i.e. of c . (wa x wb). The arm angle's
  // needs joint 2 only (the whole-body solver asks at every solve).
  double gamma = 0.0;
  if (algorithm == ArmAlgorithm::kArmAngle) {
    gamma = rotateBy(g, 1, q[1], w[2]).dot(w[0].cross(w[1]));
  } else {
    const Eigen::Matrix3d R2 = jointRotation(g, 1, q[1]), R3 = jointRotation(g, 2, q[2]);
    const Eigen::Vector3d v = g.e + jointRotation(g, 3, q[3]) * g.u;
    switch (algorithm) {
      case ArmAlgorithm::kFixedJoint1: gamma = (R3 * v).dot(w[1].cross(w[2])); break;
      case ArmAlgorithm::kFixedJoint2: gamma = (R2 * R3 * v).dot(w[0].cross(R2 * w[2])); break;
      case ArmAlgorithm::kFixedJoint3: gamma = (R2 * R3 * v).dot(w[0].cross(w[1])); break;
      case ArmAlgorithm::kArmAngle: break;
    }
  }
  const double gamma_wrist = rotateBy(g, 5, q[5], w[6]).dot(w[4].cross(w[5]));
  ArmBranch b;
  b.shoulder = signOf(gamma);
  b.elbow = signOf(wrapAngle(q[3] - g.reach_phase));
  b.wrist = signOf(gamma_wrist);
  return b;
}

bool armAngleHasGaps(const SrsGeometry& g) {
  return !(std::abs(g.axis[0].dot(g.axis[1])) < 1e-12 && std::abs(g.axis[1].dot(g.axis[2])) < 1e-12);
}

FeasibleSet feasibleSet(const SrsGeometry& g, const ArmTarget<double>& t, int elbow_sign,
                        ArmAlgorithm algorithm) {
  if (t.reach_excess > 0.0) return FeasibleSet();
  const Eigen::Vector3d& w1 = g.axis[0];
  const Eigen::Vector3d& w2 = g.axis[1];
  const Eigen::Vector3d& w3 = g.axis[2];
  const Eigen::Vector3d v = solveElbow(g, t, elbow_sign).v;
  if (algorithm == ArmAlgorithm::kArmAngle) {
    FeasibleSet f;
    if (!armAngleHasGaps(g)) {
      f.count = 1, f.interval[0] = {0.0, kPi};
      return f;
    }
    // Skewed shoulder: Rot(w1) Rot(w2) w3 = R_sh(psi) w3 needs w1 . R_sh w3
    // within the reach of the circle of w3 about w2, and R_sh(psi) w3 =
    // [dh y z] Rx(psi) u with u = F_local^T w3, a sinusoid in psi.
    const ArmAngleFrame<double> fr = armAngleFrame(g, t.d);
    const Eigen::Vector3d vh = v.normalized();
    const Eigen::Vector3d nl = (g.e - vh * vh.dot(g.e)).normalized();
    const Eigen::Vector3d u(vh.dot(w3), nl.dot(w3), vh.cross(nl).dot(w3));
    const Eigen::Vector3d centre = w2 * w2.dot(w3), radial = w3 - centre;
    const double reach = std::hypot(w1.dot(radial), w1.dot(w2.cross(radial)));
    const double wy = w1.dot(fr.y), wz = w1.dot(fr.z);
    return sinusoidBand(u(0) * w1.dot(fr.dh), u(1) * wy + u(2) * wz, u(1) * wz - u(2) * wy,
                        w1.dot(centre) - reach, w1.dot(centre) + reach);
  }
  const Eigen::Vector3d& d = t.d;
  const double pp = v.squaredNorm();
  switch (algorithm) {
    case ArmAlgorithm::kFixedJoint1: {
      // A(q1) = (R1 w2) . d must lie in the band where k >= 0.
      const double B = w3.dot(v), c = w2.dot(w3);
      const double D = nonNegative((1.0 - c * c) * (pp - B * B), pp);
      if (D < 0.0) return FeasibleSet();
      const double s = std::sqrt(D);
      const double k0 = d.dot(w1) * w1.dot(w2);
      return sinusoidBand(k0, d.dot(w2) - k0, d.dot(w1.cross(w2)), B * c - s, B * c + s);
    }
    case ArmAlgorithm::kFixedJoint3: {
      // B(q3) = w2 . (R3 v) must lie in the band.
      const double A = w1.dot(d), c = w1.dot(w2);
      const double D = nonNegative((1.0 - c * c) * (pp - A * A), pp);
      if (D < 0.0) return FeasibleSet();
      const double s = std::sqrt(D);
      const double k0 = v.dot(w3) * w3.dot(w2);
      return sinusoidBand(k0, v.dot(w2) - k0, -v.dot(w3.cross(w2)), A * c - s, A * c + s);
    }
    case ArmAlgorithm::kFixedJoint2: {
      // cos phi(q2) = w1 . (R2 w3) must lie in the band.
      const double A = w1.dot(d), B = w3.dot(v);
      const double D = nonNegative((pp - A * A) * (pp - B * B), pp * pp);  // = A^2 B^2 + pp (pp - A^2 - B^2)
      if (D < 0.0) return FeasibleSet();
      const double s = std::sqrt(D);
      const double k0 = w1.dot(w2) * w2.dot(w3);
      return sinusoidBand(k0, w1.dot(w3) - k0, w1.dot(w2.cross(w3)), (A * B - s) / pp,
                          (A * B + s) / pp);
    }
    case ArmAlgorithm::kArmAngle: break;
  }
  return FeasibleSet();
}

ArmChoice chooseArmAlgorithm(const SrsGeometry& g, const double* q, const ArmAlgorithm* allowed,
                             int num_allowed) {
  const Pose<double> base;
  const Pose<double> tcp = armForwardKinematics(g, q);
  const ArmTarget<double> t = prepareArmTarget(g, base, tcp);
  ArmChoice best;
  best.score = -1e300;
  for (int i = 0; i < num_allowed; ++i) {
    ArmChoice c;
    c.algorithm = allowed[i];
    c.value = redundancyValueOf(g, c.algorithm, q);
    c.branch = branchOf(g, c.algorithm, q);
    const ArmSolution<double> s = solveArm(g, base, tcp, c.algorithm, c.value, c.branch);
    const double to_singular = std::asin(std::min(1.0, s.singularity_distance));
    const double to_boundary = feasibleSet(g, t, c.branch.elbow, c.algorithm).margin(c.value);
    c.score = std::min(to_singular, to_boundary);
    if (c.score > best.score) best = c;
  }
  return best;
}

}  // namespace hrik
