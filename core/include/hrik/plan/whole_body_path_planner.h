#pragma once
// Planning a whole robot along a target path known ahead: the joints that
// place the arms (a torso) first, then each arm along them
// (hrik/plan/arm_path_planner.h).
//
// - The placing joints: the path streamed through the solver, each solve
//   warm from the last (q_init the motion continued, the step bound of
//   q_previous); where a solve finds no continuation within the bound, a
//   second solver that weighs motion more looks for the nearest; after a
//   hold, LM from where the stream stood, then an acquisition. Where that
//   stream holds or flags a step, its placing joints are blended across the
//   gap between kept rows so that every arm still reaches every target with
//   its elbow within the bound (hrik/plan/placement_blend.h), then smoothed
//   (hrik/plan/placement_smoothing.h): a stream's per-solve trade is jitter
//   the arms would follow. A model without placing joints (one arm) keeps
//   them at q_start.
// - Each arm: planned along the whole path on those placing joints (fewest
//   steps beyond the bound, then the least squared steps, every branch).
// - Where a step is still beyond the bound: the rest of the path placed
//   another way (streamed again from the plan's row before the step, where
//   the arms stand where the plan put them; or, around the step, the blended
//   placement not smoothed, next to a singular alignment the arms may pass
//   only where the stream's own torso put them), planned again, and kept if
//   that costs less.
//
// Contract:
// - targets: n rows of the model's arms, row t's arm a at
//   targets[t * num_arms + a] (an arm's TCP pose in the root frame).
// - out: n rows of num_joints, passive joints coupled. Every arm's joints
//   reach their target exactly within the limits, or repeat the row before
//   (that arm's target held: counted in held).
// - q_start: where the robot stands. With start_from_q the first row is a
//   step from it (flagged if beyond the bound); without, the plan starts
//   wherever suits the path, q_start only the stream's first guess.
// - plan() allocates nothing and throws nothing; storage for max_targets
//   targets is made at construction (the arm planner's, 4 bytes per target
//   and node, dominates). Tens of seconds for 2000 targets on Justin (each
//   retry plans the rest of the path again): a planning step before a
//   motion, not a real-time one.
#include <vector>

#include "hrik/model/model.h"
#include "hrik/plan/arm_path_planner.h"
#include "hrik/plan/placement_blend.h"
#include "hrik/solve/solver.h"

namespace hrik {

struct WholeBodyPathPlanOptions {
  ArmPathPlanOptions arm;
  PlacementBlendOptions placement;
  // Passes that move each row's placing joints toward the midpoint of its
  // neighbours (hrik/plan/placement_smoothing.h), after the blends.
  int placement_smoothing_passes = 20;
  // Restarts of an acquisition (the first target without a start, and the
  // first after a hold) in the stream that places the arms.
  int acquisition_restarts = 50;
  // Where a solve of that stream finds no continuation within the bound, a
  // second one with this weight of the tracking motion (criteria
  // weight_tracking_motion, per step bound) looks for the nearest.
  double nearest_motion_weight = 10.0;
  // Where the plan still has a step beyond the bound, other placements of
  // the rest of the path tried (streamed again from the planned row before
  // it; around it, the blended placement not smoothed), each kept where the
  // rest then costs less: for at most this many such steps.
  int retries = 2;
  // Targets on either side of such a step where the placement not smoothed is tried.
  int unsmoothed_window = 300;
};

struct WholeBodyPathPlanResult {
  int flagged = 0;            // rows whose step from the row before (from the start too, if given) is beyond the bound
  double largest_step = 0.0;  // the largest step over its bound (largestStep's measure)
  int held = 0;               // arm targets held, over every arm
  // The first placement's (a retry's stream and blends are not counted):
  int stream_held = 0;             // targets its stream found no valid solution for
  PlacementBlendResult placement;  // its gaps, and how many a blend bridged
  // The arm planner's, over every arm: of the first plan, plus those of the
  // retries kept (a kept retry's suffix is counted again).
  int refinement_saturated = 0;
  int retries = 0;       // other placements of the rest of the path tried, each planned again
  int retries_kept = 0;  // of those, kept (fewer steps beyond the bound, or as many and fewer held)
};

class WholeBodyPathPlanner {
 public:
  // model must outlive the planner; settings as for Solver (their
  // continuity is the step bound of the plan); options taken within range
  // (negative counts as 0, windows of at most 2^20 targets).
  WholeBodyPathPlanner(const Model& model, const SolverSettings& settings, int max_targets,
                       const WholeBodyPathPlanOptions& options = WholeBodyPathPlanOptions());

  // n at most maxTargets(), else nothing is planned (out unwritten) and every
  // arm target counts as held.
  WholeBodyPathPlanResult plan(const double* q_start, bool start_from_q, const Pose<double>* targets, int n,
                               double* out);

  int maxTargets() const { return max_targets_; }
  const Model& model() const { return model_; }

 private:
  struct SuffixCost {
    int flagged = 0, held = 0;
    double largest_step = 0.0;
    bool operator<(const SuffixCost& o) const { return flagged != o.flagged ? flagged < o.flagged : held < o.held; }
  };
  int streamPlacement(int t0, const double* last_row, const double* last_step, bool tracking,
                      const Pose<double>* targets, int n);
  bool continues(const Pose<double>* targets, int t, const double* row, const double* row_before) const;
  PlacementBlendResult placeSuffix(int t0, const double* anchor, const Pose<double>* targets, int n);
  int planArmsSuffix(int t0, const double* from, bool from_row, const Pose<double>* targets, int n, double* out);
  SuffixCost costOf(int t0, const double* before, const Pose<double>* targets, int n, const double* out) const;

  const Model& model_;
  WholeBodyPathPlanOptions options_;
  int max_targets_;
  bool has_placing_ = false;
  Solver solver_;
  Solver nearest_;  // solver_'s settings, motion weighing more
  ArmPathPlanner arms_;
  std::vector<double> rows_;          // n x num_joints: the placing joints' path (the stream's, blended)
  std::vector<char> kept_;            // per target: the stream's row is a solution within the bound
  std::vector<double> unsmoothed_;    // rows_ as blended, before the smoothing
  std::vector<double> saved_rows_, saved_unsmoothed_, saved_out_;  // a suffix before another placement is tried
  std::vector<char> saved_kept_;
  std::vector<Pose<double>> arm_targets_;
  std::vector<ArmJoints> arm_out_;
};

}  // namespace hrik
