#pragma once
// Forward kinematics of the whole tree, passive joints and variable limits:
// free functions over an immutable Model, writing into caller-owned storage.
// Templated on the scalar so ceres::Jet can flow through them.
#include <algorithm>
#include <array>

#include "hrik/math/fast_sincos.h"
#include "hrik/model/model.h"
#include "hrik/math/pose.h"
#include "hrik/math/scalar.h"

namespace hrik {

template <class T> using JointVector = std::array<T, kMaxJoints>;
template <class T> using LinkFrames = std::array<Pose<T>, kMaxLinks>;

// Writes q[p] = g(q) for every passive joint p. A user coupling function is
// evaluated on plain values and its gradient carried into T by the chain rule
// (value + sum grad_i (q_i - value_i)), so Jets get exact derivatives.
template <class T>
void applyPassiveCouplings(const Model& m, T* q) {
  for (int k = 0; k < m.num_passive; ++k) {
    const PassiveCoupling& c = m.passive[k];
    if (c.function == nullptr) {
      T g = T(c.offset);
      for (int i = 0; i < c.num_terms; ++i) g += c.coeff[i] * q[c.source[i]];
      q[c.joint] = g;
    } else {
      std::array<double, kMaxJoints> qv{}, grad{};
      for (int i = 0; i < m.num_joints; ++i) qv[i] = valueOf(q[i]);
      T g = T(c.function(qv.data(), m.num_joints, grad.data(), c.user_data));
      for (int i = 0; i < m.num_joints; ++i)
        if (grad[i] != 0.0 && i != c.joint) g += grad[i] * (q[i] - qv[i]);
      q[c.joint] = g;
    }
  }
}

// R = A Rot(e_I, angle) from c, s of the angle: column I stays, the other two turn.
template <int I, class T>
HRIK_INLINE void turnAboutPrincipalAxis(const Mat3<T>& A, const T& c, const T& s, Mat3<T>& R) {
  constexpr int j = (I + 1) % 3, k = (I + 2) % 3;
  R.col(I) = A.col(I);
  R.col(j) = c * A.col(j) + s * A.col(k);
  R.col(k) = c * A.col(k) - s * A.col(j);
}
template <class T>
HRIK_INLINE void turnAboutPrincipalAxis(int axis, const Mat3<T>& A, const T& c, const T& s, Mat3<T>& R) {
  // The axis as a constant: fixed column offsets, no index arithmetic.
  if (axis == 0) turnAboutPrincipalAxis<0>(A, c, s, R);
  else if (axis == 1) turnAboutPrincipalAxis<1>(A, c, s, R);
  else turnAboutPrincipalAxis<2>(A, c, s, R);
}

// Frame of link i from its parent's frame (already computed) and q.
template <class T>
void linkFrame(const Model& m, int i, const T* q, Pose<T>* frames) {
  const Link& l = m.links[i];
  const Pose<T>& parent = frames[l.parent];
  Pose<T>& f = frames[i];
  f.p = parent.p + parent.R * l.origin.p.template cast<T>();
  if (l.kind == JointKind::kRevolute && l.principal_axis >= 0) {
    // parent.R origin.R Rot(+-e_i, q): two columns turn, a quarter of the work.
    T s, c;
    sinCos(q[l.joint], s, c);
    if (l.axis_sign < 0.0) s = -s;
    if (l.origin_rotates) {
      turnAboutPrincipalAxis(l.principal_axis, Mat3<T>(parent.R * l.origin.R.template cast<T>()), c, s, f.R);
    } else {
      turnAboutPrincipalAxis(l.principal_axis, parent.R, c, s, f.R);
    }
  } else if (l.kind == JointKind::kRevolute) {
    T s, c;
    sinCos(q[l.joint], s, c);
    const T versin = T(1.0) - c;
    Mat3<T> local;
    for (int k = 0; k < 9; ++k)
      local.data()[k] = l.origin.R.data()[k] + s * l.rot_sin.data()[k] + versin * l.rot_versin.data()[k];
    f.R = parent.R * local;
  } else if (l.origin_rotates) {
    f.R = parent.R * l.origin.R.template cast<T>();
  } else {
    f.R = parent.R;
  }
}

// Frame of every link in the root frame. q holds all joints, passive included.
template <class T>
void forwardKinematics(const Model& m, const T* q, Pose<T>* frames) {
  frames[0] = Pose<T>();
  for (int i = 1; i < m.num_links; ++i) linkFrame(m, i, q, frames);
}

// Frames of the listed links only (ascending, each link's ancestors listed
// too): e.g. just the torso chain up to the arm bases.
template <class T>
void forwardKinematicsOf(const Model& m, const T* q, const int* links, int num_links, Pose<T>* frames) {
  frames[0] = Pose<T>();
  for (int k = 0; k < num_links; ++k)
    if (links[k] > 0) linkFrame(m, links[k], q, frames);
}

// Elbow point and wrist centre of an arm, in the root frame, from link frames.
template <class T>
Vec3<T> elbowPoint(const Arm& arm, const Pose<T>* frames) {
  return frames[arm.joint_link[3]] * arm.geometry.elbow_in_link4.cast<T>();
}
template <class T>
Vec3<T> wristCentre(const Arm& arm, const Pose<T>* frames) {
  return frames[arm.joint_link[3]] * arm.geometry.wrist_in_link4.cast<T>();
}

// Piecewise-linear interpolation in a limit table (constant beyond its ends).
struct JointRange {
  double lower, upper;
};
inline JointRange interpolateLimit(const VariableLimit& v, double x) {
  const int n = v.num_points;
  if (x <= v.x[0]) return {v.lower[0], v.upper[0]};
  if (x >= v.x[n - 1]) return {v.lower[n - 1], v.upper[n - 1]};
  int i = 1;
  while (i < n - 1 && v.x[i] < x) ++i;  // bounded by kMaxLimitTablePoints
  const double t = (x - v.x[i - 1]) / (v.x[i] - v.x[i - 1]);
  return {v.lower[i - 1] + t * (v.lower[i] - v.lower[i - 1]),
          v.upper[i - 1] + t * (v.upper[i] - v.upper[i - 1])};
}

// The limits of joint j for the configuration q: the static URDF limits,
// narrowed by a variable-limit table where one is declared.
inline JointRange jointLimits(const Model& m, int j, const double* q) {
  JointRange r{m.joints[j].lower, m.joints[j].upper};
  for (int k = 0; k < m.num_variable_limits; ++k) {
    const VariableLimit& v = m.variable_limits[k];
    if (v.joint != j) continue;
    const JointRange t = interpolateLimit(v, q[v.depends_on]);
    r.lower = std::max(r.lower, t.lower);
    r.upper = std::min(r.upper, t.upper);
  }
  return r;
}

// jointLimits with first derivatives, for analytic Jacobians: each bound
// is static (source -1) or a table segment over joint `source`, changing by
// `slope` per radian of it (0 beyond the table's ends).
struct JointRangeSlopes {
  JointRange range;
  int lower_source = -1, upper_source = -1;
  double lower_slope = 0.0, upper_slope = 0.0;
};
inline JointRangeSlopes jointLimitSlopes(const Model& m, int j, const double* q) {
  JointRangeSlopes r{{m.joints[j].lower, m.joints[j].upper}};
  for (int k = 0; k < m.num_variable_limits; ++k) {
    const VariableLimit& v = m.variable_limits[k];
    if (v.joint != j) continue;
    const double x = q[v.depends_on];
    const JointRange t = interpolateLimit(v, x);
    double lower_slope = 0.0, upper_slope = 0.0;
    if (x > v.x[0] && x < v.x[v.num_points - 1]) {
      int i = 1;
      while (i < v.num_points - 1 && v.x[i] < x) ++i;  // the segment interpolateLimit used
      const double dx = v.x[i] - v.x[i - 1];
      lower_slope = (v.lower[i] - v.lower[i - 1]) / dx;
      upper_slope = (v.upper[i] - v.upper[i - 1]) / dx;
    }
    if (t.lower > r.range.lower) r.range.lower = t.lower, r.lower_source = v.depends_on, r.lower_slope = lower_slope;
    if (t.upper < r.range.upper) r.range.upper = t.upper, r.upper_source = v.depends_on, r.upper_slope = upper_slope;
  }
  return r;
}

// Largest violation of any joint limit (0 if all are respected), radians;
// skipping joint j where skip[j] (skip: null, or num_joints flags).
inline double limitViolation(const Model& m, const double* q, const bool* skip = nullptr) {
  double worst = 0.0;
  for (int j = 0; j < m.num_joints; ++j) {
    if (skip != nullptr && skip[j]) continue;
    const JointRange r = jointLimits(m, j, q);
    worst = std::max({worst, r.lower - q[j], q[j] - r.upper});
  }
  return worst;
}

}  // namespace hrik
