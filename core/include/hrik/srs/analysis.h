#pragma once
// Analysis of an S-R-S arm configuration, all in the arm base frame: its TCP
// by product of exponentials, its arm angle, which closed-form branch it lies
// on, and the feasible set of a fixed joint for a given wrist target.
#include <cstdint>

#include "hrik/srs/closed_form.h"

namespace hrik {

// TCP frame of the arm for joints q, in the arm base frame, by the product of
// exponentials over the zero-configuration axes (an independent path from
// the tree forward kinematics).
template <class T>
Pose<T> armForwardKinematics(const SrsGeometry& g, const T* q) {
  using std::cos;
  using std::sin;
  Pose<T> pose;
  for (int i = 0; i < kArmJoints; ++i) {
    const Eigen::Vector3d& c = i < 3 ? g.shoulder : (i == 3 ? g.elbow : g.wrist);
    Pose<T> step;
    step.R = rotationAbout<T>(g.axis[i], T(cos(q[i])), T(sin(q[i])));
    step.p = (Mat3<T>::Identity() - step.R) * c.cast<T>();
    pose = pose * step;
  }
  return pose * g.tcp0.cast<T>();
}

// Shoulder rotation R1 R2 R3 and elbow vector v of a configuration.
struct ArmPosture {
  Eigen::Matrix3d shoulder_rotation;
  Eigen::Vector3d v;  // e + R4 u
  Eigen::Vector3d d;  // wrist centre minus shoulder, arm base frame
};
ArmPosture armPosture(const SrsGeometry& g, const double* q);

// The singularity distance solveArm(kArmAngle) reports for the solution q
// on branch b, rebuilt from q alone: the minimum of the same measures
// (elbow angle, shoulder subproblem, arm-angle reference, stretched elbow,
// wrist subproblem). From the cosines and sines of joints 1-6, so that a
// caller differencing it can move them by the angle-addition formulas, and
// one measure at a time, so that it can difference only the smallest.
enum class ArmSingularity : std::uint8_t { kElbow, kShoulder, kReference, kStretched, kWrist };
constexpr int kNumArmSingularities = 5;

template <class T>
T armAngleSingularityMeasure(const SrsGeometry& g, const T* c, const T* s, ArmBranch b, ArmSingularity which) {
  // The elbow vector e + R4 u, for the measures that need it.
  auto elbowVector = [&] { return Vec3<T>(g.e.template cast<T>() + rotateVector<T>(g.axis[3], c[3], s[3], g.u)); };
  switch (which) {
    case ArmSingularity::kElbow: {  // prepareArmTarget's elbow_sin, from |d| = |v|
      const Vec3<T> v = elbowVector();
      const T ce = clampTo(T((v.squaredNorm() - g.reach_k0) * g.inv_reach_amp), -1.0, 1.0);
      return finiteSqrt(T((1.0 - ce) * (1.0 + ce)));
    }
    case ArmSingularity::kShoulder: {  // solveShoulder(kArmAngle): R_sh w3 = R1 R2 w3
      const Vec3<T> w3 = g.axis[2].template cast<T>();
      const Vec3<T> target3 = rotateVector<T>(g.axis[0], c[0], s[0], rotateVector<T>(g.axis[1], c[1], s[1], w3));
      return twoAnglesSingularDistance<T>(circleAs<T>(g.shoulder_circle), target3, b.shoulder);
    }
    case ArmSingularity::kReference: {
      Vec3<T> d = rotateVector<T>(g.axis[2], c[2], s[2], elbowVector());
      d = rotateVector<T>(g.axis[1], c[1], s[1], d);
      d = rotateVector<T>(g.axis[0], c[0], s[0], d);
      return armAngleFrame(g, d).distance;
    }
    case ArmSingularity::kStretched: {
      const Vec3<T> v = elbowVector();
      const Vec3<T> vh = v * T(1.0 / finiteSqrt(T(v.squaredNorm())));
      const Vec3<T> e = g.e.template cast<T>();
      return finiteSqrt(T((e - vh * vh.dot(e)).squaredNorm())) * (1.0 / g.e.norm());
    }
    case ArmSingularity::kWrist: {  // solveWrist: axis 7 seen from the frame after joint 4 is R5 R6 w7
      const Vec3<T> z = rotateVector<T>(g.axis[4], c[4], s[4], rotateVector<T>(g.axis[5], c[5], s[5], g.axis[6]));
      return twoAnglesSingularDistance<T>(circleAs<T>(g.wrist_circle), z, b.wrist);
    }
  }
  return T(0.0);
}

// The minimum of the measures, and which one it is.
template <class T>
T armAngleSingularityDistance(const SrsGeometry& g, const T* c, const T* s, ArmBranch b,
                              ArmSingularity* nearest = nullptr) {
  T sigma = armAngleSingularityMeasure(g, c, s, b, ArmSingularity::kElbow);
  ArmSingularity which = ArmSingularity::kElbow;
  for (int k = 1; k < kNumArmSingularities; ++k) {
    const T m = armAngleSingularityMeasure(g, c, s, b, static_cast<ArmSingularity>(k));
    if (m < sigma) sigma = m, which = static_cast<ArmSingularity>(k);
  }
  if (nearest != nullptr) *nearest = which;
  return sigma;
}

template <class T>
T armAngleSingularityDistance(const SrsGeometry& g, const T* q, ArmBranch b) {
  T c[kArmJoints], s[kArmJoints];
  for (int k = 0; k < kArmJoints; ++k) sinCos(q[k], s[k], c[k]);
  return armAngleSingularityDistance(g, c, s, b);
}

// Arm angle psi of a configuration, as solveShoulder(kArmAngle) defines it.
double armAngleOf(const SrsGeometry& g, const double* q);

// The arm angle for a new target (base, target: as solveArm takes them)
// whose elbow lies nearest the elbow of q: where the wrist centre is near
// axis 1's line, a small target motion turns the arm angle's reference plane
// by much, and q's own arm angle would swing joints 1 and 7 with it.
double armAngleNearestElbow(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                            const double* q);

// The arm angle for a new target whose shoulder rotation R1 R2 R3 is nearest
// q's: the angle about the new shoulder-wrist line of q's bend direction (the
// upper arm's part normal to q's own shoulder-wrist line). It is
// armAngleNearestElbow away from the stretched elbow; near it, where the elbow
// lies almost on the shoulder-wrist line and its angle about that line swings
// with any target motion, the bend direction stays well defined (it only
// turns by pi where the elbow passes through straight), so the arm keeps its
// shoulder, and the branch choice sees the crossing.
double armAngleNearestShoulder(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                               const double* q);

// The redundancy parameter of q for an algorithm: q_i or the arm angle.
double redundancyValueOf(const SrsGeometry& g, ArmAlgorithm algorithm, const double* q);

// The branch on which q lies for an algorithm (the signs the closed form
// takes), computed from q alone.
ArmBranch branchOf(const SrsGeometry& g, ArmAlgorithm algorithm, const double* q);

// Up to two arcs [centre - half_width, centre + half_width] of the circle.
struct AngleInterval {
  double centre = 0, half_width = 0;
};
struct FeasibleSet {
  int count = 0;  // 0: no value works (or out of reach)
  AngleInterval interval[2];
  bool full() const { return count == 1 && interval[0].half_width >= kPi; }
  bool contains(double angle) const;
  // Signed angular distance from angle to the set's boundary: > 0 inside;
  // pi for the full circle (no boundary), -pi for the empty set.
  double margin(double angle) const;
};

// Whether the arm angle can have gaps for some target: only on a skewed
// shoulder (axis 2 not orthogonal to axis 1 or 3); an orthogonal one reaches
// every arm angle wherever the wrist is in reach.
bool armAngleHasGaps(const SrsGeometry& g);

// Where the fixed joint (or arm angle) may lie for this wrist target and
// elbow sign, from the same condition as k >= 0, in closed form: the
// subproblem's k is a downward quadratic in a sinusoid of the fixed angle.
// The arm angle has no gaps on an orthogonal shoulder (the full circle);
// a skewed shoulder gets its arcs the same way.
FeasibleSet feasibleSet(const SrsGeometry& g, const ArmTarget<double>& target, int elbow_sign,
                        ArmAlgorithm algorithm);

// The closed form to use for an arm from an initial configuration: the
// algorithm whose own singularities and feasibility boundary are farthest
// from q (each fixed joint adds singularities of its own and a feasible
// range, so the choice must keep clear of both), with the branch that q lies
// on. The solvers use the arm angle throughout (no gaps on an orthogonal
// shoulder); this is for one that switches parametrisation as it tracks.
struct ArmChoice {
  ArmAlgorithm algorithm = ArmAlgorithm::kArmAngle;
  ArmBranch branch;
  double value = 0;  // q's value of the redundancy parameter
  double score = 0;  // radians to the nearest singularity or boundary
};
ArmChoice chooseArmAlgorithm(const SrsGeometry& g, const double* q,
                             const ArmAlgorithm* allowed = kAllArmAlgorithms.data(),
                             int num_allowed = kNumArmAlgorithms);

}  // namespace hrik
