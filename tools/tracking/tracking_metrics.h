#pragma once
// What a user sees of a tracking run, step by step: whether each target was
// solved, how far the command moved (the largest joint step), whether that
// was a jump, how long unsolved stretches lasted; and how far each command's
// TCPs are from the path (PathTcps). One definition for the tracking
// benchmarks, the LCM tracking client and the tests.
#include <algorithm>
#include <cmath>
#include <vector>

#include "hrik/model/kinematics.h"
#include "hrik/solve/continuity.h"
#include "hrik/workloads/tracking_paths.h"

namespace hrik::workloads {


// The largest joint step from a to b, and whether any joint jumped: moved
// beyond its step bound (hrik/solve/continuity.h, at its defaults the bound the
// solvers keep: 0.1 rad, or less where the velocity limit over the period is less).
struct Step {
  double largest = 0;
  int joint = -1;  // the joint of the largest step
  bool jump = false;
};
inline Step stepBetween(const Model& m, const JointVector<double>& a, const JointVector<double>& b,
                        const Continuity& c) {
  Step s;
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive) continue;  // follows its coupling, as largestStep counts
    const double d = std::abs(b[j] - a[j]);
    if (d > s.largest) s.largest = d, s.joint = j;
    s.jump = s.jump || d > stepBound(m, j, c) * (1.0 + 1e-9);
  }
  return s;
}

// A tracking run's sequence, fed one IK step at a time.
class SequenceStats {
 public:
  explicit SequenceStats(double period) : period_(period) {}
  // solved: this target was solved; step: the command's step (solved steps
  // after the first; ignored otherwise). acquired(): a solved step seen.
  void add(bool solved, const Step& step, double solve_us, bool reconfiguration = false) {
    ++steps_;
    solve_us_.push_back(solve_us);
    if (!acquired_) {
      if (!solved) {
        ++acquire_steps_;
        return;
      }
      acquired_ = true;  // the move to the first solution is the acquisition, not a jump
      return;
    }
    if (!solved) {
      ++unsolved_;
      ++stretch_;
      return;
    }
    if (stretch_ > 0) reacquire_.push_back(stretch_ * period_), stretch_ = 0;
    ++solved_;
    largest_step_.push_back(step.largest);
    if (step.jump) (reconfiguration ? flagged_ : jumps_) += 1;
  }
  void finish() {
    if (stretch_ > 0) reacquire_.push_back(stretch_ * period_), stretch_ = 0;
  }

  int steps() const { return steps_; }
  bool acquired() const { return acquired_; }
  int acquireSteps() const { return acquire_steps_; }
  int solvedAfterAcquisition() const { return solved_; }
  int unsolvedAfterAcquisition() const { return unsolved_; }
  int jumps() const { return jumps_; }            // unflagged
  int flagged() const { return flagged_; }        // flagged reconfigurations that jumped
  const std::vector<double>& largestSteps() const { return largest_step_; }
  const std::vector<double>& reacquireSeconds() const { return reacquire_; }
  const std::vector<double>& solveMicroseconds() const { return solve_us_; }
  double period() const { return period_; }

 private:
  double period_;
  int steps_ = 0, acquire_steps_ = 0, solved_ = 0, unsolved_ = 0, stretch_ = 0, jumps_ = 0, flagged_ = 0;
  bool acquired_ = false;
  std::vector<double> largest_step_, reacquire_, solve_us_;
};

// How far a command's TCPs are from the path it answers, lag excluded: the
// least, over the path's instants in the last `window` seconds up to `now`,
// of the largest distance over the arms at that instant (both arms at the
// same instant). The path's TCPs are taken every `spacing` seconds: at the
// targets' own 10 ms a command moving along the path between two of them
// would count up to half a target's travel as off the path.
class PathTcps {
 public:
  PathTcps(const Model& m, const JointPath& path, double spacing = 1e-3)
      : model_(m), spacing_(spacing), tcp_(static_cast<std::size_t>(path.duration() / spacing) + 1) {
    for (std::size_t i = 0; i < tcp_.size(); ++i) {
      const auto poses = tcpPoses(m, path.at(static_cast<double>(i) * spacing));
      for (int a = 0; a < m.num_arms; ++a) tcp_[i][a] = poses[a].p;
    }
  }
  // Metres; infinite where the window holds no instant of the path.
  double distance(const JointVector<double>& q, double now, double window) const {
    const auto at = tcpPoses(model_, q);
    const long last = static_cast<long>(tcp_.size()) - 1;
    const long hi = std::min(last, static_cast<long>(now / spacing_ + 1e-9));
    const long lo = std::max(0L, static_cast<long>((now - window) / spacing_ + 1e-9));
    double best = INFINITY;
    for (long i = lo; i <= hi; ++i) {
      double worst = 0;
      for (int a = 0; a < model_.num_arms; ++a) worst = std::max(worst, (at[a].p - tcp_[i][a]).norm());
      best = std::min(best, worst);
    }
    return best;
  }

 private:
  const Model& model_;
  double spacing_;
  std::vector<std::array<Eigen::Vector3d, kMaxArms>> tcp_;
};

}  // namespace hrik::workloads
