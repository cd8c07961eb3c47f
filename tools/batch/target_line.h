#pragma once
// One line of hrik_batch input (docs/batch.md): per arm in the model's arm
// order `x y z qw qx qy qz` or `-`, then optionally `init` and one value per
// joint.
#include <array>
#include <string>

#include "hrik/model/kinematics.h"

namespace hrik::batch {

struct TargetLine {
  std::array<Pose<double>, kMaxArms> target{};
  std::array<bool, kMaxArms> active{};
  bool has_init = false;
  JointVector<double> q_init{};  // all joints, when has_init
};

// Quaternions further than this from unit norm are rejected, not normalised.
constexpr double kQuaternionTolerance = 1e-6;

// True for a line with nothing but blanks or a '#' comment.
bool isBlankOrComment(const std::string& line);

// Parses a non-blank line. On failure returns false with a message saying
// what is wrong (without file or line: the caller knows those).
bool parseTargetLine(const Model& m, const std::string& line, TargetLine* out, std::string* error);

}  // namespace hrik::batch
