#include "hrik/plan/path_retiming.h"

#include <algorithm>
#include <cmath>

#include "hrik/model/kinematics.h"

namespace hrik {

namespace {

// A fraction of a row below which two schedule entries are the same row.
constexpr double kSameRow = 1e-9;

// The pace (rows a period) at which a joint whose rows turn by d per row
// (a second difference) has goals within aT2 (acceleration x period^2):
// sampled every pace rows, a turn of the linear interpolation between rows
// shows as pace * d; above one row a period the turns add up, pace^2 * d.
double paceAtTurn(double d, double aT2) {
  if (!(d > 0.0) || std::isinf(aT2)) return INFINITY;
  const double r = aT2 / d;
  return r <= 1.0 ? r : std::sqrt(r);
}

// The fastest pace from which braking at `change` a period stops within d
// rows, counting this period's move (as the interpolator's approach speed).
double approachPace(double d, double change) {
  if (!(d > 0.0)) return 0.0;
  return std::max(std::sqrt(2.0 * change * d) - 0.5 * change, std::min(d, change));
}

// Of the paces up to `next` (a few, evenly spaced), the largest whose goal
// keeps every active joint's second difference with the goals at `before`
// and `now` within its acceleration limit; if none does, the one that comes
// nearest (the smallest worst share of the limit). The pace's bounds above
// are the plan; this is the check on the goals themselves.
double withinAcceleration(const Model& m, const double* rows, int n, double before, double now, double next,
                          double period, const double* acceleration) {
  constexpr int kCandidates = 8;
  JointVector<double> a{}, b{}, c{};
  rowAt(m, rows, n, before, a.data());
  rowAt(m, rows, n, now, b.data());
  double best = next, least = INFINITY;
  for (int i = 0; i <= kCandidates; ++i) {
    const double pace = next * (kCandidates - i) / kCandidates;
    rowAt(m, rows, n, now + pace, c.data());
    double worst = 0.0;
    for (int j = 0; j < m.num_joints; ++j) {
      if (m.joints[j].passive || !(std::isfinite(acceleration[j]) && acceleration[j] > 0.0)) continue;
      worst = std::max(worst, std::abs(c[j] - 2.0 * b[j] + a[j]) / (acceleration[j] * period * period));
    }
    if (worst <= 1.0) return pace;
    if (worst < least) least = worst, best = pace;
  }
  return best;
}

}  // namespace

PathRetiming::PathRetiming(int max_rows, const PathRetimingOptions& options) : options_(options) {
  const std::size_t n = static_cast<std::size_t>(std::max(max_rows, 0));
  pace_.resize(n);
  change_.resize(n);
  flagged_.resize(n);
  options_.max_lag = std::max(options_.max_lag, 0);
  options_.max_lead_in = std::max(options_.max_lead_in, 0);
}

int PathRetiming::retime(const Model& m, const Continuity& c, const double* rows, int n, double period,
                         const double* velocity, const double* acceleration, double* schedule, int capacity,
                         int clock_row) {
  if (n < 1 || n > maxRows() || !(period > 0.0) || capacity < scheduleCapacity(n)) return 0;
  const int nj = m.num_joints;
  const auto row = [&](int i) { return rows + static_cast<std::size_t>(i) * nj; };
  const auto bound = [](double x) { return std::isfinite(x) && x > 0.0 ? x : INFINITY; };
  const double top = std::max(options_.catch_up_pace, 1.0);
  // The step from row i to i + 1, per joint; none across a flagged step.
  const auto slope = [&](int i, int j) {
    if (i < 0 || i + 1 >= n || flagged_[i + 1]) return 0.0;
    return row(i + 1)[j] - row(i)[j];
  };

  flagged_[0] = false;
  for (int i = 1; i < n; ++i) flagged_[i] = !withinStepBound(largestStep(m, row(i), row(i - 1), c));
  for (int i = 0; i < n; ++i) {
    double pace = top, change = top;
    for (int j = 0; j < nj; ++j) {
      if (m.joints[j].passive) continue;
      const double aT2 = options_.acceleration_share * bound(acceleration[j]) * period * period;
      const double vT = options_.velocity_share * bound(velocity[j]) * period;
      const double before = slope(i - 1, j), after = slope(i, j);
      const double fastest = std::max(std::abs(before), std::abs(after));
      pace = std::min(pace, paceAtTurn(std::abs(after - before), aT2));
      if (fastest > 0.0) {
        pace = std::min(pace, vT / fastest);
        change = std::min(change, aT2 / fastest);
      }
    }
    pace_[i] = pace;
    change_[i] = change;
  }
  // Decelerations planned ahead: from the pace at row i, the pace at i + 1
  // is reachable by braking over one row. The last row is reached at rest.
  pace_[n - 1] = 0.0;
  for (int i = n - 2; i >= 0; --i)
    pace_[i] = std::min(pace_[i], std::sqrt(pace_[i + 1] * pace_[i + 1] + 2.0 * change_[i]));

  // (Toward the last row, the approach to it below is the bound.)
  const auto paceAt = [&](double x) {
    const int i = static_cast<int>(std::floor(std::max(x, 0.0)));
    if (i >= n - 2) return pace_[std::max(n - 2, 0)];
    const double f = x - i;
    return std::sqrt((1.0 - f) * pace_[i] * pace_[i] + f * pace_[i + 1] * pace_[i + 1]);
  };
  int k = 0;
  // A flagged first step (a start away from the path): the schedule begins
  // with the move onto its second row, not at a start it only leaves.
  double s = n > 1 && flagged_[1] ? 1.0 : 0.0, pace = 0.0;
  schedule[k++] = s;
  const int clock = std::clamp(clock_row, 0, n - 1);
  bool clocked = false;      // the clock row reached
  double clock_origin = 0.0;  // then: the entry at which the clock row's time is 0
  while (s < n - 1 && k < capacity) {
    const int here = static_cast<int>(std::floor(s + kSameRow));
    if (!clocked && s >= clock) clocked = true, clock_origin = (k - 1) - (s - clock);
    // Periods behind the path's own clock (none in the lead-in: no clock yet).
    const double lag = clocked ? (k - 1 - clock_origin) - (s - clock) : 0.0;
    double next = std::min(top, 1.0 + std::sqrt(2.0 * change_[here] * lag));
    if (clocked) next = std::min(next, 1.0 + lag);  // never ahead
    // The change of pace: the least of the rows it would reach.
    double change = change_[here];
    for (int i = here + 1; i <= std::min(static_cast<int>(std::floor(s + pace + change)), n - 2); ++i)
      change = std::min(change, change_[i]);
    next = std::min(next, pace + change);
    // The pace where this period's move ends (the rows' paces between them
    // by their squares, as braking changes them): at a turn, the pace is
    // low only while passing it. A turn the move would pass whole is passed
    // at its pace, or not reached this period.
    for (int pass = 0; pass < 3; ++pass) next = std::min(next, paceAt(s + next));
    for (int i = here + 1; i <= std::min(static_cast<int>(std::floor(s + next)), n - 2); ++i)
      if (pace_[i] < next) next = std::max(pace_[i], std::min(i - s - kSameRow, paceAt(i - kSameRow)));
    next = std::min(next, approachPace(n - 1 - s, change_[here]));
    // Never into or across a flagged step: on to its row, which the commands
    // move to and reach at rest (and which no goal between is checked against).
    const auto flaggedOnTheWay = [&](double to) {
      for (int i = here + 1; i <= std::min(rowAnswered(to), n - 1); ++i)
        if (flagged_[i] && to > i - 1 + kSameRow) return i;
      return -1;
    };
    if (k >= 2 && flaggedOnTheWay(std::min(s + next, n - 1.0)) < 0)
      next = withinAcceleration(m, rows, n, schedule[k - 2], s, next, period, acceleration);
    // Too far behind (or too long in the lead-in): on toward the path's own
    // pace, whatever the rows ask, but not at once from a slow one.
    // (After moves, which start from rest again, at once: the lag stays bounded.)
    if (lag >= options_.max_lag || (!clocked && k > options_.max_lead_in))
      next = std::max(next, lag >= mostBehind(options_) - 2.0 ? 1.0 : std::min(1.0, pace + std::max(change, kFloorRamp)));
    next = std::max(next, 0.0);
    double to = std::min(s + next, static_cast<double>(n - 1));
    const int moved_to = flaggedOnTheWay(to);
    if (moved_to >= 0) to = moved_to;
    pace = moved_to >= 0 ? 0.0 : to - s;
    s = to;
    schedule[k++] = s;
  }
  return k;
}

void rowAt(const Model& m, const double* rows, int n, double s, double* q) {
  const int nj = m.num_joints;
  s = std::clamp(s, 0.0, static_cast<double>(std::max(n - 1, 0)));
  const int i = std::min(static_cast<int>(std::floor(s)), std::max(n - 2, 0));
  const double f = n > 1 ? s - i : 0.0;
  const double* a = rows + static_cast<std::size_t>(i) * nj;
  const double* b = n > 1 ? a + nj : a;
  for (int j = 0; j < nj; ++j) q[j] = f == 0.0 ? a[j] : f == 1.0 ? b[j] : a[j] + f * (b[j] - a[j]);
  applyPassiveCouplings(m, q);
}

int rowAnswered(double s) { return static_cast<int>(std::ceil(s - kSameRow)); }

}  // namespace hrik
