#include "hrik/plan/arm_path_planner.h"

#include <algorithm>
#include <cmath>

#include "hrik/model/kinematics.h"
#include "hrik/model/validity.h"
#include "hrik/srs/closed_form.h"

namespace hrik {

namespace {

// Neighbouring nodes of a branch further apart than this (the largest
// joint's difference over its bound) get a node between them.
constexpr double kRefinedSpacing = 0.5;

double squaredStep(const ArmJoints& a, const ArmJoints& b, const ArmJoints& inv_bound, double* largest) {
  double sum = 0.0, worst = 0.0;
  for (int k = 0; k < kArmJoints; ++k) {
    const double d = std::abs(a[k] - b[k]) * inv_bound[k];
    sum += d * d;
    worst = std::max(worst, d);
  }
  *largest = worst;
  return sum;
}

// Every joint within its bound (withinStepBound of the largest). Joints 1
// and 7 last: the candidates of connect() lie in their neighbouring cells.
bool withinBound(const ArmJoints& a, const ArmJoints& b, const ArmJoints& inv_bound) {
  constexpr int kOrder[kArmJoints] = {2, 4, 1, 5, 3, 0, 6};
  for (const int k : kOrder)
    if (!withinStepBound(std::abs(a[k] - b[k]) * inv_bound[k])) return false;
  return true;
}

// The largest joint's difference over its bound, each difference taken
// modulo a whole turn: the closed forms' spacing along a branch, where a
// joint fitted into its limits by a whole turn is no gap.
// (The closed form's joints lie within (-pi, pi], so one turn is enough.)
double spacingOf(const ArmJoints& a, const ArmJoints& b, const ArmJoints& inv_bound) {
  double worst = 0.0;
  for (int k = 0; k < kArmJoints; ++k) {
    double d = std::abs(a[k] - b[k]);
    if (d > kPi) d = std::abs(d - 2.0 * kPi);
    worst = std::max(worst, d * inv_bound[k]);
  }
  return worst;
}

}  // namespace

struct ArmPathPlanner::Setting {
  const Model* m;
  const Arm* arm;
  Pose<double> base;
  ArmLimits limits;
  ArmJoints inv_bound;
  JointVector<double> context;  // the joints that place the arm (its own ignored)
  double spacing;
  int arm_angles;
  const double* path = nullptr;  // per target, num_joints each, or null: context for every target

  // The setting of target t: the arm's base and context where the path's
  // configuration of t puts them (its passive joints coupled).
  Setting at(int t) const {
    if (path == nullptr) return *this;
    Setting p = *this;
    p.place(path + static_cast<std::size_t>(t) * m->num_joints);
    return p;
  }
  void place(const double* q) {
    std::copy(q, q + m->num_joints, context.begin());
    applyPassiveCouplings(*m, context.data());
    LinkFrames<double> frames;
    forwardKinematics(*m, context.data(), frames.data());
    base = frames[arm->base_link];
  }

  double armAngle(int i) const { return -kPi + (i + 0.5) * spacing; }

  // The cell of joints 1 and 7, one step bound wide each, offset by (d1, d7)
  // cells: ordered by joint 1's cell, then joint 7's.
  std::int64_t cellKey(const ArmJoints& q, int d1, int d7) const {
    const std::int64_t c1 = static_cast<std::int64_t>(std::floor(q[0] * inv_bound[0])) + d1;
    const std::int64_t c7 = static_cast<std::int64_t>(std::floor(q[6] * inv_bound[6])) + d7;
    return c1 * (std::int64_t{1} << 32) + c7;
  }

  // The limits sol breaks (armLimitViolations: 0 where it reaches its
  // target within them, every joint fitted by whole turns): the static
  // limits, then a variable one at the configuration itself (the context
  // with the arm's joints replaced).
  unsigned violations(ArmSolution<double>& sol) const {
    unsigned mask = armLimitViolations(sol, limits);
    if (mask != 0 || m->num_variable_limits == 0) return mask;
    JointVector<double> full = context;
    for (int k = 0; k < kArmJoints; ++k) full[arm->joint[k]] = sol.q[k];
    for (int k = 0; k < kArmJoints; ++k) {
      const JointRange r = jointLimits(*m, arm->joint[k], full.data());
      if (!(sol.q[k] >= r.lower)) mask |= 1u << (2 * k);
      if (!(sol.q[k] <= r.upper)) mask |= 2u << (2 * k);
    }
    return mask;
  }
  bool withinLimits(ArmSolution<double>& sol) const { return violations(sol) == 0; }

  // The arm's TCP at joints q (the context placing it) is the target, to
  // kReached: a closed form can return joints that miss a target it cannot
  // solve (the wrist centre on joint 1's axis) without saying so.
  bool reaches(const ArmJoints& q, const Pose<double>& target) const {
    constexpr double kReached = 1e-9;
    JointVector<double> full = context;
    for (int k = 0; k < kArmJoints; ++k) full[arm->joint[k]] = q[k];
    LinkFrames<double> frames;
    forwardKinematics(*m, full.data(), frames.data());
    const Pose<double>& tcp = frames[arm->tcp_link];
    return (tcp.p - target.p).norm() <= kReached && (tcp.R - target.R).norm() <= kReached;
  }
};

ArmPathPlanner::ArmPathPlanner(int max_targets, const ArmPathPlanOptions& options)
    : options_(options), max_targets_(std::max(max_targets, 0)) {
  options_.arm_angles = std::max(options_.arm_angles, 1);
  options_.refined_arm_angles = std::max(options_.refined_arm_angles, 0);
  options_.refinement_depth = std::clamp(options_.refinement_depth, 0, 40);
  options_.smoothing_passes = std::max(options_.smoothing_passes, 0);
  grid_nodes_ = options_.arm_angles * kNumArmBranches;
  nodes_ = grid_nodes_ + options_.refined_arm_angles;
  for (Layer& l : layers_) {
    l.q.resize(nodes_);
    l.valid.resize(nodes_);
    l.order.resize(nodes_);
    l.key.resize(nodes_);
    l.order_key.resize(nodes_);
    l.sorted_q.resize(nodes_);
    l.cost.resize(nodes_);
  }
  parent_.resize(static_cast<std::size_t>(max_targets_) * nodes_);
  chosen_.resize(max_targets_);
  psi_.resize(max_targets_);
  branch_.resize(max_targets_);
}

// Every node of one target, visited in the order of their ids:
// visit(node, psi, branch, q, valid) for each, q its joints fitted into the
// limits by whole turns where that helps, valid whether it reaches the
// target within the limits; a visit that returns false stops the walk
// (forEachNode then returns false). The even arm angles' nodes have ids
// index * 8 + branch. Between two neighbours of a branch that both reach
// the target, nodes are added by bisection (ids from grid_nodes_ on, in the
// order made): while the two lie further apart than kRefinedSpacing (up to
// refinement_depth halvings), and then, where one is within the limits and
// the other not (or each breaks a limit the other does not),
// kBoundaryDepth halvings more (next to a limit the valid arm angles may be
// fewer than the spacing allows for: joints riding their limits next to a
// wrist singularity). Until the target's
// share of added nodes is used up. Deterministic: the same target gives
// the same nodes, so a node is found again by its id.
template <class Visit>
bool ArmPathPlanner::forEachNode(const Setting& s, const ArmAngleTarget<double>& at, Visit&& visit, bool* cut) const {
  constexpr int kBoundaryDepth = 5;
  struct End {
    double psi;
    ArmJoints q;  // as the closed form gives them: the spacing is measured on these
    unsigned violations;
  };
  struct Interval {
    End a, b;
    int depth, boundary_depth;
  };
  const auto needsRefining = [&](const Interval& in) {
    if (spacingOf(in.a.q, in.b.q, s.inv_bound) > kRefinedSpacing) return in.depth < options_.refinement_depth;
    // One within the limits and one not, or two that break different
    // limits (a joint's upper one on one side, another's on the other): a
    // valid interval may lie between.
    return in.a.violations != in.b.violations && (in.a.violations & in.b.violations) == 0 &&
           in.boundary_depth < kBoundaryDepth;
  };
  int added = grid_nodes_;
  // Depth first, the lower half last pushed: at most one pending interval per level.
  constexpr int kMaxPending = 2 * 41;
  Interval pending[kMaxPending];
  const auto refine = [&](int branch, const End& a, const End& b) {
    int n = 0;
    pending[n++] = {a, b, 0, 0};
    if (!needsRefining(pending[0])) return true;
    while (n > 0 && added < nodes_) {
      const Interval in = pending[--n];
      const double psi = 0.5 * (in.a.psi + in.b.psi);
      ArmSolution<double> sol = solveArmAtAngle(s.arm->geometry, at, psi, ArmBranch::fromIndex(branch));
      if (!reachesTarget(sol.status)) continue;
      End mid{psi, sol.q, 0};
      mid.violations = s.violations(sol);
      if (!visit(added++, psi, branch, sol.q, mid.violations == 0)) return false;
      const bool by_spacing = spacingOf(in.a.q, in.b.q, s.inv_bound) > kRefinedSpacing;
      const int depth = in.depth + (by_spacing ? 1 : 0), boundary_depth = in.boundary_depth + (by_spacing ? 0 : 1);
      const Interval upper{mid, in.b, depth, boundary_depth}, lower{in.a, mid, depth, boundary_depth};
      if (needsRefining(upper) && n < kMaxPending) pending[n++] = upper;
      if (needsRefining(lower) && n < kMaxPending) pending[n++] = lower;
    }
    if (n > 0 && cut != nullptr) *cut = true;  // the target's added nodes used up
    return true;
  };
  std::array<ArmSolution<double>, kNumArmBranches> sols;
  std::array<End, kNumArmBranches> first, last;
  std::array<bool, kNumArmBranches> first_reaches{}, last_reaches{};
  for (int i = 0; i < s.arm_angles; ++i) {
    solveArmAtAngleAllBranches(s.arm->geometry, at, s.armAngle(i), sols);
    for (int b = 0; b < kNumArmBranches; ++b) {
      const bool reaches = reachesTarget(sols[b].status);
      End here{s.armAngle(i), sols[b].q, 0};
      here.violations = s.violations(sols[b]);
      if (i == 0) {
        first[b] = here;
        first_reaches[b] = reaches;
      } else if (reaches && last_reaches[b] && !refine(b, last[b], here)) {
        return false;
      }
      last[b] = here;
      last_reaches[b] = reaches;
      if (!visit(i * kNumArmBranches + b, here.psi, b, sols[b].q, here.violations == 0)) return false;
    }
  }
  for (int b = 0; b < kNumArmBranches; ++b) {  // the circle closes: the last arm angle and the first
    End wrapped = first[b];
    wrapped.psi += 2.0 * kPi;
    if (first_reaches[b] && last_reaches[b] && !refine(b, last[b], wrapped)) return false;
  }
  return true;
}

// A target's node found again by its id: its arm angle and branch, and its
// joints (within the limits' whole turns) into q; true where it reaches the
// target within the limits. An added node is found by walking the target's
// nodes again (a layer's work, once per planned target on a refined arm
// angle): storing every added arm angle of every target would double the
// planner's storage.
bool ArmPathPlanner::solveNode(const Setting& s, const Pose<double>& target, int node, double* psi, int* branch,
                               ArmJoints& q) const {
  const ArmAngleTarget<double> at = prepareArmAngleTarget(s.arm->geometry, s.base, target);
  if (node < grid_nodes_) {
    *psi = s.armAngle(node / kNumArmBranches);
    *branch = node % kNumArmBranches;
  } else {
    forEachNode(s, at, [&](int id, double p, int b, const ArmJoints&, bool) {
      if (id != node) return true;
      *psi = p;
      *branch = b;
      return false;
    });
  }
  ArmSolution<double> sol = solveArmAtAngle(s.arm->geometry, at, *psi, ArmBranch::fromIndex(*branch));
  const bool ok = s.withinLimits(sol);
  q = sol.q;
  return ok;
}

void ArmPathPlanner::solveLayer(const Setting& s, const Pose<double>& target, Layer& layer) const {
  const ArmAngleTarget<double> at = prepareArmAngleTarget(s.arm->geometry, s.base, target);
  layer.num_nodes = grid_nodes_;
  layer.saturated = false;
  forEachNode(s, at, [&](int node, double, int, const ArmJoints& q, bool valid) {
    layer.valid[node] = valid;
    layer.q[node] = q;
    layer.num_nodes = std::max(layer.num_nodes, node + 1);
    return true;
  }, &layer.saturated);
  layer.num_valid = 0;
  for (int node = 0; node < layer.num_nodes; ++node)
    if (layer.valid[node]) {
      layer.key[node] = s.cellKey(layer.q[node], 0, 0);
      layer.order[layer.num_valid++] = node;
    }
  std::sort(layer.order.begin(), layer.order.begin() + layer.num_valid,
            [&layer](int a, int b) { return layer.key[a] < layer.key[b]; });
  for (int v = 0; v < layer.num_valid; ++v) {
    layer.order_key[v] = layer.key[layer.order[v]];
    layer.sorted_q[v] = layer.q[layer.order[v]];
  }
}

// Each valid node of `to`: its least cost over the nodes of `from` within
// the bound (found among those whose joints 1 and 7 lie in a neighbouring
// cell), or a flagged step from `from`'s best.
void ArmPathPlanner::connect(const Setting& s, const Layer& from, Layer& to, std::int32_t* parent) const {
  to.best = -1;
  for (int v = 0; v < to.num_valid; ++v) {
    const ArmJoints& q = to.sorted_q[v];
    double largest;
    // A flagged step from the best (not from the flagged parent nearest q:
    // the squared steps after a flag are a tie-break among plans with as
    // many flags, and that search would cost a pass over every parent).
    PlanCost best_cost{from.cost[from.best].flagged + 1,
                       from.cost[from.best].squares + squaredStep(q, from.sorted_q[from.best], s.inv_bound, &largest)};
    int best_parent = from.order[from.best];
    for (int d1 = -1; d1 <= 1; ++d1) {
      const std::int64_t lo = s.cellKey(q, d1, -1), hi = s.cellKey(q, d1, 1);
      const std::int64_t* first = std::lower_bound(from.order_key.data(), from.order_key.data() + from.num_valid, lo);
      for (int u = static_cast<int>(first - from.order_key.data()); u < from.num_valid && from.order_key[u] <= hi; ++u) {
        if (!withinBound(q, from.sorted_q[u], s.inv_bound)) continue;
        const PlanCost c{from.cost[u].flagged, from.cost[u].squares + squaredStep(q, from.sorted_q[u], s.inv_bound, &largest)};
        if (c < best_cost) {
          best_cost = c;
          best_parent = from.order[u];
        }
      }
    }
    to.cost[v] = best_cost;
    parent[to.order[v]] = best_parent;
    if (to.best < 0 || best_cost < to.cost[to.best]) to.best = v;
  }
}

// Smoothing passes over the planned arm angles (Gauss-Seidel): each
// planned target's arm angle moved, by Gauss-Newton steps on its branch,
// toward the configuration midway between its neighbours, which lowers the
// joints' second differences (the goals' acceleration); a move is kept only
// where it stays within the limits and within the bound of both neighbours.
// A held target, or one whose neighbour is held, stays.
void ArmPathPlanner::smooth(const Setting& s, const Pose<double>* targets, int n, const ArmJoints* start,
                            ArmJoints* out) {
  constexpr double kDifference = 1e-7;  // radians of arm angle, for the slope
  const auto planned = [&](int t) { return t >= 0 && t < n && chosen_[t] >= 0; };
  for (int pass = 0; pass < options_.smoothing_passes; ++pass) {
    for (int t = 0; t < n; ++t) {
      if (!planned(t) || !planned(t + 1) || !(planned(t - 1) || (t == 0 && start))) continue;
      const ArmJoints& before = t == 0 ? *start : out[t - 1];
      const ArmJoints& after = out[t + 1];
      const Setting st = s.at(t);
      const ArmAngleTarget<double> at = prepareArmAngleTarget(st.arm->geometry, st.base, targets[t]);
      const ArmBranch branch = ArmBranch::fromIndex(branch_[t]);
      // The gap to the midpoint, each joint over its bound.
      const auto gap = [&](const ArmJoints& q, ArmJoints& g) {
        double sum = 0.0;
        for (int k = 0; k < kArmJoints; ++k) {
          g[k] = (q[k] - 0.5 * (before[k] + after[k])) * s.inv_bound[k];
          sum += g[k] * g[k];
        }
        return sum;
      };
      ArmJoints g, g2;
      const double now = gap(out[t], g);
      ArmSolution<double> nudged = solveArmAtAngle(s.arm->geometry, at, psi_[t] + kDifference, branch);
      if (!st.withinLimits(nudged)) continue;
      double jg = 0.0, jj = 0.0;
      for (int k = 0; k < kArmJoints; ++k) {
        const double slope = (nudged.q[k] - out[t][k]) * s.inv_bound[k] / kDifference;
        jg += slope * g[k];
        jj += slope * slope;
      }
      if (!(jj > 0.0)) continue;
      double move = std::clamp(-jg / jj, -0.5 * s.spacing, 0.5 * s.spacing);
      for (int tries = 0; tries < 2; ++tries, move *= 0.5) {
        ArmSolution<double> sol = solveArmAtAngle(s.arm->geometry, at, psi_[t] + move, branch);
        if (!st.withinLimits(sol) || !withinBound(sol.q, before, s.inv_bound) || !withinBound(sol.q, after, s.inv_bound) ||
            !st.reaches(sol.q, targets[t]))
          continue;
        if (gap(sol.q, g2) >= now) continue;
        out[t] = sol.q;
        psi_[t] += move;
        break;
      }
    }
  }
}

ArmPathPlanner::Setting ArmPathPlanner::setting(const Model& m, int arm_index, const Continuity& c,
                                                const double* q_context, bool* bounded) const {
  const Arm& arm = m.arms[arm_index];
  Setting s{&m, &arm, {}, {}, {}, {}, 2.0 * kPi / options_.arm_angles, options_.arm_angles};
  s.place(q_context);
  *bounded = true;
  for (int k = 0; k < kArmJoints; ++k) {
    s.limits.lower[k] = m.joints[arm.joint[k]].lower;
    s.limits.upper[k] = m.joints[arm.joint[k]].upper;
    s.inv_bound[k] = 1.0 / stepBound(m, arm.joint[k], c);
    *bounded = *bounded && std::isfinite(s.inv_bound[k]) && s.inv_bound[k] > 0.0;
  }
  return s;
}

bool ArmPathPlanner::reaches(const Model& m, int arm_index, const Continuity& c, const double* q_place,
                             const Pose<double>& target) const {
  if (arm_index < 0 || arm_index >= m.num_arms || !isValidTarget(target)) return false;
  bool bounded = true;
  const Setting s = setting(m, arm_index, c, q_place, &bounded);
  if (!bounded) return false;
  const ArmAngleTarget<double> at = prepareArmAngleTarget(s.arm->geometry, s.base, target);
  bool found = false;
  forEachNode(s, at, [&](int, double, int, const ArmJoints& q, bool valid) {
    found = valid && s.reaches(q, target);
    return !found;
  });
  return found;
}

ArmPathPlanResult ArmPathPlanner::plan(const Model& m, int arm_index, const Continuity& c, const double* q_context,
                                       bool start_from_context, const Pose<double>* targets, int n, ArmJoints* out,
                                       const double* q_path) {
  ArmPathPlanResult result;
  if (n <= 0) return result;
  if (n > max_targets_ || arm_index < 0 || arm_index >= m.num_arms) {
    result.unreachable = n;
    return result;
  }
  const Arm& arm = m.arms[arm_index];
  bool bounded = true;
  Setting s = setting(m, arm_index, c, q_context, &bounded);
  s.path = q_path;
  ArmJoints start;
  for (int k = 0; k < kArmJoints; ++k) start[k] = q_context[arm.joint[k]];
  if (!bounded) {  // a step bound of 0 (or NaN): no step is within it
    for (int t = 0; t < n; ++t) out[t] = start;
    result.unreachable = n;
    return result;
  }

  // Forward: the least cost of every node, target by target.
  int cur = 0;  // layers_[cur]: the last target that had a valid node
  bool any = false;
  for (int t = 0; t < n; ++t) {
    Layer& to = layers_[any ? 1 - cur : cur];
    std::int32_t* parent = &parent_[static_cast<std::size_t>(t) * nodes_];
    if (isValidTarget(targets[t])) {
      solveLayer(s.at(t), targets[t], to);
    } else {  // not a pose: held, as an unreachable one
      to.num_valid = 0;
      to.saturated = false;
    }
    result.refinement_saturated += to.saturated;
    chosen_[t] = to.num_valid > 0 ? 0 : -1;
    if (to.num_valid == 0) continue;
    if (!any) {
      to.best = -1;
      for (int v = 0; v < to.num_valid; ++v) {
        double largest = 0.0;
        PlanCost cost{0, 0.0};
        if (start_from_context) {
          cost.squares = squaredStep(to.sorted_q[v], start, s.inv_bound, &largest);
          cost.flagged = withinStepBound(largest) ? 0 : 1;
        }
        to.cost[v] = cost;
        parent[to.order[v]] = -1;
        if (to.best < 0 || cost < to.cost[to.best]) to.best = v;
      }
      any = true;
      continue;
    }
    connect(s, layers_[cur], to, parent);
    cur = 1 - cur;
  }
  if (!any) {
    for (int t = 0; t < n; ++t) out[t] = start;
    result.unreachable = n;
    return result;
  }

  // Backward: the planned node of every target that has one.
  int node = layers_[cur].order[layers_[cur].best];
  for (int t = n - 1; t >= 0; --t) {
    if (chosen_[t] < 0) continue;
    chosen_[t] = node;
    node = parent_[static_cast<std::size_t>(t) * nodes_ + node];
  }

  // The planned configurations, a held target repeating the one before it
  // (before the first: the start, or the first planned).
  int first_planned = -1;
  for (int t = 0; t < n; ++t) {
    int branch = 0;
    psi_[t] = 0.0;
    // (A node solved again that no longer fits the limits, by rounding at a
    // limit, or that misses its target, is held rather than output.)
    const Setting st = s.at(t);
    if (chosen_[t] < 0 || !solveNode(st, targets[t], chosen_[t], &psi_[t], &branch, out[t]) ||
        !st.reaches(out[t], targets[t])) {
      chosen_[t] = -1;
      ++result.unreachable;
      if (t > 0) out[t] = out[t - 1];
      continue;
    }
    branch_[t] = static_cast<std::int8_t>(branch);
    if (first_planned < 0) {
      first_planned = t;
      for (int h = 0; h < t; ++h) out[h] = start_from_context ? start : out[t];
    }
  }
  smooth(s, targets, n, start_from_context ? &start : nullptr, out);

  // What the plan is, measured on its output.
  for (int t = 0; t < n; ++t) {
    if (t == 0 && !start_from_context) continue;
    double largest;
    squaredStep(out[t], t == 0 ? start : out[t - 1], s.inv_bound, &largest);
    result.largest_step = std::max(result.largest_step, largest);
    result.flagged += !withinStepBound(largest);
  }
  return result;
}

}  // namespace hrik
