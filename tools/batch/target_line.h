#pragma once
// One line of hrik_batch input (docs/batch.md): the arms' poses (the tools'
// pose-line parser, pose_line.h), then optionally `init` and one value per
// joint.
#include <array>
#include <string>

#include "pose_line.h"

namespace hrik::batch {

struct TargetLine {
  std::array<Pose<double>, kMaxArms> target{};
  std::array<bool, kMaxArms> active{};
  bool has_init = false;
  JointVector<double> q_init{};  // all joints, when has_init
};

using tools::isBlankOrComment;
using tools::kQuaternionTolerance;

// Parses a non-blank line. On failure returns false with a message saying
// what is wrong (without file or line: the caller knows those).
bool parseTargetLine(const Model& m, const std::string& line, TargetLine* out, std::string* error);

}  // namespace hrik::batch
