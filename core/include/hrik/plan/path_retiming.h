#pragma once
// Playing a planned joint path at a pace the commands can follow. A plan
// reaches every target exactly, but where it passes close to a singular
// alignment (an elbow that bounces off stretched, a roll joint turning
// fast) its rows ask for accelerations of tens of rad/s^2 that commands
// limited to a few cannot have: played at the path's own pace the command
// falls behind in the joints and leaves the path in Cartesian space by
// centimetres. Played slower there, the same rows are followed: the robot
// stays on the path and is late on it, by a fraction of a second, then
// catches up where the path asks for less.
//
// The schedule: schedule[k] is the (fractional) row played at period k of
// the path, rows interpolated linearly between (rowAt). It
// - starts at row 0 at rest (at row 1 where the step into it is flagged:
//   the move from a start away from the path) and ends at the last row at
//   rest;
// - keeps the goals' acceleration, their second differences over T^2,
//   within the commands' acceleration limit a. Planned with a share of it
//   (acceleration_share) for each of its two causes: at a row where a joint
//   turns by d (a second difference) the pace is at most share a T^2 / d
//   rows a period (the square root of that above the path's own pace), only
//   while passing that row; the pace changes by at most share a T^2 / |step|
//   a period, decelerations planned ahead (a backward pass over the rows).
//   Then checked on the goals themselves: of a few paces up to the planned
//   one, the largest within a, else the one nearest it;
// - keeps each joint within velocity_share of its velocity limit;
// - is never ahead of the path's own clock and catches up at most
//   catch_up_pace rows a period while behind; once max_lag periods behind,
//   the pace rises to the path's own by at least kFloorRamp a period and
//   stays at least there while that far behind (the limits above then give
//   way), at once if a move left it further behind still, so it is at most
//   mostBehind() periods behind. The clock starts
//   where the schedule reaches clock_row (row k's time k - clock_row
//   periods after); the rows before it are a lead-in (from where the robot
//   stands onto the path), at the pace they allow, for at most max_lead_in
//   periods before that floor applies too. So the schedule is at most
//   scheduleCapacity(n) periods long;
// - never lies strictly between a row and one beyond the step bound from it
//   (a flagged step of the plan): the pair is no path to interpolate along;
//   the schedule goes on to that row, then on from rest (the commands move
//   there point to point; the time that takes is not caught up).
// While catching up it passes more rows than periods: some row is then
// passed within a period, answered by no entry (rowAnswered).
//
// The rows must be finite. retime() allocates nothing after construction
// (storage for max_rows); its work is linear in the schedule's length.
#include <algorithm>
#include <vector>

#include "hrik/model/model.h"
#include "hrik/solve/continuity.h"

namespace hrik {

struct PathRetimingOptions {
  double acceleration_share = 0.5;  // of the commands' acceleration limit, for each of the pace's two causes
  double velocity_share = 0.9;      // of the commands' velocity limit
  double catch_up_pace = 1.5;       // rows a period at most, while behind
  int max_lag = 40;                 // periods
  int max_lead_in = 100;            // periods
};

class PathRetiming {
 public:
  explicit PathRetiming(int max_rows, const PathRetimingOptions& options = PathRetimingOptions());

  // The schedule of rows[0..n) (n rows of num_joints, passive joints coupled)
  // played every `period` seconds, into schedule[0..K): returns K. The
  // commands' limits per joint: velocity (rad/s) and acceleration (rad/s^2),
  // num_joints each (a limit that is not positive and finite bounds
  // nothing). 0 (nothing written) when n is not in [1, max_rows], period is
  // not positive, or capacity < scheduleCapacity(n).
  int retime(const Model& m, const Continuity& c, const double* rows, int n, double period, const double* velocity,
             const double* acceleration, double* schedule, int capacity, int clock_row = 0);

  // The least rise of the pace a period toward the path's own, once max_lag behind.
  static constexpr double kFloorRamp = 0.05;
  // The most periods the schedule is behind the path's clock.
  static double mostBehind(const PathRetimingOptions& o) { return std::max(o.max_lag, 0) + 0.5 / kFloorRamp + 2.0; }
  int scheduleCapacity(int n) const { return scheduleCapacity(n, options_); }
  static int scheduleCapacity(int n, const PathRetimingOptions& o) {
    return n + std::max(o.max_lead_in, 0) + static_cast<int>(mostBehind(o) + 1.0 / kFloorRamp) + 2;
  }
  int maxRows() const { return static_cast<int>(pace_.size()); }
  const PathRetimingOptions& options() const { return options_; }

 private:
  PathRetimingOptions options_;
  std::vector<double> pace_;    // per row: the most rows a period while there
  std::vector<double> change_;  // per row: the most change of pace a period there
  std::vector<char> flagged_;   // per row: beyond the step bound from the row before
};

// Row s of rows[0..n) (s clamped into [0, n - 1]): the rows on either side
// interpolated linearly, passive joints recoupled, into q.
void rowAt(const Model& m, const double* rows, int n, double s, double* q);

// The row a schedule's entry s answers: the one it is at or moving toward.
int rowAnswered(double s);

}  // namespace hrik
