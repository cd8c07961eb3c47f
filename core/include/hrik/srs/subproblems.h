#pragma once
// Paden-Kahan subproblems for rotations about axes through the origin, the
// building blocks of the S-R-S closed forms. Any axis directions work, not
// only orthogonal ones. Templated on the scalar (double or ceres::Jet); every
// square root and angle uses a form with finite derivatives at degeneracies.
#include "hrik/math/pose.h"
#include "hrik/math/fast_atan2.h"
#include "hrik/math/scalar.h"

namespace hrik {
// Angle theta about unit axis w that turns p onto q (their components normal
// to w). cos/sin are those of theta; axis_distance is the smaller sine of the
// angle between p or q and the axis: 0 means theta is undetermined (then 0).
template <class T>
struct AxisAngle {
  T angle, cos, sin, axis_distance;
};

// kDistance = false skips axis_distance (left at 1) where p and q are normal
// to w by construction.
template <class T, bool kDistance = true>
AxisAngle<T> angleAbout(const Vec3<T>& w, const Vec3<T>& p, const Vec3<T>& q) {
  const Vec3<T> pn = p - w * w.dot(p);
  const Vec3<T> qn = q - w * w.dot(q);
  const T x = pn.dot(qn);
  const T y = w.dot(pn.cross(qn));
  const T r2 = x * x + y * y;
  T dist = T(1.0);
  if (kDistance) {  // smaller of |pn|/|p| and |qn|/|q|, one division and one root
    const T pp = p.squaredNorm(), qq = q.squaredNorm();
    const T a = pn.squaredNorm() * qq, b = qn.squaredNorm() * pp;
    dist = finiteSqrt(T((a < b ? a : b) / atLeast(T(pp * qq), 1e-300)));
  }
  if (r2 < 1e-40) return {T(0.0), T(1.0), T(0.0), dist};  // on the axis
  const T inv_r = 1.0 / finiteSqrt(r2);
  return {angleOf(y, x), x * inv_r, y * inv_r, dist};
}

// acos(x) for x in [-1, 1] (clamped), as atan2 with a finite slope at +-1.
template <class T>
T finiteAcos(const T& x) {
  const T c = clampTo(x, -1.0, 1.0);
  return angleOf(finiteSqrt((1.0 - c) * (1.0 + c)), c);
}

// Angles a, b with Rot(wa, a) Rot(wb, b) p = q, on the branch `sign` (+1/-1:
// the sign of c . (wa x wb) for the intermediate point c = Rot(wb, b) p).
// c is found on the circle of p about wb, parametrised from p itself, so the
// precision scales with that circle's radius and not with |p| (p close to
// the axis wb is the stretched arm; the textbook formula loses digits there).
// k = sin^2 of the half-angle between the two roots on that circle: >= 0 a
// solution exists; < 0 the circles do not meet and the angles are those of
// the closest approach. Only its sign is meaningful as a test: its magnitude
// is unbounded below where the circle degenerates (use FeasibleSet::margin
// for a bounded distance). singular_distance: the smallest of sqrt(k)
// (branches merging) and the axis distances.
template <class T>
struct TwoAngles {
  AxisAngle<T> a, b;
  T k, singular_distance;
};

template <class T>
TwoAngles<T> twoAngles(const Vec3<T>& wa, const Vec3<T>& wb, const Vec3<T>& p,
                       const Vec3<T>& q, int sign) {
  // The circle of p about wb: c(t) = centre + radial cos t + tangent sin t.
  const Vec3<T> centre = wb * wb.dot(p);
  const Vec3<T> radial = p - centre;
  const Vec3<T> tangent = wb.cross(radial);
  const T pp = p.squaredNorm(), rr = radial.squaredNorm();
  // wa . c(t) = wa . centre + A1 cos t + A2 sin t must equal wa . q.
  const T A1 = wa.dot(radial), A2 = wa.dot(tangent);
  const T AA = A1 * A1 + A2 * A2;  // (|radial| sin(wa, wb))^2
  TwoAngles<T> r;
  // p on the axis wb, or wa parallel to wb: the angle b is undetermined.
  // Take b = 0 and let a do all the work (exact: constants, zero slopes).
  if (rr <= 1e-20 * pp || AA <= 1e-20 * rr) {  // <=: p = 0 lands here too
    r.b = {T(0.0), T(1.0), T(0.0), finiteSqrt(T(rr / atLeast(pp, 1e-300)))};
    r.a = angleAbout<T>(wa, p, q);
    // Only the rotation about wa is left: it reaches q only if p and q sit
    // at the same height along wa; report the mismatch as k < 0.
    const T gap = (wa.dot(q) - wa.dot(p)) / finiteSqrt(pp);
    r.k = -(gap * gap);
    r.singular_distance = T(0.0);
    return r;
  }
  const T inv = 1.0 / finiteSqrt(AA);
  const T cs = (wa.dot(q) - wa.dot(centre)) * inv;
  r.k = (1.0 - cs) * (1.0 + cs);
  // t = atan2(A2, A1) - sign * acos(cs), through the angle-difference formulas.
  const T cb = clampTo(cs, -1.0, 1.0);
  const T sb = double(sign) * finiteSqrt(T((1.0 - cb) * (1.0 + cb)));
  const T cphi = A1 * inv, sphi = A2 * inv;
  r.b.cos = cphi * cb + sphi * sb;
  r.b.sin = sphi * cb - cphi * sb;
  r.b.angle = angleOf(r.b.sin, r.b.cos);
  const Vec3<T> c = centre + radial * r.b.cos + tangent * r.b.sin;
  r.a = angleAbout<T>(wa, c, q);
  // Distances to the degeneracies, off the critical path of the solution.
  r.b.axis_distance = finiteSqrt(T(rr / pp));                // p to the axis wb
  const T parallel = finiteSqrt(T(AA / rr));                 // sine between wa and wb
  const T sk = sign > 0 ? sb : T(-sb);                       // branches merging
  r.singular_distance = sk < r.a.axis_distance ? sk : r.a.axis_distance;
  if (r.b.axis_distance < r.singular_distance) r.singular_distance = r.b.axis_distance;
  if (parallel < r.singular_distance) r.singular_distance = parallel;
  return r;
}

}  // namespace hrik
