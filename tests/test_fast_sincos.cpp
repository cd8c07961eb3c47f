// The kinematics' sin and cos agree with libm's to 2.3e-16 (about one unit
// in the last place of a value near 1) over the joint range and far beyond,
// keep the relative precision of tiny angles, and hand inf and NaN to libm.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>
#include <limits>
#include <random>

#include "hrik/math/fast_sincos.h"

namespace hrik {
namespace {

double worstError(double range, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(-range, range);
  double worst = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double v = x(rng);
    const SinCos f = fastSinCos(v);
    worst = std::max({worst, std::abs(f.sin - std::sin(v)), std::abs(f.cos - std::cos(v))});
  }
  return worst;
}

TEST(FastSinCos, MatchesLibmOverJointRangesAndBeyond) {
  EXPECT_LT(worstError(2.0 * M_PI, 2000000, 1), 2.3e-16);
  EXPECT_LT(worstError(100.0, 1000000, 2), 2.3e-16);
  EXPECT_LT(worstError(1e5, 1000000, 3), 2.3e-16);  // the reduction's whole range
}

TEST(FastSinCos, MatchesLibmAtQuadrantEdges) {
  const double eps = std::numeric_limits<double>::epsilon();
  for (int k = -64; k <= 64; ++k)
    for (const double edge : {k * M_PI_2, k * M_PI_2 + M_PI_4})
      for (const double d : {-4 * eps, 0.0, 4 * eps}) {
        const double v = edge * (1.0 + d) + d;
        const SinCos f = fastSinCos(v);
        EXPECT_NEAR(f.sin, std::sin(v), 2.3e-16) << v;
        EXPECT_NEAR(f.cos, std::cos(v), 2.3e-16) << v;
      }
}

TEST(FastSinCos, TinyAnglesKeepTheirRelativePrecision) {
  for (double v = 1e-300; v < 1e-2; v *= 3.7)
    for (const double s : {1.0, -1.0}) {
      const SinCos f = fastSinCos(s * v);
      EXPECT_NEAR(f.sin / std::sin(s * v), 1.0, 2.3e-16) << s * v;
      EXPECT_EQ(f.cos, std::cos(s * v)) << s * v;
    }
}

TEST(FastSinCos, LargeAndSpecialValuesAreLibms) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const double v : {1e5, -3e7, 1e300}) {
    EXPECT_EQ(fastSinCos(v).sin, std::sin(v));
    EXPECT_EQ(fastSinCos(v).cos, std::cos(v));
  }
  EXPECT_TRUE(std::isnan(fastSinCos(inf).sin));
  EXPECT_TRUE(std::isnan(fastSinCos(-inf).cos));
  EXPECT_TRUE(std::isnan(fastSinCos(std::nan("")).sin));
}

TEST(FastSinCos, JetsCarryTheExactDerivatives) {
  using J = ceres::Jet<double, 2>;
  J x(0.7, 0);
  x.v(1) = 3.0;
  J s, c;
  sinCos(x, s, c);
  EXPECT_NEAR(s.a, std::sin(0.7), 2.3e-16);
  EXPECT_NEAR(c.a, std::cos(0.7), 2.3e-16);
  EXPECT_NEAR(s.v(0), std::cos(0.7), 2.3e-16);
  EXPECT_NEAR(s.v(1), 3.0 * std::cos(0.7), 1e-15);
  EXPECT_NEAR(c.v(0), -std::sin(0.7), 2.3e-16);
  EXPECT_NEAR(c.v(1), -3.0 * std::sin(0.7), 1e-15);
}

}  // namespace
}  // namespace hrik
