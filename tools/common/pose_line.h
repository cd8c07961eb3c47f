#pragma once
// The one parser of TCP poses written as text, for every tool that reads
// them (hrik_batch's target lines, hrik_target_sender's replay files): per
// arm of the model, in its arm order, `x y z qw qx qy qz` (metres in the
// root frame, a unit quaternion) or `-` for an inactive arm. Numbers are
// checked whole and finite, quaternions against kQuaternionTolerance.
// Start-up/tool code: allocates; no exceptions.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "hrik/model/kinematics.h"

namespace hrik::tools {

// Quaternions further than this from unit norm are rejected, not normalised.
constexpr double kQuaternionTolerance = 1e-6;

struct ArmPoses {
  std::array<Pose<double>, kMaxArms> pose{};
  std::array<bool, kMaxArms> active{};
};

// True for a line with nothing but blanks or a '#' comment.
bool isBlankOrComment(const std::string& line);
// The blank-separated words of a line, without a trailing '#' comment.
std::vector<std::string> lineTokens(const std::string& line);

// Reads the model's arms from tokens[*next], advancing *next past them. On
// failure returns false with a message saying what is wrong (without file or
// line: the caller knows those). "-" or "init" (a batch line's next field)
// among an arm's numbers is reported as missing numbers.
bool parseArmPoses(const Model& m, const std::vector<std::string>& tokens, std::size_t* next, ArmPoses* out,
                   std::string* error);

// One number token: "'abc' is not a number" / "is not a finite number".
bool parseNumberToken(const std::string& token, double* out, std::string* error);

}  // namespace hrik::tools
