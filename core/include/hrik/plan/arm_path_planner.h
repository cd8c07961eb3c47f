#pragma once
// Planning one arm along a whole target path known ahead (a trajectory, not
// a stream): every target's solutions on a grid of arm angles, all eight
// branches, within the joint limits; the joint path through them that first
// has the fewest steps beyond the step bound (hrik/solve/continuity.h,
// flagged reconfigurations), then the least sum of squared steps (each
// joint's step over its bound). A shortest path over the whole path, so a
// choice early on is made for what comes seconds later: where a solver
// that sees one target at a time walks into a dead end next to a singular
// alignment, the plan was on the arm angle that passes there long before.
// Next to a singular alignment the grid is refined, so that neighbouring
// nodes of a branch lie within half a step bound of each other in the
// joints. Then passes over the plan move each planned arm angle toward the
// configuration midway between its neighbours (the grid's quantisation
// would otherwise show as steps that change from one period to the next:
// accelerations the interpolator cannot follow), kept only where that stays
// within the limits and the bound.
//
// Contract:
// - The model's arm is an S-R-S arm; its base pose and any joint not in the
//   arm come from q_context (or, per target, from a given path of those
//   joints), passive joints coupled, which the plan does not move.
// - Every target of a planned configuration is reached exactly (the closed
//   form), within the joint limits: the static ones, and a variable one
//   checked at the configuration itself (the placing joints with the arm's
//   planned).
// - A target that is not a valid pose (isValidTarget), or that no grid
//   point reaches within the limits, is held: the plan repeats the
//   configuration before it (counted as unreachable), or, before any
//   configuration, the start (or the first planned one, without a start).
// - plan() allocates nothing and throws nothing: the planner's storage is
//   made once, for at most max_targets targets (4 bytes per target and
//   node: 180 MB for 2000 targets, 20 s at 100 Hz, at the defaults). Its time grows with
//   targets x arm angles (seconds for 2000 targets, docs/tracking.md): a
//   planning step before a motion, not a real-time one.
#include <array>
#include <cstdint>
#include <vector>

#include "hrik/math/pose.h"
#include "hrik/model/model.h"
#include "hrik/solve/continuity.h"
#include "hrik/srs/arm_search.h"
#include "hrik/srs/closed_form.h"

namespace hrik {

using ArmJoints = std::array<double, kArmJoints>;

struct ArmPathPlanOptions {
  // Arm angles per target, spread evenly over the whole circle.
  int arm_angles = 720;
  // Where two neighbouring arm angles of a branch are further apart in the
  // joints than half a step bound (next to a singular alignment, a joint
  // turns by up to pi over an arm-angle interval as narrow as the tilt), arm
  // angles are added between them by bisection, up to this many per target
  // and refinement_depth halvings of the spacing.
  int refined_arm_angles = 16384;
  int refinement_depth = 16;
  // Passes that move each planned arm angle toward the configuration midway
  // between its neighbours (0: the grid's own configurations).
  int smoothing_passes = 20;
};

struct ArmPathPlanResult {
  int flagged = 0;      // steps beyond the bound (from the start too, if there is one)
  int unreachable = 0;  // targets held: no grid point reaches them within the limits
  double largest_step = 0.0;  // the largest step over its bound (largestStep's measure)
  // Targets whose refinement ran out of refined_arm_angles with neighbours
  // still to split: some branch next to a singular alignment (or a limit) is
  // sampled more coarsely than it asks for.
  int refinement_saturated = 0;
};

class ArmPathPlanner {
 public:
  // A plan's cost up to a node: its flagged steps first, then its squared
  // steps (each over its bound).
  struct PlanCost {
    int flagged = 0;
    double squares = 0.0;
    bool operator<(const PlanCost& o) const { return flagged != o.flagged ? flagged < o.flagged : squares < o.squares; }
  };

  ArmPathPlanner(int max_targets, const ArmPathPlanOptions& options = ArmPathPlanOptions());

  // Plans arm `arm` of m through targets[0..n) (the arm's TCP poses) into
  // out[0..n), one configuration of the arm's seven joints per target. With
  // start_from_context, the first configuration is a step from q_context's
  // arm joints (flagged if beyond the bound); without, the plan starts
  // wherever suits the rest of the path. The joints that are not the arm's
  // (a torso's) place it: q_path's row t for target t (n rows of num_joints,
  // the arm's own columns ignored: the torso's path, planned by other
  // means), or q_context's for every target if q_path is null. n at most
  // max_targets: a larger n, or an arm the model does not have, plans
  // nothing (out unwritten) and returns unreachable = n; a step bound that is
  // not positive holds every target at the start.
  ArmPathPlanResult plan(const Model& m, int arm, const Continuity& c, const double* q_context,
                         bool start_from_context, const Pose<double>* targets, int n, ArmJoints* out,
                         const double* q_path = nullptr);

  // Whether some node of the plan's grid (its refinement included) reaches
  // target within the limits, the arm placed by q_place's other joints
  // (passive ones coupled): the test plan() holds a target by, stopping at
  // the first node that passes. Allocates nothing.
  bool reaches(const Model& m, int arm, const Continuity& c, const double* q_place, const Pose<double>& target) const;

  int maxTargets() const { return max_targets_; }

 private:
  // One target's grid: the even arm angles' nodes (id = index * 8 + branch),
  // then the added ones (id = arm_angles * 8 + their order).
  struct Layer {
    std::vector<ArmJoints> q;  // per node
    std::vector<char> valid;   // reaches the target within the limits
    int num_nodes = 0;
    // The valid nodes ordered by the cell of joints 1 and 7 (Setting::cellKey),
    // with their cells, joints and least cost of a plan up to them.
    std::vector<int> order;
    std::vector<std::int64_t> key, order_key;
    std::vector<ArmJoints> sorted_q;
    std::vector<PlanCost> cost;
    int num_valid = 0;
    int best = -1;           // the position in order of the least cost
    bool saturated = false;  // the refinement used up the target's added nodes
  };
  struct Setting;
  Setting setting(const Model& m, int arm, const Continuity& c, const double* q_context, bool* bounded) const;
  template <class Visit>
  bool forEachNode(const Setting& s, const ArmAngleTarget<double>& at, Visit&& visit, bool* cut = nullptr) const;
  void solveLayer(const Setting& s, const Pose<double>& target, Layer& layer) const;
  bool solveNode(const Setting& s, const Pose<double>& target, int node, double* psi, int* branch, ArmJoints& q) const;
  void connect(const Setting& s, const Layer& from, Layer& to, std::int32_t* parent) const;
  void smooth(const Setting& s, const Pose<double>* targets, int n, const ArmJoints* start, ArmJoints* out);

  ArmPathPlanOptions options_;
  int max_targets_;
  int grid_nodes_;  // arm_angles * 8
  int nodes_;       // per target at most: grid_nodes_ + refined_arm_angles
  Layer layers_[2];
  std::vector<std::int32_t> parent_;  // per target and node: the node of the previous planned target, or -1
  std::vector<std::int32_t> chosen_;  // per target: the planned node, or -1 (held)
  std::vector<double> psi_;           // per target: the planned arm angle and branch
  std::vector<std::int8_t> branch_;
};

}  // namespace hrik
