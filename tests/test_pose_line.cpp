// The tools' number tokens (pose_line.h, every target file's numbers): the
// whole token is the number, or it is refused with a reason, a NUL inside
// it too (strtod would stop there and read a shorter number).
#include <gtest/gtest.h>

#include <string>

#include "pose_line.h"

namespace hrik::tools {
namespace {

TEST(NumberToken, TheWholeTokenIsTheNumber) {
  double v = 0;
  std::string error;
  EXPECT_TRUE(parseNumberToken("0.25", &v, &error));
  EXPECT_EQ(v, 0.25);
  for (const std::string bad : {std::string("0.2x"), std::string("0.2\0" "07", 6), std::string("1\0", 2),
                                std::string(""), std::string("nan"), std::string("1e999")}) {
    error.clear();
    EXPECT_FALSE(parseNumberToken(bad, &v, &error)) << "token of " << bad.size() << " bytes";
    EXPECT_FALSE(error.empty());
  }
}

}  // namespace
}  // namespace hrik::tools
