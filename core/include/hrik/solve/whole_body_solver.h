#pragma once
// Whole-body inverse kinematics with closed-form sub-chains: the
// optimisation variables are the active joints that belong to no arm
// (Justin's torso q1..q3) and one arm angle per arm. Every evaluation
// updates the passive joints, the torso frames and the arm base frames, then
// solves each arm in closed form, so both TCPs are reached exactly by
// construction; Levenberg-Marquardt (ceres::TinySolver, fixed sizes) only
// trades the criteria (hrik/criteria/criteria.h): reach, c1 elbow points,
// c2 limits, c3/c4 motion, c5 singularities.
//
// A solve runs its stages in order (solve(), whole_body_solver.cpp):
//   1. LM from the initial configuration (its branches and arm angles);
//   2. recovery: more LM runs from the best point while nothing valid was found;
//   3. restarts (the restart variant, restarts.cpp): torso poses with every
//      arm placed by a complete search, then LM, while nothing valid was found.
// A target whose wrist no torso pose brings within reach (a conservative
// bound from the closed forms) is kOutOfReach before any of them.
// The nonlinear baseline, for comparison, is NonlinearSolver.
#include <ceres/tiny_solver.h>

#include <cstdint>

#include "hrik/criteria/criteria.h"
#include "hrik/model/validity.h"
#include "hrik/solve/budget.h"
#include "hrik/solve/continuity.h"
#include "hrik/srs/arm_continuation.h"
#include "hrik/solve/lm_function.h"
#include "hrik/solve/result.h"
#include "hrik/solve/whole_body_problem.h"

namespace hrik {

// How the restart variant picks its torso poses (restarts.cpp).
enum class RestartSearch : std::uint8_t {
  kFeasibleRegions,  // low-discrepancy draws carried into the reach and limit set by LM; branches rotated
  kUniform,          // uniform draws, rejected until one passes the reach test (the older search)
};

struct WholeBodyOptions {
  int max_iterations = 4;                    // TinySolver iterations per LM run
  int max_recovery_rounds = 5;               // more runs from the best point while no valid point was found
  int restoration_rounds = 3;                // continuing: constrained steps putting LM's point back into the limits
  // The stop rules besides the iteration count: LM stops when a step lowers
  // the cost (half the sum of squared residuals) by less than this, or moves
  // x by less than step_tolerance * |x|. The default's trade of criteria
  // against time is measured in docs/benchmarks.md.
  double cost_change_tolerance = 1e-4;
  double step_tolerance = 1e-6;
  // The restart variant ("subchains-iterative"): while nothing valid was
  // found, restart from torso poses (the best one first, then random within
  // the limits), each arm placed by a complete arm-angle and branch search
  // at that torso, then LM. 0 = the plain variant. Deterministic: the random
  // torso poses come from `seed` afresh in every solve.
  int restarts = 0;
  std::uint64_t seed = 1;
  int restart_search_levels = 5;             // 2^levels arm-angle samples per arm and restart
  RestartSearch restart_search = RestartSearch::kFeasibleRegions;
  int feasibility_iterations = 10;           // kFeasibleRegions: LM steps toward the reach and limit set
  int restart_draws = 16;                    // kUniform: random torso poses tried per restart for one that
                                             // keeps every wrist in reach (cheap: torso chain only)
  Derivatives derivatives = Derivatives::kImplicit;  // or kFiniteDifferences (comparison)
  double difference_step = 1e-7;             // radians, forward differences
  ArmLocalSearch local_search;               // tracking: each arm's search near its previous arm angle
  // An acquisition (a cold solve with SolveBudget::acquire): each arm with a
  // target, the torso as found, re-solved to its solution with the most room
  // to the joint limits among 2^levels arm angles, every branch
  // (hrik/srs/arm_acquisition.h), where that has more; 0: as found.
  int acquisition_levels = 8;
  // Where that start leaves less than a tenth of a range to a torso or arm
  // joint's limit, or an elbow bent by less than about 11 deg (startRoom,
  // hrik/solve/limit_room.h), up to this many other torso poses (the
  // restarts' sequence) with their arms at their roomiest too; the start
  // with the most room is taken (acquisition.cpp). 0: none; at most
  // kMaxAcquisitionTorsos.
  int acquisition_torsos = 8;
  ValidityTolerances tolerances;
};

constexpr int kMaxAcquisitionTorsos = 64;

class WholeBodySolver {
 public:
  // Fails (valid() false) for models this solver does not cover: more than
  // kMaxBodyParameters variables. Construct once; solve() allocates nothing.
  WholeBodySolver(const Model& model, const WholeBodyOptions& options = WholeBodyOptions(),
                  const Criteria& criteria = Criteria(), const Continuity& continuity = Continuity());
  WholeBodySolver(const WholeBodySolver&) = delete;
  WholeBodySolver& operator=(const WholeBodySolver&) = delete;

  bool valid() const { return valid_; }
  // Budget of the next solves (a target message may ask for one), within
  // the configured LM iterations per run and restarts.
  void setBudget(const SolveBudget& budget);
  int numVariables() const { return problem_.numVariables(); }
  // The fixed sizes TinySolver runs at for this model.
  int lmParameters() const { return use_small_ ? int(SmallLm::NUM_PARAMETERS) : int(LargeLm::NUM_PARAMETERS); }
  int lmResiduals() const { return use_small_ ? int(SmallLm::NUM_RESIDUALS) : int(LargeLm::NUM_RESIDUALS); }

  // targets[a]: arm a's TCP target in the root frame, or nullptr to hold that
  // arm. q_init: the initial configuration (all joints); q_previous: the last
  // command (c3/c4; q_init if null); previous_targets: the targets the last
  // command answered (c4; none if null). Given q_previous, the solve tracks
  // it: a result with a joint beyond its step bound of q_previous is
  // followed by a local search (the torso held, each arm's nearest solution
  // within the bound), and is kReconfiguration if that finds none.
  const SolveResult& solve(const Pose<double>* const* targets, const double* q_init,
                           const double* q_previous = nullptr,
                           const Pose<double>* const* previous_targets = nullptr);

 private:
  using Variables = Eigen::Matrix<double, kMaxBodyParameters, 1>;
  // The stages of solve(), in order.
  void recover(Variables& x, SolveResult& r);
  void restart(SolveResult& r);  // restarts.cpp
  // Tracking: the torso moved toward q_lm's within its step bound, or held
  // at q_previous's, each active arm at its closed form nearest q_previous's
  // on the branch q_init's arm continues to (continuation.cpp). True, with q,
  // if every arm has one within the bound and q is valid.
  bool continueLocally(const Pose<double>* const* targets, const double* q_init, const double* q_previous,
                       const double* q_lm, JointVector<double>& q) const;
  // An acquisition's result valid: where it starts (acquisition.cpp). Each
  // arm with a target at its roomiest solution, q's torso held, where that
  // has more room, and other torso poses where that start has little room
  // (startRoom, hrik/solve/limit_room.h).
  void acquisitionStart(const Pose<double>* const* targets, JointVector<double>& q);
  // q's torso held: each arm with a target moved to its roomiest solution
  // (where q's arms already reach their targets, `reached`: only where that
  // has more room than q's own); false if an arm's target has none.
  bool roomiestArms(const Pose<double>* const* targets, bool reached, JointVector<double>& q);
  // q's torso given: each arm's nearest solution within the bound into q.
  bool armsWithinBound(const Pose<double>* const* targets, const double* q_init, const double* q_previous,
                       JointVector<double>& q) const;
  // One LM run from x (counted into r.iterations). forget: the problem changed
  // since the last run (a new solve, other branches).
  void runLm(Variables& x, bool forget, SolveResult& r);

  const Model& model_;
  const WholeBodyOptions options_;
  const Continuity continuity_;
  int max_iterations_, restarts_;  // within options_, by the budget
  DeadlineWatch deadline_;  // the budget's, if any: no restart starts once passed
  bool acquire_ = false;    // the budget's
  bool pastDeadline() const { return deadline_.passed(); }
  bool valid_ = false;
  WholeBodyProblem problem_;
  LinkFrames<double> check_frames_;  // the final validity check's
  // Two arms on a small torso (Justin), and anything else.
  using SmallLm = LmFunction<WholeBodyProblem, kSmallBodyParameters, kSmallBodyResiduals>;
  using LargeLm = LmFunction<WholeBodyProblem, kMaxBodyParameters, kMaxBodyResiduals>;
  SmallLm small_;
  LargeLm large_;
  bool use_small_ = false;
  ceres::TinySolver<SmallLm> lm_small_;
  ceres::TinySolver<LargeLm> lm_large_;
  SolveResult result_;
  // The acquisition's other torso poses, and what bounds each one's room.
  struct TorsoCandidate {
    JointVector<double> q;
    double bound;
  };
  std::array<TorsoCandidate, kMaxAcquisitionTorsos> torso_candidates_{};
};

}  // namespace hrik
