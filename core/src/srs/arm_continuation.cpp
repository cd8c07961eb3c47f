#include "hrik/srs/arm_continuation.h"

#include <algorithm>
#include <cmath>

#include "hrik/math/fast_sincos.h"
#include "hrik/srs/analysis.h"

namespace hrik {

double armStep(const ArmSolution<double>& s, const ArmContinuation& c) {
  double worst = 0;
  for (int k = 0; k < kArmJoints; ++k) worst = std::max(worst, std::abs(s.q[k] - c.reference[k]) * c.inv_step_bound[k]);
  return worst;
}

namespace {

// Within this of 0, a branch's sign may flip on the next step of a path.
constexpr double kFlipZone = 0.25;

// The quantities the branch signs are taken of (branchOf): the shoulder
// and wrist tilts (sines) and the elbow angle against its phase.
struct BranchMargins {
  double shoulder, elbow, wrist;
};
BranchMargins branchMargins(const SrsGeometry& g, const double* q) {
  const Eigen::Vector3d* w = g.axis;
  auto turn = [&](int i, const Eigen::Vector3d& v) {
    const SinCos a = fastSinCos(q[i]);
    return rotateVector<double>(g.axis[i], a.cos, a.sin, v);
  };
  return {turn(1, w[2]).dot(w[0].cross(w[1])), wrapAngle(q[3] - g.reach_phase), turn(5, w[6]).dot(w[4].cross(w[5]))};
}

}  // namespace

void seedNearReference(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                       const ArmContinuation& c, double& psi, ArmBranch& branch, const double* predicted) {
  ArmContinuation expected = c;
  if (predicted) std::copy(predicted, predicted + kArmJoints, expected.reference.begin());
  const BranchMargins m = branchMargins(g, c.reference.data());
  const bool flip_s = std::abs(m.shoulder) < kFlipZone, flip_e = std::abs(m.elbow) < kFlipZone,
             flip_w = std::abs(m.wrist) < kFlipZone;
  if (!flip_s && !flip_e && !flip_w) return;
  const double psi0 = psi;
  const ArmBranch own = branch;
  double best = 1e300;
  for (int fs = 0; fs <= int(flip_s); ++fs)
    for (int fe = 0; fe <= int(flip_e); ++fe)
      for (int fw = 0; fw <= int(flip_w); ++fw)
        for (int half_turn = 0; half_turn <= fe; ++half_turn) {
          const ArmBranch b{fs ? -own.shoulder : own.shoulder, fe ? -own.elbow : own.elbow,
                            fw ? -own.wrist : own.wrist};
          const double p = wrapAngle(psi0 + half_turn * kPi);
          const ArmSolution<double> s = solveArm(g, base, target, ArmAlgorithm::kArmAngle, p, b);
          if (!reachesTarget(s.status)) continue;
          const double d = armStep(s, expected);
          if (d < best) best = d, psi = p, branch = b;
        }
}

double nearestArmSolution(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                          const ArmLimits& limits, const ArmContinuation& c, const ArmLocalSearch& search,
                          double& psi, ArmBranch& branch, ArmSolution<double>& out) {
  const double psi0 = psi;
  double best = 1e300;
  out.status = ArmStatus::kOutOfReach;  // until a sample is kept
  std::array<ArmSolution<double>, kNumArmBranches> all;
  // Per branch, the best coarse sample; each is then rescanned finer (the
  // step changes fast near singularities).
  std::array<double, kNumArmBranches> coarse_psi{}, coarse_step;
  coarse_step.fill(1e300);
  const int n = std::max(1, search.samples);
  const double h = search.window / n;
  auto scan = [&](double centre, int count, double spacing, int only_branch) {
    for (int i = -count; i <= count; ++i) {
      const double p = wrapAngle(centre + spacing * i);
      solveArmAllBranches(g, base, target, ArmAlgorithm::kArmAngle, p, all);
      for (int b = 0; b < kNumArmBranches; ++b) {
        if (only_branch >= 0 && b != only_branch) continue;
        ArmSolution<double>& s = all[b];
        if (!fitArmToLimits(s, limits)) continue;
        const double d = armStep(s, c);
        if (d < best) best = d, psi = p, branch = ArmBranch::fromIndex(b), out = s;
        if (only_branch < 0 && d < coarse_step[b]) coarse_step[b] = d, coarse_psi[b] = p;
      }
    }
  };
  for (int half_turn = 0; half_turn < 2; ++half_turn) scan(psi0 + half_turn * kPi, n, h, -1);
  const int fine = std::max(1, search.fine_samples);
  for (int b = 0; b < kNumArmBranches; ++b)
    if (coarse_step[b] < 4.0 * std::max(best, 0.25)) scan(coarse_psi[b], fine, h / fine, b);
  return best;
}

}  // namespace hrik
