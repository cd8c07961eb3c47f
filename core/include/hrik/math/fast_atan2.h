#pragma once
// atan2 for the closed forms: absolute error below 1e-15 rad (tested against
// libm over millions of points), for the six atan2 calls that end every
// closed-form branch (docs/architecture.md: what it saves).
// Method: fold to t = min/max in [0, 1], reduce by the nearest of
// tan(0), tan(pi/8), tan(pi/4) to |u| <= tan(pi/16), then an odd polynomial
// (degree 7 in u^2, Chebyshev-fitted, error 2e-17) and unfold.
#include <algorithm>
#include <cmath>

#include "hrik/math/inline.h"

namespace hrik {

HRIK_INLINE double fastAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double num = std::min(ax, ay), den = std::max(ax, ay);
  // 0, inf, NaN, and magnitudes where den + tan * num could overflow or lose
  // precision in subnormals: libm's conventions and accuracy.
  if (!(den > 0x1p-1000 && den < 0x1p1000) || ax != ax || ay != ay) return std::atan2(y, x);
  // Branch-free on purpose: the closed forms feed it angles in all octants,
  // and mispredicted branches cost more than the arithmetic.
  const int k = (num >= 0.198912367379658 * den) + (num >= 0.6681786379192989 * den);
  constexpr double kTan[3] = {0.0, 0.41421356237309503, 1.0};
  constexpr double kAngle[3] = {0.0, 0.39269908169872414, 0.7853981633974483};
  const double u = (num - kTan[k] * den) / (den + kTan[k] * num);  // tan(atan(t) - k pi/8)
  const double z = u * u;
  // Estrin's scheme: half the dependent multiply-adds of Horner's.
  const double z2 = z * z, z4 = z2 * z2;
  const double p01 = -0.3333333333333333 + 0.1999999999999729 * z;
  const double p23 = -0.1428571428427355 + 0.11111110818998077 * z;
  const double p45 = -0.0909087995193466 + 0.07690724472468718 * z;
  const double p67 = -0.06618732486766733 + 0.05115745967981171 * z;
  const double p = (p01 + z2 * p23) + z4 * (p45 + z2 * p67);
  double a = kAngle[k] + (u + u * z * p);
  a = ay > ax ? 1.5707963267948966 - a : a;
  a = x < 0.0 ? 3.141592653589793 - a : a;
  return std::copysign(a, y);
}

// atan2 for any scalar of the closed forms: the fast one for double; for a
// ceres::Jet (anything with a value .a and derivatives .v) the fast value
// with the exact derivative (x dy - y dx) / (x^2 + y^2).
HRIK_INLINE double angleOf(double y, double x) { return fastAtan2(y, x); }
template <class J>
J angleOf(const J& y, const J& x) {
  J r;
  r.a = fastAtan2(y.a, x.a);
  const double n = x.a * x.a + y.a * y.a;
  r.v = n > 0.0 ? decltype(r.v)((x.a * y.v - y.a * x.v) / n) : decltype(r.v)(0.0 * x.v);
  return r;
}

}  // namespace hrik
