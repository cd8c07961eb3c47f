#pragma once
// Paths known ahead (tcp_path_t), planned outside the real-time threads. The
// LCM thread submits a checked path; the planning thread plans the whole
// robot along it (hrik/plan/whole_body_path_planner.h) from where the IK
// task's goal stands when planning starts, sets the pace it is played at
// (hrik/plan/path_retiming.h: slower where its rows turn faster than the
// commands can), and hands the plan to the runtime, which plays it one
// entry of that schedule per IK period (runtime.h). A path
// submitted while another is planned replaces it: the plan in progress is
// finished, then dropped unplayed (paths_superseded), and the newer one is
// planned.
//
// Threads: submit() from one thread (the LCM thread), planPending() and
// run() from one other (the planning thread); the two share only the path
// waiting to be planned, under a mutex neither real-time thread touches.
// All storage is made at construction: planning allocates nothing.
// A plan takes seconds (tens for a long path on a torso): a path is a motion
// prepared ahead, not a stream.
#include <atomic>
#include <condition_variable>
#include <mutex>

#include "hrik/plan/path_retiming.h"
#include "hrik/plan/whole_body_path_planner.h"
#include "hrik_rt/path_frames.h"
#include "hrik_rt/runtime.h"

namespace hrik::rt {

class PathPlanning {
 public:
  // For runtime's paths (RuntimeOptions::path_capacity targets, at least 1),
  // with its solver settings and step bound.
  explicit PathPlanning(Runtime& runtime, const WholeBodyPathPlanOptions& options = WholeBodyPathPlanOptions());
  PathPlanning(const PathPlanning&) = delete;
  PathPlanning& operator=(const PathPlanning&) = delete;

  int capacity() const { return planner_.maxTargets(); }

  // A checked path to plan (copied; it replaces one not yet being planned).
  void submit(const PathFrame& path);
  // Plans the path submitted last, if any, and hands the plan to the runtime
  // (unless a newer path arrived meanwhile). False: nothing was waiting.
  bool planPending();
  // Until `stop`: waits for paths and plans them. A plan in progress is not
  // interrupted; busy() says whether one is.
  void run(const std::atomic<bool>& stop);
  bool busy() const { return busy_.load(); }
  // The last plan's own figures (planning thread, or while it is idle).
  const WholeBodyPathPlanResult& lastResult() const { return last_result_; }

 private:
  Runtime& runtime_;
  const Model& model_;
  WholeBodyPathPlanner planner_;
  PathRetiming retiming_;
  JointVector<double> velocity_, acceleration_;  // the commands' limits (the interpolator's)
  std::mutex mutex_;
  std::condition_variable wake_;
  bool pending_ = false;  // under mutex_
  PathFrame incoming_;    // under mutex_
  PathFrame working_;     // planning thread
  std::atomic<bool> busy_{false};
  WholeBodyPathPlanResult last_result_{};
};

}  // namespace hrik::rt
