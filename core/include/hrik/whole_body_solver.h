#pragma once
// Whole-body inverse kinematics with closed-form sub-chains (the source's
// "closed form subchains" variant): the optimisation variables are the
// active joints that belong to no arm (Justin's torso q1..q3) and one arm
// angle per arm. Every evaluation updates the passive joints, the torso
// frames and the arm base frames, then solves each arm in closed form, so
// both TCPs are reached exactly by construction; Levenberg-Marquardt
// (ceres::TinySolver, fixed sizes) only trades the criteria:
//   reach  heavily weighted, continuous: metres beyond an arm's reach, so LM
//          walks back from torso poses where a wrist cannot be reached;
//   c1     elbow preference: distance of each elbow to a point (optional);
//   c2     joint limits, variable ones evaluated at every iteration;
//   c3/c4  joint motion from the previous command, weighted more when the
//          TCP targets move little (no null-space drift when they stand still);
//   c5     singularity margins of the closed forms.
// The restart variant is WholeBodyOptions::restarts; the source's nonlinear
// baseline, for comparison, is NonlinearSolver (nonlinear_solver.h).
#include <ceres/tiny_solver.h>

#include <array>
#include <cstdint>

#include "hrik/arm_ik.h"
#include "hrik/srs_analysis.h"
#include "hrik/validity.h"

namespace hrik {

constexpr int kMaxBodyParameters = 8;  // torso joints + arm angles
constexpr int kMaxBodyResiduals = 2 * kMaxArms + 2 * kMaxJoints + 3 * kMaxArms;

struct WholeBodyOptions {
  int max_iterations = 4;                    // TinySolver iterations per solve
  int max_recovery_rounds = 5;               // more rounds of max_iterations while no valid point was found
  // The restart variant ("subchains-iterative"): while nothing valid was
  // found, restart from torso poses (the best one first, then random within
  // the limits), each arm placed by a complete arm-angle and branch search
  // at that torso, then LM. 0 = the plain variant. Deterministic: the random
  // torso poses come from `seed` afresh in every solve.
  int restarts = 0;
  std::uint64_t seed = 1;
  int restart_search_levels = 5;             // 2^levels arm-angle samples per arm and restart
  int restart_draws = 16;                    // random torso poses tried per restart for one that
                                             // keeps both wrists in reach (cheap: torso chain only)
  double difference_step = 1e-7;             // radians, forward differences
  double limit_margin = 15.0 * kPi / 180.0;  // c2 acts within this of a limit
  double singular_margin = 0.26;             // c5 below this singularity distance
  double weight_reach = 1e4;                 // per metre beyond reach_margin inside the reach
  double reach_margin = 1e-4;                // metres: aim this far inside, so no criterion's pull
                                             // can hold an iterate just outside
  double weight_beyond_limit = 100.0;        // c2, per radian beyond a limit (steep: LM walks back)
  double weight_limits = 1.0;                // c2
  double weight_motion = 0.05;               // c3, per radian
  double weight_motion_still = 0.5;          // c4: extra motion weight when the targets stand still
  double still_scale = 0.01;                 // c4: TCP motion (m, rad) at which the extra weight halves
  double weight_singular = 0.1;              // c5
  double weight_elbow = 0.0;                 // c1 (needs elbow_points)
  std::array<Eigen::Vector3d, kMaxArms> elbow_points{};  // c1 targets, root frame
  ValidityTolerances tolerances;
};

enum class BodyStatus : std::uint8_t {
  kSolved,           // valid: every active TCP within tolerance, every joint within limits
  kNoValidSolution,  // not valid at the end; q is the last iterate (finite)
  kInvalidInput,     // non-finite values or a non-orthonormal rotation
};

inline const char* toString(BodyStatus s) {
  switch (s) {
    case BodyStatus::kSolved: return "solved";
    case BodyStatus::kNoValidSolution: return "no-valid-solution";
    case BodyStatus::kInvalidInput: return "invalid-input";
  }
  return "?";
}

struct WholeBodyResult {
  JointVector<double> q{};
  BodyStatus status = BodyStatus::kInvalidInput;
  int iterations = 0;
  int restarts = 0;  // restarts that ran
  ValidityReport report;
};

// What TinySolver sees: residuals of the optimisation variables, with a
// forward-difference Jacobian that re-solves only the arm an arm angle moves.
class WholeBodyProblem {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = kMaxBodyResiduals, NUM_PARAMETERS = kMaxBodyParameters };

  bool operator()(const double* x, double* r, double* jacobian) const;

  // Set up per solve by WholeBodySolver.
  const Model* model = nullptr;
  const WholeBodyOptions* options = nullptr;
  int num_torso = 0;                                   // torso variables, then one arm angle per arm
  std::array<int, kMaxBodyParameters> torso_joint{};   // joint index of each torso variable
  std::array<const Pose<double>*, kMaxArms> target{};  // nullptr: arm inactive (holds its joints)
  std::array<ArmBranch, kMaxArms> branch{};
  JointVector<double> reference{};                     // previous command (c3/c4), all joints
  std::array<bool, kMaxJoints> solved_by_arm{};        // joint written by an active arm's closed form
  double motion_weight = 0;                            // c3 + c4 for this solve
  JointVector<double> held{};                          // the initial configuration, passive recoupled
  std::array<int, kMaxLinks> torso_links{};            // links the arm bases need, in order
  int num_torso_links = 0;
  // The joint vector of the point last evaluated (not a perturbation), the
  // cache of that evaluation, and frame scratch.
  mutable JointVector<double> q{};
  mutable bool cached = false;
  mutable std::array<double, NUM_PARAMETERS> cached_x{};
  mutable std::array<double, NUM_RESIDUALS> cached_r{};
  mutable LinkFrames<double> frames;
  // The best point evaluated so far, by (every active TCP reached, every
  // joint within its limits, cost): what solve() returns, so a step that
  // trades reach or limits for the other criteria is never handed out.
  struct Best {
    bool any = false, reached = false, within = false;
    double cost = 0;
    std::array<double, NUM_PARAMETERS> x{};
    JointVector<double> q{};
  };
  mutable Best best;

 private:
  // Returns whether every active arm reached its TCP.
  bool evaluate(const double* x, double* r, JointVector<double>& q_out) const;
  void consider(const double* x, const double* r, bool reached) const;
  void armResiduals(int a, const ArmSolution<double>& s, const Pose<double>& base, JointVector<double>& qv,
                    double* r) const;
  int armAngleIndex(int a) const { return num_torso + a; }
};

class WholeBodySolver {
 public:
  // Fails (valid() false) for models this solver does not cover: more than
  // kMaxBodyParameters variables. Construct once; solve() allocates nothing.
  WholeBodySolver(const Model& model, const WholeBodyOptions& options = WholeBodyOptions());
  WholeBodySolver(const WholeBodySolver&) = delete;
  WholeBodySolver& operator=(const WholeBodySolver&) = delete;

  bool valid() const { return valid_; }
  // Budget of the next solves (a target message may ask for one), at most
  // the configured one: max_iterations > 0 and restarts >= 0 lower the
  // configured LM iterations and restarts; -1 (or 0 iterations) restores them.
  void setBudget(int max_iterations, int restarts);
  int numVariables() const { return problem_.num_torso + model_.num_arms; }

  // targets[a]: arm a's TCP target in the root frame, or nullptr to hold that
  // arm. q_init: the initial configuration (all joints); q_previous: the last
  // command (c3/c4; q_init if null); previous_targets: the targets the last
  // command answered (c4; none if null).
  const WholeBodyResult& solve(const Pose<double>* const* targets, const double* q_init,
                               const double* q_previous = nullptr,
                               const Pose<double>* const* previous_targets = nullptr);

 private:
  // Whether at torso pose q every active arm's wrist is within its reach and
  // the passive joints within their limits (the cheap test before a restart).
  bool torsoCanReach(const JointVector<double>& torso_pose, const Pose<double>* const* targets);
  // One restart from torso pose q (arms searched there); true if LM ran.
  bool restartFrom(const JointVector<double>& torso_pose, const Pose<double>* const* targets, WholeBodyResult& r);

  const Model& model_;
  WholeBodyOptions options_;
  const WholeBodyOptions configured_;
  bool valid_ = false;
  WholeBodyProblem problem_;
  ceres::TinySolver<WholeBodyProblem> lm_;
  WholeBodyResult result_;
};

}  // namespace hrik
