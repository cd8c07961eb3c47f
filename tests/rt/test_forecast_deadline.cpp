// The IK task's deadline looks one stage ahead: on a clock the test sets,
// it says passed once one more stage as long as the longest so far would end
// past its end, and from the end on whatever the stages took.
#include <gtest/gtest.h>

#include "hrik_rt/forecast_deadline.h"

namespace hrik::rt {
namespace {

class SetClockDeadline final : public ForecastDeadline {
 public:
  std::int64_t now = 0;

 protected:
  std::int64_t nowNs() const override { return now; }
};

TEST(ForecastDeadline, PassesWhenTheLongestStageSoFarWouldEndPastTheEnd) {
  SetClockDeadline d;
  d.start(0, 1000);
  d.now = 100;  // the first stage took 100: 200 < 1000
  EXPECT_FALSE(d.passed());
  d.now = 300;  // 200 more: 500 < 1000
  EXPECT_FALSE(d.passed());
  d.now = 650;  // 350 more: 1000, the end itself
  EXPECT_TRUE(d.passed());
  // Shorter stages after it do not shorten the forecast.
  d.now = 660;
  EXPECT_TRUE(d.passed());
}

TEST(ForecastDeadline, AStartForgetsTheStagesBefore) {
  SetClockDeadline d;
  d.start(0, 1000);
  d.now = 900;  // one long stage
  EXPECT_TRUE(d.passed());
  d.start(2000, 3000);
  d.now = 2010;
  EXPECT_FALSE(d.passed()) << "the last solve's long stage still counted";
}

TEST(ForecastDeadline, AtAndAfterTheEndItHasPassedWhateverTheStagesTook) {
  SetClockDeadline d;
  d.start(0, 1000);
  for (std::int64_t t = 0; t <= 998; ++t) {  // stages of 1: the next ends by 999
    d.now = t;
    ASSERT_FALSE(d.passed()) << t;
  }
  d.now = 999;
  EXPECT_TRUE(d.passed()) << "a stage of 1 from 999 ends at the end";
  d.start(0, 1000);
  d.now = 1000;
  EXPECT_TRUE(d.passed());
  d.now = 5000;
  EXPECT_TRUE(d.passed());
}

}  // namespace
}  // namespace hrik::rt
