#pragma once
// The tray demo as a target stream: both hands hold a tray fixed in the
// world while the base drives a circle (turning with it), so in the robot's
// root frame both TCP targets move. For one-arm models the hand holds its
// pose in the world the same way. Used by the daemon's built-in demo and by
// the target sender.
#include "hrik/model/kinematics.h"

namespace hrik::rt {

struct TrayDemoOptions {
  double radius = 0.1;      // metres, the base's circle
  double yaw = 0.3;         // radians, amplitude of the base's heading
  double lap_seconds = 20;  // one circle
};

class TrayDemo {
 public:
  TrayDemo(const Model& model, const TrayDemoOptions& options = TrayDemoOptions());
  // The configuration the demo starts from (hands forward, elbows bent): the
  // daemon's start configuration.
  const JointVector<double>& home() const { return home_; }
  // TCP targets in the root frame at time t (seconds since the demo began).
  void targetsAt(double t, Pose<double>* targets) const;
  // The same at a point of the lap: angle 2 pi t / lap_seconds.
  void targetsAtAngle(double angle, Pose<double>* targets) const;

 private:
  const Model& model_;
  TrayDemoOptions options_;
  JointVector<double> home_{};
  std::array<Pose<double>, kMaxArms> world_{};  // the hands' poses in the world (= root frame at t = 0)
};

}  // namespace hrik::rt
