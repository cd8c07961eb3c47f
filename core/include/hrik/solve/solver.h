#pragma once
// One entry point for every model: picks the single-arm solver (ArmIkSolver)
// for a model that is one S-R-S arm and nothing else (lwr, iiwa14) and the
// whole-body solver for everything else (Justin), with the variant chosen by
// SolverSettings. No I/O: the loader's SolverConfig (solver_config.h) reads
// these settings from YAML. Construct once; solve() allocates nothing and is
// deterministic (the same inputs give bit-identical outputs, whatever came
// before).
#include <cstdint>
#include <optional>
#include <string_view>

#include "hrik/solve/arm_ik.h"
#include "hrik/solve/nonlinear_solver.h"
#include "hrik/solve/budget.h"
#include "hrik/solve/continuity.h"
#include "hrik/solve/result.h"
#include "hrik/solve/status.h"
#include "hrik/solve/whole_body_solver.h"

namespace hrik {

// The whole-body algorithm. A new variant is one enumerator, one row of
// kSolverVariants and one case in Solver.
enum class SolverVariant : std::uint8_t {
  kSubchains,           // closed-form sub-chains under LM, no restarts (real time)
  kSubchainsIterative,  // the same plus restarts from random torso poses (planning, reachability)
  kNonlinear,           // the baseline: LM over every joint, TCPs as residuals (comparison only)
};

struct SolverVariantName {
  SolverVariant variant;
  const char* name;  // as written in configuration files
};
inline constexpr SolverVariantName kSolverVariants[] = {
    {SolverVariant::kSubchains, "subchains"},
    {SolverVariant::kSubchainsIterative, "subchains-iterative"},
    {SolverVariant::kNonlinear, "nonlinear"},
};

const char* toString(SolverVariant v);
// False if name is not one of kSolverVariants.
bool solverVariantFromName(std::string_view name, SolverVariant* out);

// Restarts of subchains-iterative unless configured (what the count buys and
// costs: docs/benchmarks.md).
constexpr int kDefaultIterativeRestarts = 1000;

WholeBodyOptions defaultWholeBodySettings();  // WholeBodyOptions with restarts = kDefaultIterativeRestarts

struct SolverSettings {
  SolverVariant variant = SolverVariant::kSubchains;
  Criteria criteria;  // weights and margins of the criteria, for whichever solver runs
  Continuity continuity;  // tracking: the step bound of every joint per solve
  // whole_body.restarts: every solve of subchains-iterative; subchains only
  // restarts to acquire (SolveBudget::acquire), never while tracking.
  WholeBodyOptions whole_body = defaultWholeBodySettings();
  ArmIkOptions arm;  // single-arm mode
  NonlinearOptions nonlinear;  // the nonlinear variant (any model)
};

class Solver {
 public:
  // model must outlive the solver. Builds the one solver the model and the
  // variant need. valid() is false for a model without arms or one that
  // solver does not cover.
  explicit Solver(const Model& model, const SolverSettings& settings = SolverSettings());
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  bool valid() const { return valid_; }
  bool singleArm() const { return single_arm_; }
  const SolverSettings& settings() const { return settings_; }
  const Model& model() const { return model_; }
  // Budget of the next solves, for the solver in use (each one's setBudget:
  // LM iterations everywhere, restarts in the whole body's restart variant).
  void setBudget(const SolveBudget& budget);

  // targets[a]: arm a's TCP target in the root frame (a indexes model.arms),
  // or nullptr to hold that arm's joints. q_init: the initial configuration,
  // all joints (passive ones are recoupled). q_previous: the last command,
  // the reference of the motion criteria (q_init if null); previous_targets:
  // the targets that command answered (c4; none if null). Given q_previous,
  // the solve tracks it: every joint within its step bound of q_previous
  // (settings.continuity), or kReconfiguration if no valid solution within
  // the bound was found; q_init is then where the caller expects the
  // solution (q_previous plus its last step, say, as the daemon's IK task
  // passes): at a singular crossing, where the path's continuation and the
  // bounce back are both about a step away, the branch nearer q_init is
  // taken. Without q_previous, a cold solve: nothing bounds the step.
  const SolveResult& solve(const Pose<double>* const* targets, const double* q_init,
                           const double* q_previous = nullptr,
                           const Pose<double>* const* previous_targets = nullptr);

 private:
  void solveSingleArm(const Pose<double>* const* targets, const double* q_init, const double* q_previous,
                      const Pose<double>* const* previous_targets);

  const Model& model_;
  SolverSettings settings_;
  bool single_arm_ = false;
  bool valid_ = false;
  // Exactly one is built: the nonlinear variant on any model, else the
  // single-arm solver for a model that is one arm, else the whole body.
  std::optional<ArmIkSolver> arm_;
  std::optional<WholeBodySolver> body_;
  std::optional<NonlinearSolver> nonlinear_;
  SolveResult result_;
};

}  // namespace hrik
