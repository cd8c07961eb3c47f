#pragma once
// sin and cos together for the kinematics: every link frame, every closed
// form's fixed angle and every motion residual needs one, and libm's calls
// cost as much as the arithmetic around them (docs/architecture.md). This
// one is inline and branch-free for |x| < 1e5 and
// within 2.3e-16 of libm there (tested over millions of points); beyond that,
// and for inf or NaN, it is libm.
//
// Method: k = nearest integer to x / (pi/2); r = x - k pi/2 with pi/2 split
// in a 33-bit head (k * head is exact) and a tail; the classic minimax
// polynomials on |r| <= pi/4 (Sun's fdlibm kernels, error below 2^-58), the
// cosine's 1 - r^2/2 with its rounding error added back; then the quadrant
// k mod 4 picks and signs the pair.
#include <cmath>
#include <cstdint>

#include "hrik/math/inline.h"

namespace hrik {

struct SinCos {
  double sin, cos;
};

HRIK_INLINE SinCos fastSinCos(double x) {
  if (!(std::abs(x) < 1e5)) return {std::sin(x), std::cos(x)};  // also inf and NaN
  // Round to nearest by the 1.5 * 2^52 shift: exact for |x * 2/pi| < 2^51
  // and independent of the compiler's choice of rounding instructions.
  constexpr double kShift = 6755399441055744.0;
  const double k = (x * 0.63661977236758134308 + kShift) - kShift;
  constexpr double kHalfPiHead = 1.57079632673412561417e+00;  // 33 significant bits
  constexpr double kHalfPiTail = 6.07710050650619224932e-11;  // pi/2 - head
  const double r = (x - k * kHalfPiHead) - k * kHalfPiTail;
  const double z = r * r;
  const double s = r + r * z *
                           (-1.66666666666666324348e-01 +
                            z * (8.33333333332248946124e-03 +
                                 z * (-1.98412698298579493134e-04 +
                                      z * (2.75573137070700676789e-06 +
                                           z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
  const double tail = z * z *
                      (4.16666666666666019037e-02 +
                       z * (-1.38888888888741095749e-03 +
                            z * (2.48015872894767294178e-05 +
                                 z * (-2.75573143513906633035e-07 +
                                      z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  const double half = 0.5 * z, w = 1.0 - half;
  const double c = w + (((1.0 - w) - half) + tail);
  const int quadrant = static_cast<int>(static_cast<std::int64_t>(k) & 3);
  const double sin_r = (quadrant & 1) ? c : s, cos_r = (quadrant & 1) ? s : c;
  return {(quadrant & 2) ? -sin_r : sin_r, ((quadrant + 1) & 2) ? -cos_r : cos_r};
}

// For any scalar of the kinematics: the fast pair for double; for a
// ceres::Jet (value .a, derivatives .v) the fast values with the exact
// derivatives cos x dx and -sin x dx.
HRIK_INLINE void sinCos(double x, double& s, double& c) {
  const SinCos v = fastSinCos(x);
  s = v.sin, c = v.cos;
}
template <class J>
void sinCos(const J& x, J& s, J& c) {
  const SinCos v = fastSinCos(x.a);
  s.a = v.sin, s.v = v.cos * x.v;
  c.a = v.cos, c.v = -v.sin * x.v;
}

}  // namespace hrik
