#pragma once
// Scalar helpers that work for double and for ceres::Jet alike. Core code is
// templated on the scalar so that forward-mode automatic differentiation runs
// through the closed forms; these keep value and derivative finite.
#include <cmath>

namespace hrik {

// The plain value of a scalar: x itself for double, x.a for a ceres::Jet.
inline double valueOf(double x) { return x; }
template <class J>
auto valueOf(const J& x) -> decltype(x.a) { return x.a; }

// max(x, lo) whose derivative is that of x above lo and 0 below: never inf.
template <class T>
T atLeast(const T& x, double lo) { return x < lo ? T(lo) : x; }

template <class T>
T clampTo(const T& x, double lo, double hi) {
  return x < lo ? T(lo) : (x > hi ? T(hi) : x);
}

// Square root with a finite slope: sqrt(max(x, kSqrtFloor)). The floor is so
// small that the value error (1e-12) is far below the 1e-9 accuracy goal,
// yet the slope stays bounded (<= 5e11) at and beyond the boundary x = 0,
// where a clamped sqrt would give 0 * inf = NaN in a Jacobian.
constexpr double kSqrtFloor = 1e-24;
template <class T>
T finiteSqrt(const T& x) {
  using std::sqrt;
  return sqrt(atLeast(x, kSqrtFloor));
}

inline bool isFinite(double x) { return std::isfinite(x); }
template <class J>
auto isFinite(const J& x) -> decltype(x.v.allFinite()) {
  return std::isfinite(x.a) && x.v.allFinite();
}

constexpr double kPi = 3.14159265358979323846;

// Angle wrapped to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace hrik
