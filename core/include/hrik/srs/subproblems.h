#pragma once
// Paden-Kahan subproblems for rotations about axes through the origin, the
// building blocks of the S-R-S closed forms. Any axis directions work, not
// only orthogonal ones. Templated on the scalar (double or ceres::Jet); every
// square root and angle uses a form with finite derivatives at degeneracies.
#include <type_traits>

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

// The smaller of |pn|/|p| and |qn|/|q| for pn, qn the components of p, q
// normal to an axis: one division and one root.
template <class T>
T axisDistance(const Vec3<T>& p, const Vec3<T>& q, const Vec3<T>& pn, const Vec3<T>& qn) {
  const T pp = p.squaredNorm(), qq = q.squaredNorm();
  const T a = pn.squaredNorm() * qq, b = qn.squaredNorm() * pp;
  return finiteSqrt(T((a < b ? a : b) / atLeast(T(pp * qq), 1e-300)));
}

// kDistance = false skips axis_distance (left at 1) where p and q are normal
// to w by construction.
template <class T, bool kDistance = true>
AxisAngle<T> angleAbout(const Vec3<T>& w, const Vec3<T>& p, const Vec3<T>& q) {
  const Vec3<T> pn = p - w * w.dot(p);
  const Vec3<T> qn = q - w * w.dot(q);
  const T x = pn.dot(qn);
  const T y = w.dot(pn.cross(qn));
  const T r2 = x * x + y * y;
  const T dist = kDistance ? axisDistance(p, q, pn, qn) : T(1.0);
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

// What twoAngles needs of (wa, wb, p) alone: wa, the circle of p about wb,
// c(t) = centre + radial cos t + tangent sin t, and its height along wa,
// wa . c(t) = wa_centre + A1 cos t + A2 sin t. Where wa, wb and p are
// constants of an arm (its shoulder and wrist), SrsGeometry keeps the
// circle, and each solve starts from it.
template <class T>
struct TwoAnglesCircle {
  Vec3<T> wa = Vec3<T>::Zero(), p = Vec3<T>::Zero();
  Vec3<T> centre = Vec3<T>::Zero(), radial = Vec3<T>::Zero(), tangent = Vec3<T>::Zero();
  T pp = T(0.0), rr = T(0.0), AA = T(0.0);           // |p|^2, |radial|^2, A1^2 + A2^2 = (|radial| sin(wa, wb))^2
  T inv = T(0.0), cphi = T(1.0), sphi = T(0.0);      // 1 / sqrt(AA), (A1, A2) / sqrt(AA)
  T wa_centre = T(0.0);                              // wa . centre
  T axis_distance = T(0.0), parallel = T(0.0);       // p to the axis wb; the sine between wa and wb
  bool degenerate = true;                            // p on the axis wb, or wa parallel to wb: b is undetermined
};

template <class T>
TwoAnglesCircle<T> twoAnglesCircle(const Vec3<T>& wa, const Vec3<T>& wb, const Vec3<T>& p) {
  TwoAnglesCircle<T> c;
  c.wa = wa, c.p = p;
  c.centre = wb * wb.dot(p);
  c.radial = p - c.centre;
  c.tangent = wb.cross(c.radial);
  c.pp = p.squaredNorm(), c.rr = c.radial.squaredNorm();
  const T A1 = wa.dot(c.radial), A2 = wa.dot(c.tangent);
  c.AA = A1 * A1 + A2 * A2;
  c.degenerate = c.rr <= 1e-20 * c.pp || c.AA <= 1e-20 * c.rr;  // <=: p = 0 lands here too
  if (c.degenerate) {
    c.axis_distance = finiteSqrt(T(c.rr / atLeast(c.pp, 1e-300)));
    return c;
  }
  c.inv = 1.0 / finiteSqrt(c.AA);
  c.cphi = A1 * c.inv, c.sphi = A2 * c.inv;
  c.wa_centre = wa.dot(c.centre);
  c.axis_distance = finiteSqrt(T(c.rr / c.pp));
  c.parallel = finiteSqrt(T(c.AA / c.rr));
  return c;
}

// A double circle for the scalar T: itself for double, a copy otherwise
// (its constants have zero derivatives).
template <class T>
decltype(auto) circleAs(const TwoAnglesCircle<double>& c) {
  if constexpr (std::is_same_v<T, double>) {
    return (c);
  } else {
    TwoAnglesCircle<T> t;
    t.wa = c.wa.template cast<T>(), t.p = c.p.template cast<T>(), t.centre = c.centre.template cast<T>();
    t.radial = c.radial.template cast<T>(), t.tangent = c.tangent.template cast<T>();
    t.pp = T(c.pp), t.rr = T(c.rr), t.AA = T(c.AA), t.inv = T(c.inv), t.cphi = T(c.cphi), t.sphi = T(c.sphi);
    t.wa_centre = T(c.wa_centre), t.axis_distance = T(c.axis_distance), t.parallel = T(c.parallel);
    t.degenerate = c.degenerate;
    return t;
  }
}

// The point c = Rot(wb, b) p of the branch `sign` on a (non-degenerate)
// circle, with k, cos b, sin b and the branches' merging distance.
template <class T>
struct TwoAnglesPoint {
  Vec3<T> c;
  T k, cos_b, sin_b, merging;
};

template <class T>
TwoAnglesPoint<T> twoAnglesPoint(const TwoAnglesCircle<T>& circle, const Vec3<T>& q, int sign) {
  TwoAnglesPoint<T> r;
  const T cs = (circle.wa.dot(q) - circle.wa_centre) * circle.inv;
  r.k = (1.0 - cs) * (1.0 + cs);
  // t = atan2(A2, A1) - sign * acos(cs), through the angle-difference formulas.
  const T cb = clampTo(cs, -1.0, 1.0);
  const T sb = double(sign) * finiteSqrt(T((1.0 - cb) * (1.0 + cb)));
  r.cos_b = circle.cphi * cb + circle.sphi * sb;
  r.sin_b = circle.sphi * cb - circle.cphi * sb;
  r.c = circle.centre + circle.radial * r.cos_b + circle.tangent * r.sin_b;
  r.merging = sign > 0 ? sb : T(-sb);
  return r;
}

// twoAngles on a circle made once (twoAnglesCircle(wa, wb, p)).
template <class T>
TwoAngles<T> twoAngles(const TwoAnglesCircle<T>& circle, const Vec3<T>& q, int sign) {
  const Vec3<T>& wa = circle.wa;
  TwoAngles<T> r;
  if (circle.degenerate) {
    // Take b = 0 and let a do all the work (exact: constants, zero slopes).
    r.b = {T(0.0), T(1.0), T(0.0), circle.axis_distance};
    r.a = angleAbout<T>(wa, circle.p, q);
    // Only the rotation about wa is left: it reaches q only if p and q sit
    // at the same height along wa; report the mismatch as k < 0.
    const T gap = (wa.dot(q) - wa.dot(circle.p)) / finiteSqrt(circle.pp);
    r.k = -(gap * gap);
    r.singular_distance = T(0.0);
    return r;
  }
  const TwoAnglesPoint<T> pt = twoAnglesPoint(circle, q, sign);
  r.k = pt.k;
  r.b.cos = pt.cos_b;
  r.b.sin = pt.sin_b;
  r.b.angle = angleOf(r.b.sin, r.b.cos);
  r.a = angleAbout<T>(wa, pt.c, q);
  // Distances to the degeneracies, off the critical path of the solution.
  r.b.axis_distance = circle.axis_distance;
  r.singular_distance = pt.merging < r.a.axis_distance ? pt.merging : r.a.axis_distance;
  if (r.b.axis_distance < r.singular_distance) r.singular_distance = r.b.axis_distance;
  if (circle.parallel < r.singular_distance) r.singular_distance = circle.parallel;
  return r;
}

template <class T>
TwoAngles<T> twoAngles(const Vec3<T>& wa, const Vec3<T>& wb, const Vec3<T>& p, const Vec3<T>& q, int sign) {
  return twoAngles(twoAnglesCircle(wa, wb, p), q, sign);
}

// twoAngles(circle, q, sign).singular_distance without the angles.
template <class T>
T twoAnglesSingularDistance(const TwoAnglesCircle<T>& circle, const Vec3<T>& q, int sign) {
  if (circle.degenerate) return T(0.0);
  const Vec3<T>& wa = circle.wa;
  const TwoAnglesPoint<T> pt = twoAnglesPoint(circle, q, sign);
  const T a_distance = axisDistance(pt.c, q, Vec3<T>(pt.c - wa * wa.dot(pt.c)), Vec3<T>(q - wa * wa.dot(q)));
  T d = pt.merging < a_distance ? pt.merging : a_distance;
  if (circle.axis_distance < d) d = circle.axis_distance;
  if (circle.parallel < d) d = circle.parallel;
  return d;
}

}  // namespace hrik
