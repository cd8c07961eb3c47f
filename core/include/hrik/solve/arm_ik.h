#pragma once
// Inverse kinematics of one S-R-S arm, the rest of the robot held: the
// closed form reaches the TCP exactly for every arm angle, and a 1-variable
// Levenberg-Marquardt (ceres::TinySolver, forward-mode Jets through the
// closed form) moves the arm angle to trade the criteria (joint limits c2,
// joint motion c3, singularities c5) against each other. If the warm start
// does not give a valid solution, a complete search over the arm angle and
// all 8 branches, coarse to fine with early exit, finds one whenever the
// target is reachable within the joint limits (up to the sampling density).
// Tracking (a previous command given): the warm start continues the previous
// command's branch through singular crossings, c6 keeps every joint within
// its step bound, a joint LM left just beyond its limit is put back inside
// along the arm angle, and when that fails a local search near the previous arm
// angle, on every branch, finds the valid solution nearest the previous
// command before the complete search; a result beyond the bound is
// kReconfiguration.
// Fixed memory: construct once, then solve() allocates nothing.
#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <cmath>
#include <cstdint>

#include "hrik/criteria/criteria.h"
#include "hrik/criteria/joint_limits.h"
#include "hrik/criteria/motion.h"
#include "hrik/criteria/singularity.h"
#include "hrik/criteria/step.h"
#include "hrik/criteria/tilt.h"
#include "hrik/model/validity.h"
#include "hrik/solve/budget.h"
#include "hrik/solve/continuity.h"
#include "hrik/solve/derivatives.h"
#include "hrik/solve/lm_function.h"
#include "hrik/solve/result.h"
#include "hrik/srs/analysis.h"
#include "hrik/srs/arm_continuation.h"
#include "hrik/srs/arm_search.h"

namespace hrik {

struct ArmIkOptions {
  // LM iterations per solve (TinySolver counts the first evaluation as one).
  // Tracking continues the optimisation over successive cycles.
  int max_iterations = 3;
  Derivatives derivatives = Derivatives::kFiniteDifferences;  // faster here (docs/benchmarks.md)
  double difference_step = 1e-7;    // radians, for finite differences
  int search_levels = 8;            // complete search: up to 2^levels arm-angle samples
  ArmLocalSearch local_search;      // tracking: the search near the previous arm angle
  ArmRollHold roll_hold;            // tracking: next to a shoulder or wrist singularity, the way through
  // An acquisition (a cold solve with SolveBudget::acquire): the solution
  // with the most room to the joint limits among 2^levels arm angles, every
  // branch (hrik/srs/arm_acquisition.h), where it has more than the cold
  // solve's own; 0: the cold solve's own.
  int acquisition_levels = 8;
  ValidityTolerances tolerances;
};

// SolveResult (q: all joints, the other arms' and torso joints held; criteria:
// c2, c3 and c5; never restarts) and the arm's own details.
struct ArmIkResult : SolveResult {
  ArmBranch branch;
  double arm_angle = 0;
  int evaluations = 0;      // closed-form evaluations of the search (per arm angle, all branches)
  bool searched = false;    // the warm start failed and the complete search ran
};

// The residual vector of the arm angle, defined once:
//   c3 motion per joint | c2 limits per joint | c5 | c6 step per joint
struct ArmLayout {
  static constexpr int motion(int k) { return k; }
  static constexpr int limit(int k) { return kArmJoints + k; }
  static constexpr int singular() { return 2 * kArmJoints; }
  static constexpr int step(int k) { return singular() + 1 + k; }
  static constexpr int size() { return step(kArmJoints - 1) + 1; }
};

// The criteria as residuals of the arm angle, for TinySolver: c3 motion from
// the reference, c2 limits (flat beyond them: the search enforces them) and
// c5 of the closed form's singularity distance; while tracking, c3 per
// step bound, c6, and c5 of the shoulder and wrist tilts (step.h).
struct ArmAngleCriteria {
  const SrsGeometry* geometry = nullptr;
  const Criteria* criteria = nullptr;
  Pose<double> base, target;
  ArmBranch branch;
  ArmLimits limits;
  std::array<double, kArmJoints> reference{};
  std::array<double, kArmJoints> inv_step_bound{};  // tracking: 1 / each joint's step bound
  TiltFloors tilt_floor{};                           // tracking: the reference's (tilt.h)
  bool tracking = false;

  static constexpr int kResiduals = ArmLayout::size();

  template <class T>
  bool operator()(const T* psi, T* r) const {
    const ArmSolution<T> s = solveArm<T>(*geometry, base.cast<T>(), target.cast<T>(), ArmAlgorithm::kArmAngle,
                                         psi[0], branch);
    residualsOf(s, r);
    return true;
  }

  // The residuals of one closed-form solution (kResiduals values).
  template <class T>
  void residualsOf(const ArmSolution<T>& s, T* r) const {
    const Criteria& c = *criteria;
    for (int k = 0; k < kArmJoints; ++k) {
      const double motion_weight = tracking ? trackingMotionWeight(c, c.weight_motion, inv_step_bound[k]) : c.weight_motion;
      r[ArmLayout::motion(k)] = motionPenalty(s.q[k], reference[k], motion_weight).value;
      r[ArmLayout::limit(k)] =
          limitPenalty(limitGap(s.q[k], limits.lower[k], limits.upper[k]), c, BeyondLimit::kFlat).value;
      r[ArmLayout::step(k)] = tracking ? stepPenalty(s.q[k], reference[k], inv_step_bound[k], c.step_margin, c).value : T(0.0);
    }
    if (tracking) {
      T tilt = T(0.0);
      for (std::size_t i = 0; i < kTilts.size(); ++i)
        tilt += tiltPenalty(armAngleSingularityMeasure(*geometry, s.cos_q.data(), s.sin_q.data(), branch, kTilts[i]),
                            tilt_floor[i], c, TiltWeight::kArm)
                    .value;
      r[ArmLayout::singular()] = tilt;
    } else {
      r[ArmLayout::singular()] = singularityPenalty(s.singularity_distance, c).value;
    }
  }
  CriteriaValues valuesOf(const ArmSolution<double>& s) const;
};

// The same criteria with the slope by a forward difference (one closed form;
// the criteria are soft, so its 1e-8 relative error is harmless), for
// LmFunction: it evaluates each trial point once.
struct ArmAngleDifferences {
  const ArmAngleCriteria* criteria = nullptr;
  double step = 1e-7;
  bool residuals(const double* psi, double* r) const {
    (*criteria)(psi, r);
    return true;
  }
  void jacobian(const double* psi, const double* r, double* J, int /*rows*/) const {
    double plus[ArmAngleCriteria::kResiduals];
    const double up = psi[0] + step;
    (*criteria)(&up, plus);
    for (int i = 0; i < ArmAngleCriteria::kResiduals; ++i) J[i] = (plus[i] - r[i]) / step;
  }
};

class ArmIkSolver {
 public:
  // arm: an index into model.arms; an invalid one makes every solve return
  // kInvalidInput. search_levels is clamped to [0, 16].
  ArmIkSolver(const Model& model, int arm, const ArmIkOptions& options = ArmIkOptions(),
              const Criteria& criteria = Criteria(), const Continuity& continuity = Continuity());
  // Not copyable or movable: the LM functions point into this object.
  ArmIkSolver(const ArmIkSolver&) = delete;
  ArmIkSolver& operator=(const ArmIkSolver&) = delete;

  // target: the TCP frame in the root frame. q_init: the full joint vector
  // (the arm's joints are the initial guess; all others are held, passive
  // ones recoupled). Variable limits are evaluated at q_init for the search
  // and at the result for the final check: a table that depends on one of
  // this arm's own joints is only enforced by the final check.
  // q_previous (optional, all joints): the last command. Given, the solve
  // tracks it (the motion reference, the step bound, the local search; the
  // other joints are still taken from q_init); otherwise q_init is the
  // motion reference and nothing bounds the step. previous_target (optional):
  // the target q_previous answered; the same target again needs no tracking
  // criteria (they would creep the arm angle while nothing moves).
  const ArmIkResult& solve(const Pose<double>& target, const double* q_init, const double* q_previous = nullptr,
                           const Pose<double>* previous_target = nullptr);

  // Budget of the next solves: max_iterations lowers the LM iterations of the
  // warm start and of the polish; the deadline stops the tracking local
  // search and an acquisition's scan (each then returns what it found);
  // acquire makes a cold solve an acquisition (acquisition_levels). The
  // complete search runs when nothing valid was found: it is what reaches a
  // target from any guess (there are no restarts). Its first 256 arm angles
  // (the default search_levels' all) run whatever the deadline; beyond them
  // (search_levels above 8) it stops at the deadline (searchArmAngle).
  void setBudget(const SolveBudget& budget);

  const ArmIkOptions& options() const { return options_; }

 private:
  using AutoDiff = ceres::TinySolverAutoDiffFunction<ArmAngleCriteria, ArmAngleCriteria::kResiduals, 1>;
  using Numeric = LmFunction<ArmAngleDifferences, 1, ArmAngleCriteria::kResiduals>;

  // LM on the arm angle from psi on the criteria's branch; returns the arm joints.
  ArmSolution<double> refine(double& psi);
  // Reaches the target with every joint within its limits, after moving
  // each joint by a whole turn where that brings it inside.
  bool withinLimits(ArmSolution<double>& s) const;
  ArmContinuation continuation() const;
  // Tracking, when the warm start left the bound: the local search, then LM
  // from what it found. False if it found nothing within the limits.
  bool continueLocally(double& psi, ArmSolution<double>& best);
  // The warm start (LM from psi on the criteria's branch) into best and psi;
  // while the targets move next to a shoulder or wrist singularity, the
  // roll-held solution instead where it is within the bound and LM's result
  // is not, or is within roll_hold.agreement step bounds of it. True if the
  // result is within the limits (and, tracking, the bound).
  bool warmStart(bool tracking, double& psi, ArmSolution<double>& best);

  const Model& model_;
  const bool arm_valid_;
  const Arm& arm_;
  ArmIkOptions options_;
  Criteria weights_;
  Continuity continuity_;
  ArmAngleCriteria criteria_;
  ArmAngleDifferences differences_;
  AutoDiff autodiff_;
  Numeric numeric_;
  ceres::TinySolver<AutoDiff> lm_autodiff_;
  ceres::TinySolver<Numeric> lm_numeric_;
  ArmIkResult result_;
  LinkFrames<double> frames_;  // the arm base's forward kinematics and the validity checks
  DeadlineWatch deadline_;  // the budget's
  bool acquire_ = false;    // the budget's
};

}  // namespace hrik
