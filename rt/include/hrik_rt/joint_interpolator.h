#pragma once
// Turns the 100 Hz IK solutions into smooth 1 kHz joint commands: each active
// joint moves toward its goal with bounded velocity and acceleration
// (braking in time to stop at the goal), passive joints follow their
// coupling g(q). A step that would put any joint, passive included, beyond a
// position limit (variable limits too) or a velocity limit is shortened; if
// no shorter step is safe, the command holds. Never NaN: non-finite goals are
// refused by setGoal.
#include "hrik/model/kinematics.h"

namespace hrik::rt {

struct InterpolatorOptions {
  double velocity_scale = 1.0;   // fraction of each joint's velocity limit used
  double default_velocity = 1.0; // rad/s where the model gives none
  double acceleration = 8.0;     // rad/s^2, every active joint
};

class JointInterpolator {
 public:
  JointInterpolator(const Model& model, const InterpolatorOptions& options);

  // Starts at q (clamped into the limits, passive joints recoupled), at rest.
  // False when that start still breaks a limit (a passive joint's, through
  // its coupling): the caller must not command it.
  bool reset(const double* q);
  // False (goal unchanged) when q has a non-finite value.
  bool setGoal(const double* q);
  // One cycle of dt seconds.
  void step(double dt);

  const JointVector<double>& position() const { return q_; }
  const JointVector<double>& velocity() const { return v_; }
  const JointVector<double>& goal() const { return goal_; }
  double velocityLimit(int j) const { return vmax_[j]; }

 private:
  // Whether q_next is within every limit and reachable from q_ within dt.
  bool safe(const JointVector<double>& q_next, double dt) const;

  const Model& model_;
  InterpolatorOptions options_;
  JointVector<double> q_{}, v_{}, goal_{}, vmax_{};
};

}  // namespace hrik::rt
