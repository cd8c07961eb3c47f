// The closed forms' atan2 agrees with libm's to 1e-15 rad everywhere,
// including the reduction boundaries, the axes and the quadrant edges.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hrik/math/fast_atan2.h"

namespace hrik {
namespace {

TEST(FastAtan2, MatchesLibmOnRandomPoints) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), scale(-30.0, 30.0);
  double worst = 0.0;
  for (int i = 0; i < 2000000; ++i) {
    const double a = angle(rng), r = std::pow(10.0, scale(rng) / 10.0);
    const double y = r * std::sin(a), x = r * std::cos(a);
    worst = std::max(worst, std::abs(fastAtan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 1e-15);
}

TEST(FastAtan2, MatchesLibmAtBoundariesAndEdges) {
  const double eps = std::numeric_limits<double>::epsilon();
  for (double t : {0.0, 1e-300, 1e-20, 0.198912367379658, 0.41421356237309503, 0.6681786379192989, 1.0}) {
    for (double d : {-4 * eps, 0.0, 4 * eps}) {
      const double tt = std::max(0.0, t * (1.0 + d));
      for (double sx : {1.0, -1.0})
        for (double sy : {1.0, -1.0}) {
          EXPECT_NEAR(fastAtan2(sy * tt, sx * 1.0), std::atan2(sy * tt, sx * 1.0), 1e-15) << t;
          EXPECT_NEAR(fastAtan2(sy * 1.0, sx * tt), std::atan2(sy * 1.0, sx * tt), 1e-15) << t;
        }
    }
  }
}

TEST(FastAtan2, SpecialValuesFollowLibm) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(fastAtan2(0.0, 0.0), std::atan2(0.0, 0.0));
  EXPECT_EQ(fastAtan2(1.0, inf), std::atan2(1.0, inf));
  EXPECT_EQ(fastAtan2(inf, -1.0), std::atan2(inf, -1.0));
  EXPECT_TRUE(std::isnan(fastAtan2(std::nan(""), 1.0)));
  EXPECT_TRUE(std::isnan(fastAtan2(1.0, std::nan(""))));
}

}  // namespace
}  // namespace hrik
