#pragma once
// The 100 Hz IK task: one solve on the newest target, warm-started from the
// measured joints when they are fresh, else from the last solution. Holds
// the last valid solution when a target cannot be reached. Allocation-free.
#include "hrik/solve/solver.h"
#include "hrik_rt/messages.h"

namespace hrik::rt {

// A new solution within this of the last one at every joint (radians) is
// rounding, not motion: the last one is kept.
constexpr double kStillTolerance = 1e-12;

class IkTask {
 public:
  // q_start: the configuration before the first target (e.g. the robot's home).
  IkTask(const Model& model, const SolverSettings& settings, const double* q_start);
  bool valid() const { return solver_.valid(); }

  // Solves `target`; `measured` (or null) is the initial configuration.
  void run(const TargetFrame& target, const JointStateFrame* measured, IkOutput& out);

  // Solves the last solved target again from the last solution and drops
  // the result: run shortly before a cycle's solve, it brings the solver's
  // code and data back into the caches and predictors a 10 ms sleep (and a
  // virtual machine's host) took them from. Changes nothing that run() uses:
  // solves are deterministic whatever came before. False if nothing was
  // solved yet.
  bool warmUp();

  // Forgets the last solution and targets: the next solve starts from q
  // (where the command came to rest after a watchdog stop).
  void restartFrom(const double* q);

  const JointVector<double>& lastSolution() const { return last_; }

 private:
  const Model& model_;
  Solver solver_;
  JointVector<double> last_{};                  // last valid solution (the command's goal)
  std::array<Pose<double>, kMaxArms> last_targets_{};
  std::array<bool, kMaxArms> last_active_{};
  bool have_last_targets_ = false;
};

}  // namespace hrik::rt
