#include "hrik/srs/arm_search.h"

#include <algorithm>

namespace hrik {

namespace {

// One joint moved by a whole turn where that brings it inside; true if it
// is then within (a NaN never is).
bool fitJointToLimits(double& q, double lower, double upper) {
  if (q < lower && q + 2.0 * kPi <= upper) q += 2.0 * kPi;
  if (q > upper && q - 2.0 * kPi >= lower) q -= 2.0 * kPi;
  return q >= lower && q <= upper;
}

}  // namespace

bool fitArmToLimits(ArmSolution<double>& s, const ArmLimits& limits) {
  if (!reachesTarget(s.status)) return false;
  for (int k = 0; k < kArmJoints; ++k)
    if (!fitJointToLimits(s.q[k], limits.lower[k], limits.upper[k])) return false;
  return true;
}

unsigned armLimitViolations(ArmSolution<double>& s, const ArmLimits& limits) {
  if (!reachesTarget(s.status)) return ~0u;
  unsigned mask = 0;
  for (int k = 0; k < kArmJoints; ++k) {
    double& q = s.q[k];
    if (fitJointToLimits(q, limits.lower[k], limits.upper[k])) continue;
    mask |= (q > limits.upper[k] ? 2u : q < limits.lower[k] ? 1u : 3u) << (2 * k);
  }
  return mask;
}

int bitReversed(int j, int levels) {
  int r = 0;
  for (int b = 0; b < levels; ++b) r |= ((j >> b) & 1) << (levels - 1 - b);
  return r;
}

ElbowChoices elbowChoices(const SrsGeometry& g, const ArmTarget<double>& t, const ArmLimits& limits,
                          int preferred_elbow) {
  ElbowChoices c{{preferred_elbow, -preferred_elbow}, {}, {}};
  for (int e = 0; e < 2; ++e) {
    c.stage[e] = solveElbow(g, t, c.sign[e]);
    c.within[e] = c.stage[e].q4 >= limits.lower[3] && c.stage[e].q4 <= limits.upper[3];
  }
  return c;
}

namespace {

// firstWithinLimits with the shoulder stage of each sign from shoulderOf(sign).
template <class ShoulderOf>
bool firstFitting(const SrsGeometry& g, const ArmTarget<double>& t, const ElbowStage<double>& elbow,
                  const ShoulderOf& shoulderOf, ArmBranch preferred, const ArmLimits& limits,
                  ArmSolution<double>& out, int* shoulder_sign, int* wrist_sign) {
  for (const int sh_sign : {preferred.shoulder, -preferred.shoulder}) {
    const ShoulderStage<double> sh = shoulderOf(sh_sign);
    bool shoulder_ok = sh.k >= -ArmSolveOptions().feasibility_tolerance;
    for (int k = 0; k < 3; ++k) shoulder_ok = shoulder_ok && sh.q[k] >= limits.lower[k] && sh.q[k] <= limits.upper[k];
    if (!shoulder_ok) continue;
    for (const int w_sign : {preferred.wrist, -preferred.wrist}) {
      assembleArmSolution(g, t, elbow, sh, w_sign, ArmSolveOptions(), out);
      if (!fitArmToLimits(out, limits)) continue;
      *shoulder_sign = sh_sign;
      *wrist_sign = w_sign;
      return true;
    }
  }
  return false;
}

}  // namespace

bool firstWithinLimits(const SrsGeometry& g, const ArmTarget<double>& t, const ElbowStage<double>& elbow,
                       ArmAlgorithm algorithm, double value, ArmBranch preferred, const ArmLimits& limits,
                       ArmSolution<double>& out, int* shoulder_sign, int* wrist_sign) {
  const auto shoulderOf = [&](int sign) { return solveShoulder(g, t, elbow, algorithm, value, sign); };
  return firstFitting(g, t, elbow, shoulderOf, preferred, limits, out, shoulder_sign, wrist_sign);
}

ArmSearchResult searchArmAngle(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                               const ArmLimits& limits, double psi0, ArmBranch preferred, int levels,
                               const Deadline* deadline) {
  ArmSearchResult out;
  levels = std::clamp(levels, 0, 16);
  // The stages the target alone fixes, once (prepareArmAngleTarget), and at
  // each sample one shoulder rotation per elbow for both shoulder signs.
  const ArmAngleTarget<double> at = prepareArmAngleTarget(g, base, target);
  const ArmTarget<double>& t = at.target;
  if (t.reach_excess > ArmSolveOptions().reach_tolerance) return out;  // no arm angle helps
  const ElbowChoices elbows = elbowChoices(g, t, limits, preferred.elbow);
  if (!elbows.within[0] && !elbows.within[1]) return out;
  for (int j = 0; j < (1 << levels); ++j) {
    if (j >= kSearchUncutSamples && j % kSearchDeadlineStride == 0 && deadline != nullptr && deadline->passed()) break;
    const double value = wrapAngle(psi0 + 2.0 * kPi * bitReversed(j, levels) / (1 << levels));
    ++out.samples;
    for (int e = 0; e < 2; ++e) {
      if (!elbows.within[e]) continue;
      const int i = armAngleElbowIndex(elbows.sign[e]);
      const ElbowFrame<double>& ef = at.elbow_frame[i];
      const Mat3<double> rotation = shoulderRotation(at.frame, ef, value);
      const auto shoulderOf = [&](int sign) {
        return shoulderAtRotation(g, rotation, at.frame.distance, ef.stretched, sign);
      };
      int sh_sign, w_sign;
      if (!firstFitting(g, t, at.elbow[i], shoulderOf, preferred, limits, out.solution, &sh_sign, &w_sign)) continue;
      out.found = true;
      out.psi = value;
      out.branch = ArmBranch{sh_sign, elbows.sign[e], w_sign};
      return out;
    }
  }
  return out;
}

}  // namespace hrik
