#pragma once
// c5 while tracking: the arm's shoulder and wrist tilts (sines: the two
// singularity measures the arm angle changes), each on its own, so the
// elbow's (fixed by the target) cannot mask them. Each acts below its floor,
// linear with slope weight / tilt_margin. In the single arm the floor is
// the lesser of tilt_margin and the last command's own tilt (tiltFloors): a
// solve so resists taking the arm nearer a shoulder or wrist singularity
// than the last command was, where the branch would have to flip, and never
// pushes it away from one: next to a singularity the joints beside it turn
// fast for a small change of arm angle, so pushing away takes a self-motion
// that leaves the step bound, while the path itself may pass close by at
// its own, slow joint speeds. The whole body's floor is the margin itself,
// and it adds the elbow's bend (kBodyTilts).
#include <array>
#include <cmath>

#include "hrik/criteria/criteria.h"
#include "hrik/criteria/penalty.h"
#include "hrik/srs/analysis.h"

namespace hrik {

constexpr std::array<ArmSingularity, 2> kTilts = {ArmSingularity::kShoulder, ArmSingularity::kWrist};
using TiltFloors = std::array<double, kTilts.size()>;

// The whole body's tilts add the elbow's bend from straight (its sine): there
// the torso moves the shoulder against the wrist, so it can keep the elbow
// bent, and an elbow driven straight must bounce back (its angle turns like
// the square root of the reach left) or flip. In the single arm the target
// fixes the elbow, and no arm angle changes it.
constexpr std::array<ArmSingularity, 3> kBodyTilts = {ArmSingularity::kShoulder, ArmSingularity::kWrist,
                                                      ArmSingularity::kElbow};

// The floors of an arm whose last command had the joints q (kArmJoints).
inline TiltFloors tiltFloors(const SrsGeometry& g, const double* q, const Criteria& c) {
  double cq[kArmJoints], sq[kArmJoints];
  for (int k = 0; k < kArmJoints; ++k) cq[k] = std::cos(q[k]), sq[k] = std::sin(q[k]);
  const ArmBranch b = branchOf(g, ArmAlgorithm::kArmAngle, q);  // the tilts are the same on every branch
  TiltFloors f;
  for (std::size_t i = 0; i < kTilts.size(); ++i)
    f[i] = std::min(c.tilt_margin, armAngleSingularityMeasure(g, cq, sq, b, kTilts[i]));
  return f;
}

// One tilt's penalty below its floor: weight_tilt in the single arm,
// weight_tilt_body in the whole body.
enum class TiltWeight : bool { kArm, kWholeBody };
template <class T>
HRIK_INLINE Penalty<T> tiltPenalty(const T& measure, double floor, const Criteria& c, TiltWeight which) {
  const double w = which == TiltWeight::kArm ? c.weight_tilt : c.weight_tilt_body;
  if (!(measure < floor) || w <= 0.0) return {};
  return {T(w * (floor - measure) / c.tilt_margin), T(-w / c.tilt_margin), true};
}

}  // namespace hrik
