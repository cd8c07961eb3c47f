#include "hrik/srs/arm_continuation.h"

#include <algorithm>
#include <cmath>

#include "hrik/criteria/joint_limits.h"
#include "hrik/math/fast_sincos.h"
#include "hrik/solve/continuity.h"
#include "hrik/srs/analysis.h"

namespace hrik {

double armStep(const ArmSolution<double>& s, const ArmContinuation& c) {
  double worst = 0;
  for (int k = 0; k < kArmJoints; ++k) {
    const double d = std::abs(s.q[k] - c.reference[k]) * c.inv_step_bound[k];
    if (d > worst || std::isnan(d)) worst = d;  // a NaN step stays: never within a bound
  }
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
  const ArmAngleTarget<double> at = prepareArmAngleTarget(g, base, target);
  double best = 1e300;
  for (int fs = 0; fs <= int(flip_s); ++fs)
    for (int fe = 0; fe <= int(flip_e); ++fe)
      for (int fw = 0; fw <= int(flip_w); ++fw)
        for (int half_turn = 0; half_turn <= fe; ++half_turn) {
          const ArmBranch b{fs ? -own.shoulder : own.shoulder, fe ? -own.elbow : own.elbow,
                            fw ? -own.wrist : own.wrist};
          const double p = wrapAngle(psi0 + half_turn * kPi);
          const ArmSolution<double> s = solveArmAtAngle(g, at, p, b);
          if (!reachesTarget(s.status)) continue;
          const double d = armStep(s, expected);
          if (d < best) best = d, psi = p, branch = b;
        }
}

double nearestArmSolution(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                          const ArmLimits& limits, const ArmContinuation& c, const ArmLocalSearch& search,
                          double& psi, ArmBranch& branch, ArmSolution<double>& out, const Deadline* deadline) {
  const auto stop = [&] { return deadline != nullptr && deadline->passed(); };
  const double psi0 = psi;
  // Every sample below solves this one target.
  const ArmAngleTarget<double> at = prepareArmAngleTarget(g, base, target);
  double best = 1e300;
  out.status = ArmStatus::kOutOfReach;  // until a sample is kept
  // The best sample of each branch, over the whole scan and next to each
  // place where a crossing continues.
  struct BranchBest {
    double psi = 0.0, step = 1e300;
  };
  using BranchBests = std::array<BranchBest, kNumArmBranches>;
  BranchBests anywhere;
  const auto keep = [&](double p, int b, const ArmSolution<double>& s, double d, BranchBests* near) {
    if (d < best) best = d, psi = p, branch = ArmBranch::fromIndex(b), out = s;
    if (d < anywhere[b].step) anywhere[b] = {p, d};
    if (near && d < (*near)[b].step) (*near)[b] = {p, d};
  };
  std::array<ArmSolution<double>, kNumArmBranches> all;
  // Every branch (the closed forms share their stages), or only_branch's.
  auto scan = [&](double centre, int count, double spacing, int only_branch, BranchBests* near) {
    for (int i = -count; i <= count; ++i) {
      const double p = wrapAngle(centre + spacing * i);
      if (only_branch >= 0) {
        ArmSolution<double> s = solveArmAtAngle(g, at, p, ArmBranch::fromIndex(only_branch));
        if (fitArmToLimits(s, limits)) keep(p, only_branch, s, armStep(s, c), near);
        continue;
      }
      solveArmAtAngleAllBranches(g, at, p, all);
      for (int b = 0; b < kNumArmBranches; ++b) {
        ArmSolution<double>& s = all[b];
        if (fitArmToLimits(s, limits)) keep(p, b, s, armStep(s, c), near);
      }
    }
  };
  const int n = std::max(1, search.samples), fine = std::max(1, search.fine_samples);
  const double h = search.window / n, hf = h / fine;
  scan(psi0, n, h, -1, nullptr);  // whatever the deadline: something to return
  if (stop()) return best;
  scan(psi0 + kPi, n, h, -1, nullptr);
  // Finer, on every branch, next to where a crossing continues: psi0 and
  // psi0 + pi (an elbow crossing turns the arm angle by pi) and, next to a
  // shoulder singularity, arm angles 0 and pi (where the elbow meets axis
  // 1's line, so where the shoulder's crossing lies whatever psi0 is); then
  // around each promising branch's best.
  constexpr int kMaxCrossings = 4;
  std::array<double, kMaxCrossings> crossing{psi0, psi0 + kPi, 0.0, kPi};
  const int num_crossings = std::abs(branchMargins(g, c.reference.data()).shoulder) < kFlipZone ? 4 : 2;
  std::array<BranchBests, kMaxCrossings> near;
  for (int i = 0; i < num_crossings; ++i) {
    if (stop()) return best;
    scan(crossing[i], fine, hf, -1, &near[i]);
  }
  const BranchBests coarse = anywhere;
  for (int b = 0; b < kNumArmBranches; ++b) {
    if (coarse[b].step >= 4.0 * std::max(best, 0.25)) continue;
    if (stop()) return best;
    scan(coarse[b].psi, fine, hf, b, nullptr);
  }
  if (withinStepBound(best) || search.polish_iterations <= 0) return best;
  // None within the bound yet. Next to a shoulder or wrist singularity a
  // joint turns by up to pi over an arm-angle interval as narrow as the
  // tilt, far below the fine spacing: golden-section searches within one
  // fine spacing of those samples find where each branch's step is least.
  // They minimise the step with the joints' differences wrapped, so that a
  // joint beyond its limits or a whole turn away does not hide the way down;
  // each point is kept by its step within the limits.
  const auto solutionAt = [&](double p, int b, ArmSolution<double>& s) {
    s = solveArmAtAngle(g, at, wrapAngle(p), ArmBranch::fromIndex(b));
    return reachesTarget(s.status);
  };
  const auto wrappedStepAt = [&](double p, int b) {
    ArmSolution<double> s;
    if (!solutionAt(p, b, s)) return 1e300;
    double worst = 0.0;
    for (int k = 0; k < kArmJoints; ++k)
      worst = std::max(worst, std::abs(wrapAngle(s.q[k] - c.reference[k])) * c.inv_step_bound[k]);
    if (fitArmToLimits(s, limits)) keep(wrapAngle(p), b, s, armStep(s, c), nullptr);
    return worst;
  };
  // A polish can only beat the best found so far if some point between its
  // samples steps less. Between two samples one fine spacing apart a roll
  // joint (1, 3, 5, 7) turns monotonically: next to a singularity it takes a
  // fast turn of up to pi (a turn beyond kMonotoneTurn is never bounded), and
  // elsewhere it curves by far less than kCurve radians. So its least
  // wrapped step there is 0 if it passes the reference and its nearer end's
  // otherwise, less kCurve. A tilt joint (2, 6: about the tilt itself, which
  // the arm angle turns no faster than itself on an orthogonal shoulder or
  // wrist) may dip to a minimum between them: allowed a whole spacing. The
  // largest of those over the joints bounds the step from below.
  const auto leastStepBetween = [&](const ArmSolution<double>& a, const ArmSolution<double>& z) {
    constexpr double kMonotoneTurn = 0.5 * kPi, kCurve = 1e-4;
    double bound = 0.0;
    for (int k = 0; k < kArmJoints; ++k) {
      const double da = wrapAngle(a.q[k] - c.reference[k]), dz = wrapAngle(z.q[k] - c.reference[k]);
      const double turn = wrapAngle(z.q[k] - a.q[k]);
      if (std::abs(turn) > kMonotoneTurn) return 0.0;  // may be a singular turn: no bound
      const bool passes = (da <= 0.0) != (da + turn < 0.0);
      const double slack = k == 1 || k == 5 ? hf : kCurve;
      if (!passes) bound = std::max(bound, std::max(0.0, std::min(std::abs(da), std::abs(dz)) - slack) * c.inv_step_bound[k]);
    }
    return bound;
  };
  const auto mayImprove = [&](int b, double centre) {
    if (!search.prune_polishes) return true;
    ArmSolution<double> lo, mid, hi;
    if (!solutionAt(centre - hf, b, lo) || !solutionAt(centre, b, mid) || !solutionAt(centre + hf, b, hi)) return true;
    // A sample on a singularity itself has its roll joints split by a
    // convention, off the branch's continuous path: it bounds nothing.
    constexpr double kOnSingularity = 1e-9;
    if (std::min({lo.singularity_distance, mid.singularity_distance, hi.singularity_distance}) < kOnSingularity) return true;
    return std::min(leastStepBetween(lo, mid), leastStepBetween(mid, hi)) < best;
  };
  constexpr double kInvPhi = 0.6180339887498949;
  const auto polish = [&](int b, double centre) {
    if (!mayImprove(b, centre)) return;
    double lo = centre - hf, hi = centre + hf;
    double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
    double f1 = wrappedStepAt(x1, b), f2 = wrappedStepAt(x2, b);
    for (int i = 0; i < search.polish_iterations; ++i) {
      if (f1 <= f2) {
        hi = x2, x2 = x1, f2 = f1;
        x1 = hi - kInvPhi * (hi - lo), f1 = wrappedStepAt(x1, b);
      } else {
        lo = x1, x1 = x2, f1 = f2;
        x2 = lo + kInvPhi * (hi - lo), f2 = wrappedStepAt(x2, b);
      }
    }
  };
  // Each branch's best of the scans, taken before any polish (a polish that
  // is skipped must leave every later one as it would have been), polished
  // unless it is a crossing's place, polished already: the same interval
  // again would find nothing new.
  const BranchBests scanned = anywhere;
  for (int b = 0; b < kNumArmBranches; ++b) {
    bool best_polished = false;
    for (int i = 0; i < num_crossings; ++i) {
      if (near[i][b].step >= 1e300) continue;
      if (stop()) return best;
      polish(b, near[i][b].psi);
      best_polished = best_polished || near[i][b].psi == scanned[b].psi;
    }
    if (coarse[b].step < 4.0 * std::max(best, 0.25) && !best_polished) {
      if (stop()) return best;
      polish(b, scanned[b].psi);
    }
  }
  return best;
}

namespace {

// Putting a joint back inside its limit along the arm angle: at most this
// many Newton steps, each at most this far (radians of arm angle; a joint
// just beyond its limit needs far less).
constexpr int kBackInsideRounds = 3;
constexpr double kBackInsideReach = 0.05;
constexpr double kBackInsideDifference = 1e-7;  // radians of arm angle, for the slope

}  // namespace

bool armBackInsideLimits(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                         const ArmLimits& limits, const ArmContinuation& c, ArmBranch branch, double& psi,
                         ArmSolution<double>& s) {
  auto solveAt = [&](double p) { return solveArm(g, base, target, ArmAlgorithm::kArmAngle, p, branch); };
  // The gap of joint k to its nearer limit, a whole turn away where that is nearer inside.
  auto gapOf = [&](const ArmSolution<double>& at, int k) {
    double gap = limitGap(at.q[k], limits.lower[k], limits.upper[k]);
    for (const double turn : {2.0 * kPi, -2.0 * kPi})
      gap = std::max(gap, limitGap(at.q[k] + turn, limits.lower[k], limits.upper[k]));
    return gap;
  };
  double p = psi;
  ArmSolution<double> at = s;
  for (int round = 0; round < kBackInsideRounds; ++round) {
    int worst = -1;
    double worst_gap = 0.0;
    for (int k = 0; k < kArmJoints; ++k) {
      const double gap = gapOf(at, k);
      if (gap < worst_gap) worst = k, worst_gap = gap;
    }
    if (worst < 0) break;
    // A Newton step of the arm angle that puts that joint kLimitInside inside.
    const ArmSolution<double> ahead = solveAt(p + kBackInsideDifference);
    if (!reachesTarget(ahead.status)) return false;
    const double slope = (gapOf(ahead, worst) - worst_gap) / kBackInsideDifference;
    const double move = (kLimitInside - worst_gap) / slope;
    if (!std::isfinite(move) || std::abs(move) > kBackInsideReach) return false;
    p = wrapAngle(p + move);
    at = solveAt(p);
    if (!reachesTarget(at.status)) return false;
  }
  if (!fitArmToLimits(at, limits) || !withinStepBound(armStep(at, c))) return false;
  s = at, psi = p;
  return true;
}

double rollHeldSolution(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                        const ArmLimits& limits, const ArmContinuation& c, const ArmRollHold& hold,
                        double& psi, ArmBranch& branch, ArmSolution<double>& out) {
  const BranchMargins m = branchMargins(g, c.reference.data());
  const bool hold_1 = std::abs(m.shoulder) < hold.zone, hold_7 = std::abs(m.wrist) < hold.zone;
  double best = 1e300;
  const auto consider = [&](ArmSolution<double> s) {
    if (!reachesTarget(s.status) || !fitArmToLimits(s, limits)) return;
    const double step = armStep(s, c);
    if (step >= best) return;
    best = step, out = s;
  };
  if (!hold_1 && !hold_7) return best;
  const ArmAngleTarget<double> at = prepareArmAngleTarget(g, base, target);
  if (hold_1)
    for (int i = 0; i < kNumArmBranches; ++i) {
      const ArmBranch b = ArmBranch::fromIndex(i);
      const ElbowStage<double>& el = at.elbow[armAngleElbowIndex(b.elbow)];
      ArmSolution<double> s;
      assembleArmSolution(g, at.target, el,
                          solveShoulder(g, at.target, el, ArmAlgorithm::kFixedJoint1, c.reference[0], b.shoulder),
                          b.wrist, ArmSolveOptions(), s);
      consider(s);
    }
  if (hold_7) {
    const double q7 = c.reference[kArmJoints - 1];
    // The reference's own branch, and the signs a crossing next to it may
    // flip (the wrist's, the shoulder's next to its singularity too): a
    // branch beyond those is more than a step away.
    const ArmBranch own = branchOf(g, ArmAlgorithm::kArmAngle, c.reference.data());
    const bool flip_shoulder = std::abs(m.shoulder) < kFlipZone;
    for (int i = 0; i < 2 * (1 + int(flip_shoulder)); ++i) {
      const ArmBranch b{(i & 2) ? -own.shoulder : own.shoulder, own.elbow, (i & 1) ? -own.wrist : own.wrist};
      // Joint 7's miss at arm angle p (NaN where the target is out of reach).
      const auto miss = [&](double p, ArmSolution<double>& s) {
        s = solveArmAtAngle(g, at, p, b);
        return reachesTarget(s.status) ? wrapAngle(s.q[kArmJoints - 1] - q7) : NAN;
      };
      double p = psi;
      ArmSolution<double> s, ahead;
      for (int it = 0; it < hold.newton_iterations; ++it) {
        const double f = miss(p, s);
        if (!std::isfinite(f)) break;
        if (std::abs(f) < 1e-9) {
          consider(s);
          break;
        }
        constexpr double kDifference = 1e-6;
        const double slope = wrapAngle(miss(p + kDifference, ahead) - f) / kDifference;
        if (!std::isfinite(slope) || slope == 0.0) break;
        p += std::clamp(-f / slope, -0.1, 0.1);  // damped: stays by the start, where the path continues
      }
    }
  }
  if (best < 1e300) psi = armAngleOf(g, out.q.data()), branch = branchOf(g, ArmAlgorithm::kArmAngle, out.q.data());
  return best;
}

}  // namespace hrik
