#pragma once
// Whole-body targets of the kinds a cold solve finds hardest, each from a
// valid configuration (within every limit, variable and passive ones too)
// drawn by rejection with some joints pinned near a singularity or a limit:
//   stretched-elbows      every arm's joint 4 within +-0.08 rad (both wrists near the edge of reach)
//   torso-near-limit      the third torso joint (Justin's q3) within 5 % of its range of a limit
//   variable-limit        each joint with a variable limit (Justin's q2) within 0.01 rad of it
//   singular-wrists       every arm's joint 6 within +-0.03 rad
//   singular-shoulders    every arm's joint 2 within +-0.03 rad, joints 1, 3, 5, 7 within 5 % of a limit
//   uniform               uniform over the valid configurations
//   out-of-reach          a uniform one's targets with one arm's wrist moved beyond the reach of
//                         every torso pose (hrik/model/reach_bound.h), by 1 to 50 cm
// Deterministic: the same model, kind and generator state give the same target.
#include <cstdint>
#include <string_view>

#include "hrik/workloads/configurations.h"
#include "hrik/workloads/targets.h"

namespace hrik::workloads {

enum class HardKind : std::uint8_t {
  kStretchedElbows,
  kTorsoNearLimit,
  kVariableLimit,
  kSingularWrists,
  kSingularShoulders,
  kUniform,
  kOutOfReach,
};
inline constexpr HardKind kHardKinds[] = {HardKind::kStretchedElbows, HardKind::kTorsoNearLimit,
                                          HardKind::kVariableLimit,   HardKind::kSingularWrists,
                                          HardKind::kSingularShoulders, HardKind::kUniform,
                                          HardKind::kOutOfReach};
const char* toString(HardKind k);
bool hardKindFromName(std::string_view name, HardKind* out);

struct HardTarget {
  TargetSet targets;
  JointVector<double> q{};  // the generating configuration (out-of-reach: before the move)
  bool reachable = true;    // false only for out-of-reach
};

// One target of kind k. Loops until a configuration of that kind is valid
// (every shipped model has them; a model without would loop).
HardTarget hardTarget(const Model& m, HardKind k, Random& rng);

}  // namespace hrik::workloads
