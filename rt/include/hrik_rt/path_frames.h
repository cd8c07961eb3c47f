#pragma once
// What the threads hand each other for a path known ahead (tcp_path_t): the
// checked path (LCM thread -> planning thread) and its plan (planning thread
// -> IK task). Unlike messages.h these hold vectors, sized once for the
// daemon's path capacity when the runtime is made; afterwards they are only
// written within that size, so no thread allocates for them.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "hrik/model/model.h"
#include "hrik/plan/path_retiming.h"
#include "hrik_rt/messages.h"

namespace hrik::rt {

// The most targets a path may have, whatever the daemon's capacity
// (hrikd --path-seconds): 60 s at 100 Hz, a target at each end.
constexpr int kMaxPathTargets = 6001;

// A decoded, checked path: target t of arm a (the model's order) at pose[t * num_arms + a].
struct PathFrame {
  std::int64_t seq = -1;
  std::int64_t utime_us = 0;    // sender's stamp
  std::int64_t arrival_ns = 0;  // monotonic, when the bridge received it
  int n = 0;                    // targets
  std::vector<Pose<double>> pose;

  void reserve(const Model& m, int capacity) { pose.resize(static_cast<std::size_t>(capacity) * m.num_arms); }
  int capacity(const Model& m) const { return static_cast<int>(pose.size()) / m.num_arms; }
  // Copies `from` within this frame's capacity (no allocation); false if it does not fit.
  bool assign(const Model& m, const PathFrame& from);
};

// One planned row, as played.
struct PlannedRow {
  bool reached = false;  // every arm reaches its target (else the plan holds one there)
  double position_error = 0, rotation_error = 0;  // worst arm, by forward kinematics
};

// A path's plan, as played: the configuration it starts from (the goal
// when planning began), then row t's joints for target t, passive ones
// coupled, every row within the joint limits.
struct PlannedPath {
  std::int64_t seq = -1;
  std::int64_t utime_us = 0;
  std::int64_t arrival_ns = 0;  // the path's
  int n = 0;                    // targets (rows after the start)
  int flagged = 0;              // the plan's own steps beyond the bound (from its start too)
  std::vector<double> q;        // n + 1 rows: the start, then the targets' rows
  std::vector<PlannedRow> row;  // per target
  // The pace it is played at (hrik/plan/path_retiming.h, over the n + 1
  // rows of q): the row, rows in between interpolated, at each IK period of
  // the path, steps of them.
  std::vector<double> schedule;
  int steps = 0;

  void reserve(const Model& m, int capacity) {
    q.resize(static_cast<std::size_t>(capacity + 1) * m.num_joints);
    row.resize(static_cast<std::size_t>(capacity));
    schedule.resize(static_cast<std::size_t>(PathRetiming::scheduleCapacity(capacity + 1, PathRetimingOptions())));
  }
  double* start() { return q.data(); }
  const double* rowJoints(const Model& m, int t) const { return q.data() + static_cast<std::size_t>(t + 1) * m.num_joints; }
  double* rowJoints(const Model& m, int t) { return q.data() + static_cast<std::size_t>(t + 1) * m.num_joints; }
  // The target a schedule entry answers: the one its row is at or moving
  // toward (the start answers the first).
  static int targetAnswered(double entry) { return std::max(rowAnswered(entry) - 1, 0); }
};

}  // namespace hrik::rt
