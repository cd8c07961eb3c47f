#pragma once
// Closed-form inverse kinematics of one S-R-S arm with its redundancy fixed by
// a joint value or the arm angle. Works for any axis directions that meet as
// S-R-S (Paden-Kahan subproblems), templated on the scalar for ceres::Jet.
//
// Stages, shared when all 8 branches are wanted:
//   target -> wrist centre W, d = W - S            (prepareArmTarget)
//   |d|    -> elbow q4 (elbow sign), v = e + R4 u  (solveElbow)
//   d, v, fixed value -> q1 q2 q3 (shoulder sign)  (solveShoulder)
//   orientation -> q5 q6 (wrist sign), q7          (solveWrist)
// At the arm angle the stages one target fixes (the target, both elbows, the
// reference plane) are made once by prepareArmAngleTarget, for solving it at
// many arm angles (solveArmAtAngle); the shoulder rotation is shared by both
// shoulder signs.
#include "hrik/srs/geometry.h"
#include "hrik/srs/types.h"
#include "hrik/srs/subproblems.h"

namespace hrik {
template <class T>
struct ArmTarget {
  Mat3<T> R;          // TCP orientation in the arm base frame
  Vec3<T> d;          // wrist centre minus shoulder centre, arm base frame
  T reach_excess;     // metres outside [min_reach, max_reach]
  T elbow_cos;        // cos(q4 - reach_phase), clamped to [-1, 1]
  T elbow_sin;        // |sin(q4 - reach_phase)|, with a finite slope
};

template <class T>
ArmTarget<T> prepareArmTarget(const SrsGeometry& g, const Pose<T>& base, const Pose<T>& target) {
  ArmTarget<T> t;
  const Mat3<T> Rbt = base.R.transpose();
  t.R = Rbt * target.R;
  const Vec3<T> p = Rbt * (target.p - base.p);
  t.d = p + t.R * g.wrist_in_tcp.cast<T>() - g.shoulder.cast<T>();
  const T dist2 = t.d.squaredNorm();
  const T dist = finiteSqrt(dist2);
  const T over = dist - g.max_reach, under = g.min_reach - dist;
  t.reach_excess = over > under ? over : under;
  const T c = clampTo(T((dist2 - g.reach_k0) * g.inv_reach_amp), -1.0, 1.0);
  t.elbow_cos = c;
  t.elbow_sin = finiteSqrt((1.0 - c) * (1.0 + c));
  return t;
}

template <class T>
struct ElbowStage {
  T q4, c4, s4;
  Vec3<T> v;  // wrist centre minus shoulder at q1 = q2 = q3 = 0
};

template <class T>
HRIK_INLINE ElbowStage<T> solveElbow(const SrsGeometry& g, const ArmTarget<T>& t, int elbow_sign) {
  ElbowStage<T> el;
  const T s = double(elbow_sign) * t.elbow_sin;
  // q4 = phase + elbow_sign * acos(elbow_cos), via the sum formulas.
  el.c4 = g.reach_phase_cos * t.elbow_cos - g.reach_phase_sin * s;
  el.s4 = g.reach_phase_sin * t.elbow_cos + g.reach_phase_cos * s;
  el.q4 = g.reach_phase + angleOf(s, t.elbow_cos);
  el.q4 -= 2.0 * kPi * std::round(valueOf(el.q4) / (2.0 * kPi));  // into [-pi, pi]
  el.v = g.e.cast<T>() + rotateVector<T>(g.axis[3], el.c4, el.s4, g.u);
  return el;
}

template <class T>
struct ShoulderStage {
  T q[3], c[3], s[3];
  T k;         // existence measure of the shoulder subproblem (< 0: none)
  T singular;  // distance to the algorithm's own degeneracies
  // R1 R2 R3 where the algorithm builds it anyway (the arm angle): the wrist
  // then needs no chain of joint rotations.
  bool has_rotation = false;
  Mat3<T> rotation;
  void take(int i, const AxisAngle<T>& a) {
    q[i] = a.angle;
    c[i] = a.cos;
    s[i] = a.sin;
  }
};

// The reference plane of the arm angle: spanned by d and axis 1; psi = 0 puts
// the elbow on the axis-1 side of the shoulder-wrist line.
template <class T>
struct ArmAngleFrame {
  Vec3<T> dh, y, z;  // unit d, and two unit normals of d
  T distance;        // sine of the angle between d and axis 1
};

template <class T>
ArmAngleFrame<T> armAngleFrame(const SrsGeometry& g, const Vec3<T>& d) {
  ArmAngleFrame<T> f;
  f.dh = d * T(1.0 / finiteSqrt(T(d.squaredNorm())));
  const Vec3<T> w1 = g.axis[0].cast<T>();
  const Vec3<T> r = w1 - f.dh * f.dh.dot(w1);
  const T rn = finiteSqrt(T(r.squaredNorm()));
  f.distance = rn;
  f.y = r * T(1.0 / rn);
  f.z = f.dh.cross(f.y);
  return f;
}

// The elbow's bend direction: the unit normal of v (unit vh) towards e,
// ep = e - vh (vh . e) of norm epn. Near straight, ep is a difference of
// nearly equal vectors and its direction is rounding, so the frame built on
// it stops being orthonormal and the wrist misses its target; there the
// direction's limit for the elbow's side of straight is taken instead,
// (vh x axis 4) signed like q4 - reach_phase (any normal of v reaches the
// target when the arm is straight).
template <class T>
HRIK_INLINE Vec3<T> bendDirection(const SrsGeometry& g, const Vec3<T>& vh, const Vec3<T>& ep, const T& epn,
                                  const T& q4) {
  if (valueOf(epn) > 1e-7 * g.e.norm()) return ep * T(1.0 / epn);
  const double side = wrapAngle(valueOf(q4) - g.reach_phase) < 0.0 ? -1.0 : 1.0;
  const Vec3<T> n = vh.cross(g.axis[3].cast<T>());
  return n * T(side / finiteSqrt(T(n.squaredNorm())));
}

// The elbow's own frame for the arm angle: the shoulder rotation maps
// (vh, bend, vh x bend) onto (dh, m, dh x m), m the arm angle's direction in
// the plane normal to d. It and how straight the elbow is depend on the target
// and the elbow sign only, not on the arm angle.
template <class T>
struct ElbowFrame {
  Mat3<T> F;    // columns vh, bend direction, vh x bend direction
  T stretched;  // |ep| / |e|: 0 for a straight elbow
};

template <class T>
HRIK_INLINE ElbowFrame<T> elbowFrame(const SrsGeometry& g, const ElbowStage<T>& el) {
  const Vec3<T> e = g.e.cast<T>();
  const Vec3<T> vh = el.v * T(1.0 / finiteSqrt(T(el.v.squaredNorm())));
  const Vec3<T> ep = e - vh * vh.dot(e);
  const T epn = finiteSqrt(T(ep.squaredNorm()));
  const Vec3<T> nl = bendDirection(g, vh, ep, epn, el.q4);
  ElbowFrame<T> ef;
  ef.F << vh, nl, vh.cross(nl);
  ef.stretched = epn * (1.0 / g.e.norm());
  return ef;
}

// R1 R2 R3 at arm angle psi: it maps (v, e) onto (d, E - S), E - S at arm
// angle psi in the plane normal to d. The same for either shoulder sign.
template <class T>
HRIK_INLINE Mat3<T> shoulderRotation(const ArmAngleFrame<T>& f, const ElbowFrame<T>& ef, const T& psi) {
  T sv, cv;
  sinCos(psi, sv, cv);
  const Vec3<T> m = f.y * cv + f.z * sv;
  Mat3<T> Fw;
  Fw << f.dh, m, f.dh.cross(m);
  return Fw * ef.F.transpose();
}

// q1 q2 q3 of a shoulder rotation R1 R2 R3, with the shoulder sign.
// frame_distance and stretched: the arm angle's own degeneracies.
template <class T>
HRIK_INLINE ShoulderStage<T> shoulderAtRotation(const SrsGeometry& g, const Mat3<T>& rotation,
                                                const T& frame_distance, const T& stretched, int sign) {
  const Vec3<T> w1 = g.axis[0].cast<T>(), w2 = g.axis[1].cast<T>(), w3 = g.axis[2].cast<T>();
  ShoulderStage<T> sh;
  sh.rotation = rotation;
  sh.has_rotation = true;
  const TwoAngles<T> r = twoAngles<T>(circleAs<T>(g.shoulder_circle), Vec3<T>(sh.rotation * w3), sign);
  sh.take(0, r.a);
  sh.take(1, r.b);
  // q3 from R3 x = (R1 R2)^T R_sh x for a normal x of axis 3.
  const Vec3<T> x = g.normal3.cast<T>();
  Vec3<T> x3 = sh.rotation * x;
  x3 = rotateVector<T>(w1, sh.c[0], T(-sh.s[0]), x3);
  x3 = rotateVector<T>(w2, sh.c[1], T(-sh.s[1]), x3);
  sh.take(2, angleAbout<T, false>(w3, x, x3));  // both normal to axis 3
  sh.k = r.k;
  sh.singular = r.singular_distance;
  if (frame_distance < sh.singular) sh.singular = frame_distance;
  if (stretched < sh.singular) sh.singular = stretched;
  return sh;
}

template <class T>
HRIK_INLINE ShoulderStage<T> solveShoulder(const SrsGeometry& g, const ArmTarget<T>& t, const ElbowStage<T>& el,
                               ArmAlgorithm algorithm, const T& value, int sign) {
  const Vec3<T> w1 = g.axis[0].cast<T>(), w2 = g.axis[1].cast<T>(), w3 = g.axis[2].cast<T>();
  ShoulderStage<T> sh;
  auto fix = [&sh, &value](int i) {
    sh.q[i] = value;
    sinCos(value, sh.s[i], sh.c[i]);
  };
  switch (algorithm) {
    case ArmAlgorithm::kFixedJoint1: {  // R2 R3 v = R1^T d
      fix(0);
      const Vec3<T> q = rotateVector<T>(w1, sh.c[0], T(-sh.s[0]), t.d);
      const TwoAngles<T> r = twoAngles<T>(w2, w3, el.v, q, sign);
      sh.take(1, r.a);
      sh.take(2, r.b);
      sh.k = r.k;
      sh.singular = r.singular_distance;
      break;
    }
    case ArmAlgorithm::kFixedJoint2: {  // R1 Rot(R2 w3) (R2 v) = d
      fix(1);
      const Vec3<T> wb = rotateVector<T>(w2, sh.c[1], sh.s[1], w3);
      const Vec3<T> p = rotateVector<T>(w2, sh.c[1], sh.s[1], el.v);
      const TwoAngles<T> r = twoAngles<T>(w1, wb, p, t.d, sign);
      sh.take(0, r.a);
      sh.take(2, r.b);
      sh.k = r.k;
      sh.singular = r.singular_distance;
      break;
    }
    case ArmAlgorithm::kFixedJoint3: {  // R1 R2 (R3 v) = d
      fix(2);
      const Vec3<T> p = rotateVector<T>(w3, sh.c[2], sh.s[2], el.v);
      const TwoAngles<T> r = twoAngles<T>(w1, w2, p, t.d, sign);
      sh.take(0, r.a);
      sh.take(1, r.b);
      sh.k = r.k;
      sh.singular = r.singular_distance;
      break;
    }
    case ArmAlgorithm::kArmAngle: {
      const ArmAngleFrame<T> f = armAngleFrame(g, t.d);
      const ElbowFrame<T> ef = elbowFrame(g, el);
      sh = shoulderAtRotation(g, shoulderRotation(f, ef, value), f.distance, ef.stretched, sign);
      break;
    }
  }
  return sh;
}

// Applies (R1 R2 R3 R4)^T to the vectors a and b.
template <class T>
void undoShoulderElbow(const SrsGeometry& g, const ShoulderStage<T>& sh, const ElbowStage<T>& el, Vec3<T>& a,
                       Vec3<T>& b) {
  if (sh.has_rotation) {
    a = sh.rotation.transpose() * a;
    b = sh.rotation.transpose() * b;
  } else {
    for (int i = 0; i < 3; ++i) a = rotateVector<T>(g.axis[i], sh.c[i], T(-sh.s[i]), a);
    for (int i = 0; i < 3; ++i) b = rotateVector<T>(g.axis[i], sh.c[i], T(-sh.s[i]), b);
  }
  a = rotateVector<T>(g.axis[3], el.c4, T(-el.s4), a);
  b = rotateVector<T>(g.axis[3], el.c4, T(-el.s4), b);
}

// Joints 5-7 from the orientation, writing q and the wrist measures into out.
template <class T>
void solveWrist(const SrsGeometry& g, const ArmTarget<T>& t, const ElbowStage<T>& el,
                const ShoulderStage<T>& sh, int sign, ArmSolution<T>& out) {
  const Vec3<T> w5 = g.axis[4].cast<T>(), w6 = g.axis[5].cast<T>(), w7 = g.axis[6].cast<T>();
  // R5 R6 w7 = (R1..R4)^T R_target R_tcp0^T w7 and R7 n7 = (R1..R6)^T R_target R_tcp0^T n7.
  Vec3<T> z = t.R * g.axis7_in_tcp.cast<T>();
  Vec3<T> x = t.R * g.normal7_in_tcp.cast<T>();
  undoShoulderElbow(g, sh, el, z, x);
  const TwoAngles<T> r = twoAngles<T>(circleAs<T>(g.wrist_circle), z, sign);
  x = rotateVector<T>(w5, r.a.cos, T(-r.a.sin), x);
  x = rotateVector<T>(w6, r.b.cos, T(-r.b.sin), x);
  const AxisAngle<T> a7 = angleAbout<T, false>(w7, g.normal7.cast<T>(), x);  // both normal to axis 7
  out.q[4] = r.a.angle;
  out.q[5] = r.b.angle;
  out.q[6] = a7.angle;
  out.cos_q[4] = r.a.cos, out.sin_q[4] = r.a.sin;
  out.cos_q[5] = r.b.cos, out.sin_q[5] = r.b.sin;
  out.cos_q[6] = a7.cos, out.sin_q[6] = a7.sin;
  out.wrist_feasibility = r.k;
  if (r.singular_distance < out.singularity_distance) out.singularity_distance = r.singular_distance;
}

template <class T>
ArmStatus classify(const ArmSolution<T>& s, const ArmSolveOptions& o) {
  if (s.reach_excess > o.reach_tolerance) return ArmStatus::kOutOfReach;
  if (s.feasibility < -o.feasibility_tolerance) return ArmStatus::kFixedJointInfeasible;
  if (s.wrist_feasibility < -o.feasibility_tolerance) return ArmStatus::kWristInfeasible;
  if (s.singularity_distance < o.singular_threshold) return ArmStatus::kNearSingular;
  return ArmStatus::kSolved;
}

template <class T>
void assembleArmSolution(const SrsGeometry& g, const ArmTarget<T>& t, const ElbowStage<T>& el,
                         const ShoulderStage<T>& sh, int wrist_sign, const ArmSolveOptions& o,
                         ArmSolution<T>& out) {
  out.q[0] = sh.q[0];
  out.q[1] = sh.q[1];
  out.q[2] = sh.q[2];
  out.q[3] = el.q4;
  for (int i = 0; i < 3; ++i) out.cos_q[i] = sh.c[i], out.sin_q[i] = sh.s[i];
  out.cos_q[3] = el.c4, out.sin_q[3] = el.s4;
  out.reach_excess = t.reach_excess;
  out.feasibility = sh.k;
  out.singularity_distance = sh.singular < t.elbow_sin ? sh.singular : t.elbow_sin;
  solveWrist(g, t, el, sh, wrist_sign, out);
  out.status = classify(out, o);
}

// One branch. base: the arm base frame; target: the TCP frame; both in the
// same (any) frame. value: the fixed joint's angle or the arm angle.
template <class T>
HRIK_INLINE ArmSolution<T> solveArm(const SrsGeometry& g, const Pose<T>& base, const Pose<T>& target,
                        ArmAlgorithm algorithm, const T& value, ArmBranch branch,
                        const ArmSolveOptions& o = ArmSolveOptions()) {
  const ArmTarget<T> t = prepareArmTarget(g, base, target);
  const ElbowStage<T> el = solveElbow(g, t, branch.elbow);
  const ShoulderStage<T> sh = solveShoulder(g, t, el, algorithm, value, branch.shoulder);
  ArmSolution<T> out;
  assembleArmSolution(g, t, el, sh, branch.wrist, o, out);
  return out;
}

// The arm-angle closed form's stages that one target fixes (the target, both
// elbows and their frames, the arm angle's reference plane), made once for a
// search that solves the same target at many arm angles.
template <class T>
struct ArmAngleTarget {
  ArmTarget<T> target;
  ArmAngleFrame<T> frame;
  ElbowStage<T> elbow[2];  // by armAngleElbowIndex: elbow sign +1, then -1
  ElbowFrame<T> elbow_frame[2];
};
inline int armAngleElbowIndex(int elbow_sign) { return elbow_sign < 0 ? 1 : 0; }

template <class T>
ArmAngleTarget<T> prepareArmAngleTarget(const SrsGeometry& g, const Pose<T>& base, const Pose<T>& target) {
  ArmAngleTarget<T> at;
  at.target = prepareArmTarget(g, base, target);
  at.frame = armAngleFrame(g, at.target.d);
  for (const int sign : {1, -1}) {
    const int i = armAngleElbowIndex(sign);
    at.elbow[i] = solveElbow(g, at.target, sign);
    at.elbow_frame[i] = elbowFrame(g, at.elbow[i]);
  }
  return at;
}

// One branch at arm angle psi: the same as solveArm(kArmAngle, psi, branch).
template <class T>
HRIK_INLINE ArmSolution<T> solveArmAtAngle(const SrsGeometry& g, const ArmAngleTarget<T>& at, const T& psi,
                                           ArmBranch branch, const ArmSolveOptions& o = ArmSolveOptions()) {
  const int e = armAngleElbowIndex(branch.elbow);
  const ShoulderStage<T> sh = shoulderAtRotation(g, shoulderRotation(at.frame, at.elbow_frame[e], psi),
                                                 at.frame.distance, at.elbow_frame[e].stretched, branch.shoulder);
  ArmSolution<T> out;
  assembleArmSolution(g, at.target, at.elbow[e], sh, branch.wrist, o, out);
  return out;
}

// All 8 branches at arm angle psi, indexed by ArmBranch::index(): the same as
// solveArmAllBranches(kArmAngle, psi).
template <class T>
void solveArmAtAngleAllBranches(const SrsGeometry& g, const ArmAngleTarget<T>& at, const T& psi,
                                std::array<ArmSolution<T>, kNumArmBranches>& out,
                                const ArmSolveOptions& o = ArmSolveOptions()) {
  for (const int elbow : {1, -1}) {
    const int e = armAngleElbowIndex(elbow);
    const Mat3<T> rotation = shoulderRotation(at.frame, at.elbow_frame[e], psi);
    for (int shoulder = 1; shoulder >= -1; shoulder -= 2) {
      const ShoulderStage<T> sh =
          shoulderAtRotation(g, rotation, at.frame.distance, at.elbow_frame[e].stretched, shoulder);
      for (int wrist = 1; wrist >= -1; wrist -= 2)
        assembleArmSolution(g, at.target, at.elbow[e], sh, wrist, o, out[ArmBranch{shoulder, elbow, wrist}.index()]);
    }
  }
}

// All 8 branches, indexed by ArmBranch::index(), sharing the common stages.
template <class T>
void solveArmAllBranches(const SrsGeometry& g, const Pose<T>& base, const Pose<T>& target,
                         ArmAlgorithm algorithm, const T& value,
                         std::array<ArmSolution<T>, kNumArmBranches>& out,
                         const ArmSolveOptions& o = ArmSolveOptions()) {
  if (algorithm == ArmAlgorithm::kArmAngle) {
    solveArmAtAngleAllBranches(g, prepareArmAngleTarget(g, base, target), value, out, o);
    return;
  }
  const ArmTarget<T> t = prepareArmTarget(g, base, target);
  for (int elbow = 1; elbow >= -1; elbow -= 2) {
    const ElbowStage<T> el = solveElbow(g, t, elbow);
    for (int shoulder = 1; shoulder >= -1; shoulder -= 2) {
      const ShoulderStage<T> sh = solveShoulder(g, t, el, algorithm, value, shoulder);
      for (int wrist = 1; wrist >= -1; wrist -= 2)
        assembleArmSolution(g, t, el, sh, wrist, o, out[ArmBranch{shoulder, elbow, wrist}.index()]);
    }
  }
}

}  // namespace hrik
