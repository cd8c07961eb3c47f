#include "hrik/plan/whole_body_path_planner.h"

#include <algorithm>
#include <cmath>

#include "hrik/model/kinematics.h"
#include "hrik/model/validity.h"
#include "hrik/plan/placement_smoothing.h"
#include "hrik/srs/closed_form.h"
#include "hrik/solve/continuity.h"

namespace hrik {

namespace {

// Whether arm a's elbow can follow from (base_before, before) to (base,
// target) within its step bound: the bend the two reaches ask for (the
// angle from the stretched elbow, the same on either elbow sign) differs by
// at most the elbow joint's bound.
bool elbowWithinBound(const Model& m, int a, const Continuity& c, const Pose<double>& base, const Pose<double>& target,
                      const Pose<double>& base_before, const Pose<double>& before) {
  const SrsGeometry& g = m.arms[a].geometry;
  const ArmTarget<double> now = prepareArmTarget(g, base, target), then = prepareArmTarget(g, base_before, before);
  const double bend = std::atan2(now.elbow_sin, now.elbow_cos), bend_before = std::atan2(then.elbow_sin, then.elbow_cos);
  return withinStepBound(std::abs(bend - bend_before) / stepBound(m, m.arms[a].joint[3], c));
}

SolverSettings nearestSettings(SolverSettings s, double motion_weight) {
  s.criteria.weight_tracking_motion = motion_weight;
  return s;
}

// The options within range: counts not negative, windows of at most 2^20.
WholeBodyPathPlanOptions withinRange(WholeBodyPathPlanOptions o) {
  o.placement_smoothing_passes = std::clamp(o.placement_smoothing_passes, 0, 1 << 20);
  o.retries = std::clamp(o.retries, 0, 1 << 20);
  o.unsmoothed_window = std::clamp(o.unsmoothed_window, 0, 1 << 20);
  o.acquisition_restarts = std::max(o.acquisition_restarts, 0);
  return o;
}

}  // namespace

WholeBodyPathPlanner::WholeBodyPathPlanner(const Model& model, const SolverSettings& settings, int max_targets,
                                           const WholeBodyPathPlanOptions& options)
    : model_(model),
      options_(withinRange(options)),
      max_targets_(std::max(max_targets, 0)),
      solver_(model, settings),
      nearest_(model, nearestSettings(settings, options.nearest_motion_weight)),
      arms_(max_targets_, options.arm) {
  for (int j = 0; j < model.num_joints; ++j) has_placing_ = has_placing_ || placement_detail::isPlacing(model, j);
  rows_.resize(static_cast<std::size_t>(max_targets_) * model.num_joints);
  kept_.resize(max_targets_);
  saved_rows_.resize(rows_.size());
  unsmoothed_.resize(rows_.size());
  saved_unsmoothed_.resize(rows_.size());
  saved_kept_.resize(max_targets_);
  saved_out_.resize(rows_.size());
  arm_targets_.resize(max_targets_);
  arm_out_.resize(max_targets_);
}

// The stream that places the arms, from row t0 on: rows_ and kept_ for
// targets[t0..n), a held target repeating the row before it. `last` is the
// configuration before t0 (the start, or a planned row), `last_step` its
// motion (null: at rest); with `tracking` the first solve steps from it.
// Returns the targets held.
int WholeBodyPathPlanner::streamPlacement(int t0, const double* last_row, const double* last_step, bool tracking,
                                          const Pose<double>* targets, int n) {
  const Model& m = model_;
  const int nj = m.num_joints, na = m.num_arms;
  JointVector<double> last{}, step{}, q_init{};
  std::copy(last_row, last_row + nj, last.begin());
  applyPassiveCouplings(m, last.data());
  if (last_step) std::copy(last_step, last_step + nj, step.begin());
  bool acquiring = !tracking;  // the first solve without a start, or the first after a hold
  std::array<const Pose<double>*, kMaxArms> now{}, before{};
  bool have_before = false;
  if (tracking && t0 > 0) {
    for (int a = 0; a < na; ++a) before[a] = &targets[static_cast<std::size_t>(t0 - 1) * na + a];
    have_before = true;
  }
  int held = 0;
  for (int t = t0; t < n; ++t) {
    bool poses = true;
    for (int a = 0; a < na; ++a) {
      now[a] = &targets[static_cast<std::size_t>(t) * na + a];
      poses = poses && isValidTarget(*now[a]);
    }
    double* row = &rows_[static_cast<std::size_t>(t) * nj];
    bool valid = false;
    kept_[t] = 0;
    if (poses) {
      continueMotion(m, last.data(), step.data(), now.data(), q_init.data());
      const SolveResult* solved = nullptr;
      if (acquiring && tracking) {
        // After a hold, first the solution nearest where the stream stood
        // (LM from there, no bound): an acquisition's roomiest one may put
        // the torso where no blend leads back.
        solver_.setBudget(SolveBudget());
        solved = &solver_.solve(now.data(), last.data());
        if (!isValid(solved->status)) solved = nullptr;
      }
      if (solved == nullptr) {
        SolveBudget budget;
        if (acquiring) {
          budget.acquire = true;
          budget.restarts = options_.acquisition_restarts > 0 ? options_.acquisition_restarts : SolveBudget::kNoRestarts;
        }
        solver_.setBudget(budget);
        solved = &solver_.solve(now.data(), q_init.data(), tracking ? last.data() : nullptr,
                                tracking && have_before ? before.data() : nullptr);
      }
      if (tracking && solved->status != SolveStatus::kSolved) {
        // No continuation within the bound: the one nearest the last row,
        // where motion weighs more than the criteria that pulled away.
        const SolveResult& near = nearest_.solve(now.data(), q_init.data(), last.data(), have_before ? before.data() : nullptr);
        if (near.status == SolveStatus::kSolved) solved = &near;
      }
      const SolveResult& r = *solved;
      valid = isValid(r.status);
      // A reconfiguration is a valid row, but not one to keep: a step that
      // is beyond the bound in an arm may be the placing joints' doing
      // (an elbow that the torso's move stretches), so it is bridged too.
      kept_[t] = r.status == SolveStatus::kSolved;
      if (valid) {
        for (int j = 0; j < nj; ++j) step[j] = tracking ? r.q[j] - last[j] : 0.0;
        last = r.q;
        before = now;
        have_before = true;
        tracking = true;
      }
    }
    if (!valid) {
      ++held;
      step.fill(0.0);
    }
    acquiring = !valid;
    std::copy(last.begin(), last.begin() + nj, row);
  }
  solver_.setBudget(SolveBudget());
  return held;
}

// Whether every arm reaches target t with its base placed by row, its
// elbow following from row_before's placement (target t - 1; before the
// first target, row_before is the start) within its bound.
bool WholeBodyPathPlanner::continues(const Pose<double>* targets, int t, const double* row,
                                     const double* row_before) const {
  const Model& m = model_;
  const int na = m.num_arms;
  const Continuity& c = solver_.settings().continuity;
  LinkFrames<double> frames, frames_before;
  forwardKinematics(m, row, frames.data());
  forwardKinematics(m, row_before, frames_before.data());
  for (int a = 0; a < na; ++a) {
    const Pose<double>& target = targets[static_cast<std::size_t>(t) * na + a];
    if (!isValidTarget(target)) continue;
    if (!arms_.reaches(m, a, c, row, target)) return false;
    // Before the first target, the start: where its own arm has the TCP.
    const Pose<double>* before =
        t > 0 ? &targets[static_cast<std::size_t>(t - 1) * na + a] : &frames_before[m.arms[a].tcp_link];
    if (!isValidTarget(*before)) continue;
    const int base = m.arms[a].base_link;
    if (!elbowWithinBound(m, a, c, frames[base], target, frames_before[base], *before)) return false;
  }
  return true;
}

// The stream's placing joints from row t0 on blended across its gaps, then
// smoothed, the row before t0 (anchor, or null) kept as it is.
PlacementBlendResult WholeBodyPathPlanner::placeSuffix(int t0, const double* anchor, const Pose<double>* targets,
                                                       int n) {
  const Model& m = model_;
  const Continuity& c = solver_.settings().continuity;
  const auto along = [&](int i, const double* row, const double* row_before) {
    return continues(targets, t0 + i, row, row_before);
  };
  double* rows = &rows_[static_cast<std::size_t>(t0) * m.num_joints];
  const PlacementBlendResult r = blendPlacement(m, c, options_.placement, anchor, rows, &kept_[t0], n - t0, along);
  std::copy(rows, rows + static_cast<std::size_t>(n - t0) * m.num_joints,
            unsmoothed_.begin() + static_cast<std::size_t>(t0) * m.num_joints);
  smoothPlacement(m, c, options_.placement_smoothing_passes, anchor, rows, n - t0, along);
  return r;
}

// Each arm planned along rows_ from row t0 on into out, from `from` (the
// row before t0; with from_row, the first step is from its arm joints).
// Returns the refinement's saturated targets.
int WholeBodyPathPlanner::planArmsSuffix(int t0, const double* from, bool from_row, const Pose<double>* targets, int n,
                                         double* out) {
  const Model& m = model_;
  const int nj = m.num_joints, na = m.num_arms;
  const Continuity& c = solver_.settings().continuity;
  std::copy(rows_.data() + static_cast<std::size_t>(t0) * nj, rows_.data() + static_cast<std::size_t>(n) * nj,
            out + static_cast<std::size_t>(t0) * nj);
  int saturated = 0;
  for (int a = 0; a < na; ++a) {
    for (int t = t0; t < n; ++t) arm_targets_[t] = targets[static_cast<std::size_t>(t) * na + a];
    const ArmPathPlanResult r = arms_.plan(m, a, c, from, from_row, &arm_targets_[t0], n - t0, &arm_out_[t0],
                                           has_placing_ ? &rows_[static_cast<std::size_t>(t0) * nj] : nullptr);
    saturated += r.refinement_saturated;
    for (int t = t0; t < n; ++t)
      for (int k = 0; k < kArmJoints; ++k) out[static_cast<std::size_t>(t) * nj + m.arms[a].joint[k]] = arm_out_[t][k];
  }
  for (int t = t0; t < n; ++t) applyPassiveCouplings(m, out + static_cast<std::size_t>(t) * nj);
  return saturated;
}

// From row t0 on: the steps beyond the bound (the first from `before`, if
// given) and the arm targets a row does not reach (held).
WholeBodyPathPlanner::SuffixCost WholeBodyPathPlanner::costOf(int t0, const double* before, const Pose<double>* targets,
                                                              int n, const double* out) const {
  const Model& m = model_;
  const int nj = m.num_joints, na = m.num_arms;
  const Continuity& c = solver_.settings().continuity;
  SuffixCost cost;
  for (int t = t0; t < n; ++t) {
    const double* row = out + static_cast<std::size_t>(t) * nj;
    const double* prev = t == t0 ? before : row - nj;
    if (prev != nullptr) {
      const double s = largestStep(m, row, prev, c);
      cost.largest_step = std::max(cost.largest_step, s);
      cost.flagged += !withinStepBound(s);
    }
    LinkFrames<double> frames;
    forwardKinematics(m, row, frames.data());
    for (int a = 0; a < na; ++a) {
      const Pose<double>& target = targets[static_cast<std::size_t>(t) * na + a];
      const Pose<double>& tcp = frames[m.arms[a].tcp_link];
      constexpr double kReached = 1e-9;
      cost.held += !((tcp.p - target.p).norm() <= kReached && (tcp.R - target.R).norm() <= kReached);
    }
  }
  return cost;
}

WholeBodyPathPlanResult WholeBodyPathPlanner::plan(const double* q_start, bool start_from_q,
                                                   const Pose<double>* targets, int n, double* out) {
  const Model& m = model_;
  const int nj = m.num_joints, na = m.num_arms;
  WholeBodyPathPlanResult result;
  if (n <= 0) return result;
  if (n > max_targets_) {
    result.held = n * na;
    return result;
  }
  const Continuity& c = solver_.settings().continuity;
  JointVector<double> start{};
  std::copy(q_start, q_start + nj, start.begin());
  applyPassiveCouplings(m, start.data());
  const double* from = start_from_q ? start.data() : nullptr;

  // The placing joints' path, then each arm along it.
  if (has_placing_) {
    result.stream_held = streamPlacement(0, start.data(), nullptr, start_from_q, targets, n);
    result.placement = placeSuffix(0, from, targets, n);
  } else {
    for (int t = 0; t < n; ++t) std::copy(start.begin(), start.begin() + nj, &rows_[static_cast<std::size_t>(t) * nj]);
  }
  result.refinement_saturated = planArmsSuffix(0, start.data(), start_from_q, targets, n, out);

  // Where a step is still beyond the bound, two other placements of the
  // rest of the path, each kept if the rest then costs less (fewer steps
  // beyond the bound, or as many and fewer held targets):
  // - the placing joints streamed again from the planned row before it (the
  //   arms where the plan, which saw what comes, put them, not where the
  //   stream had them), blended and smoothed, the rest planned again;
  // - around it, the placement as blended but not smoothed (next to a
  //   singular alignment an arm may pass only where the stream's own torso
  //   put it), the rest planned again from there.
  const auto attempt = [&](int t0, const auto& place) {
    const double* row_before = out + static_cast<std::size_t>(t0 - 1) * nj;
    const SuffixCost before = costOf(t0, row_before, targets, n, out);
    const std::size_t offset = static_cast<std::size_t>(t0) * nj, count = static_cast<std::size_t>(n - t0) * nj;
    std::copy(rows_.begin() + offset, rows_.begin() + offset + count, saved_rows_.begin() + offset);
    std::copy(unsmoothed_.begin() + offset, unsmoothed_.begin() + offset + count, saved_unsmoothed_.begin() + offset);
    std::copy(kept_.begin() + t0, kept_.begin() + n, saved_kept_.begin() + t0);
    std::copy(out + offset, out + offset + count, saved_out_.begin() + offset);
    place(row_before);
    const int saturated = planArmsSuffix(t0, row_before, true, targets, n, out);
    const SuffixCost after = costOf(t0, row_before, targets, n, out);
    ++result.retries;
    if (after < before) {
      ++result.retries_kept;
      result.refinement_saturated += saturated;
      return true;
    }
    std::copy(saved_rows_.begin() + offset, saved_rows_.begin() + offset + count, rows_.begin() + offset);
    std::copy(saved_unsmoothed_.begin() + offset, saved_unsmoothed_.begin() + offset + count, unsmoothed_.begin() + offset);
    std::copy(saved_kept_.begin() + t0, saved_kept_.begin() + n, kept_.begin() + t0);
    std::copy(saved_out_.begin() + offset, saved_out_.begin() + offset + count, out + offset);
    return false;
  };
  int next = 1;
  for (int round = 0; has_placing_ && round < options_.retries; ++round) {
    int t = -1;
    for (int u = next; u < n && t < 0; ++u)
      if (!withinStepBound(largestStep(m, out + static_cast<std::size_t>(u) * nj, out + static_cast<std::size_t>(u - 1) * nj, c))) t = u;
    if (t < 0) break;
    next = t + 1;
    const bool restreamed = attempt(t, [&](const double* row_before) {
      JointVector<double> motion{};
      if (t >= 2)
        for (int j = 0; j < nj; ++j) motion[j] = row_before[j] - row_before[j - nj];
      streamPlacement(t, row_before, motion.data(), true, targets, n);
      placeSuffix(t, row_before, targets, n);
    });
    if (restreamed) continue;
    const int t0 = std::max(1, t - options_.unsmoothed_window), t1 = std::min(n, t + options_.unsmoothed_window);
    attempt(t0, [&](const double*) {
      std::copy(unsmoothed_.begin() + static_cast<std::size_t>(t0) * nj, unsmoothed_.begin() + static_cast<std::size_t>(t1) * nj,
                rows_.begin() + static_cast<std::size_t>(t0) * nj);
    });
  }

  const SuffixCost total = costOf(0, from, targets, n, out);
  result.flagged = total.flagged;
  result.largest_step = total.largest_step;
  result.held = total.held;
  return result;
}

}  // namespace hrik
