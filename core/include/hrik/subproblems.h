#pragma once
// Paden-Kahan subproblems for rotations about axes through the origin, the
// building blocks of the S-R-S closed forms. Any axis directions work, not
// only orthogonal ones. Templated on the scalar (double or ceres::Jet); every
// square root and angle uses a form with finite derivatives at degeneracies.
#include "hrik/pose.h"
#include "hrik/scalar.h"

namespace hrik {

// Angle theta about unit axis w that turns p onto q (their components normal
// to w). cos/sin are those of theta; axis_distance is the smaller sine of the
// angle between p or q and the axis: 0 means theta is undetermined (then 0).
template <class T>
struct AxisAngle {
  T angle, cos, sin, axis_distance;
};

template <class T>
AxisAngle<T> angleAbout(const Vec3<T>& w, const Vec3<T>& p, const Vec3<T>& q) {
  using std::atan2;
  const Vec3<T> pn = p - w * w.dot(p);
  const Vec3<T> qn = q - w * w.dot(q);
  const T x = pn.dot(qn);
  const T y = w.dot(pn.cross(qn));
  const T r2 = x * x + y * y;
  const T pn2 = pn.squaredNorm(), qn2 = qn.squaredNorm();
  const T dp = finiteSqrt(pn2 / atLeast(T(p.squaredNorm()), 1e-300));
  const T dq = finiteSqrt(qn2 / atLeast(T(q.squaredNorm()), 1e-300));
  const T dist = dp < dq ? dp : dq;
  if (r2 < 1e-40) return {T(0.0), T(1.0), T(0.0), dist};  // on the axis
  const T r = finiteSqrt(r2);
  return {atan2(y, x), x / r, y / r, dist};
}

// acos(x) for x in [-1, 1] (clamped), as atan2 with a finite slope at +-1.
template <class T>
T finiteAcos(const T& x) {
  using std::atan2;
  const T c = clampTo(x, -1.0, 1.0);
  return atan2(finiteSqrt((1.0 - c) * (1.0 + c)), c);
}

// Angles a, b with Rot(wa, a) Rot(wb, b) p = q, on the branch `sign` (+1/-1:
// the sign of c . (wa x wb) for the intermediate point c = Rot(wb, b) p).
// c is found on the circle of p about wb, parametrised from p itself, so the
// precision scales with that circle's radius and not with |p| (p close to
// the axis wb is the stretched arm; the textbook formula loses digits there).
// k = sin^2 of the half-angle between the two roots on that circle: >= 0 a
// solution exists; < 0 the circles do not meet and the angles are those of
// the closest approach. singular_distance: the smallest of sqrt(k)
// (branches merging) and the axis distances.
template <class T>
struct TwoAngles {
  AxisAngle<T> a, b;
  T k, singular_distance;
};

template <class T>
TwoAngles<T> twoAngles(const Vec3<T>& wa, const Vec3<T>& wb, const Vec3<T>& p,
                       const Vec3<T>& q, int sign) {
  using std::atan2;
  const Vec3<T> centre = wb * wb.dot(p);
  const Vec3<T> radial = p - centre;
  const T rb = finiteSqrt(T(radial.squaredNorm()));
  const T pn = finiteSqrt(T(p.squaredNorm()));
  TwoAngles<T> r;
  // p on the axis wb, or wa parallel to wb: the angle b is undetermined.
  // Take b = 0 and let a do all the work (exact: constants, zero slopes).
  const bool p_on_axis = radial.squaredNorm() < 1e-20 * p.squaredNorm();
  const T a1_raw = p_on_axis ? T(0.0) : T(wa.dot(radial) / rb);             // wa . x
  const T a2_raw = p_on_axis ? T(0.0) : T(wa.dot(wb.cross(radial)) / rb);  // wa . y
  const T rho_raw = finiteSqrt(T(a1_raw * a1_raw + a2_raw * a2_raw));
  if (p_on_axis || rho_raw < 1e-10) {
    r.b = {T(0.0), T(1.0), T(0.0), rb / pn};
    r.a = angleAbout<T>(wa, p, q);
    r.k = T(0.0);
    r.singular_distance = T(0.0);
    return r;
  }
  // c(t) = centre + rb (x cos t + y sin t); wa . c(t) = wa . q fixes t.
  const Vec3<T> x = radial / rb, y = wb.cross(x);
  const T &a1 = a1_raw, &a2 = a2_raw, &rho = rho_raw;
  const T cs = (wa.dot(q) - wa.dot(centre)) / (rb * rho);
  r.k = (1.0 - cs) * (1.0 + cs);
  // t = atan2(a2, a1) - sign * acos(cs), through the angle-difference formulas.
  const T cb = clampTo(cs, -1.0, 1.0);
  const T sb = double(sign) * finiteSqrt(T((1.0 - cb) * (1.0 + cb)));
  const T cphi = a1 / rho, sphi = a2 / rho;
  r.b.cos = cphi * cb + sphi * sb;
  r.b.sin = sphi * cb - cphi * sb;
  r.b.angle = atan2(r.b.sin, r.b.cos);
  r.b.axis_distance = rb / pn;
  const Vec3<T> c = centre + x * (rb * r.b.cos) + y * (rb * r.b.sin);
  r.a = angleAbout<T>(wa, c, q);
  const T sk = finiteSqrt(r.k);
  r.singular_distance = sk < r.a.axis_distance ? sk : r.a.axis_distance;
  if (r.b.axis_distance < r.singular_distance) r.singular_distance = r.b.axis_distance;
  if (rho < r.singular_distance) r.singular_distance = rho;  // wa parallel to wb
  return r;
}

}  // namespace hrik
