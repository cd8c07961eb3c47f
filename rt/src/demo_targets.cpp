#include "hrik_rt/demo_targets.h"

#include <algorithm>
#include <cmath>

namespace hrik::rt {

namespace {

// Elbows bent, hands forward: well inside every joint's range on the shipped
// arms, away from the arm singularities.
constexpr double kArmHome[kArmJoints] = {0.0, -0.6, 0.0, 1.4, 0.0, -0.8, 0.0};
// Justin's torso leaning forward a little, so the hands hold the tray in
// front of the chest; other models keep the torso at its mid-range.
constexpr double kTorsoLean[] = {0.0, 0.3, -0.6};

}  // namespace

TrayDemo::TrayDemo(const Model& model, const TrayDemoOptions& options) : model_(model), options_(options) {
  std::array<bool, kMaxJoints> in_arm{};
  for (int a = 0; a < model_.num_arms; ++a)
    for (int k = 0; k < kArmJoints; ++k) {
      home_[model_.arms[a].joint[k]] = kArmHome[k];
      in_arm[model_.arms[a].joint[k]] = true;
    }
  int torso = 0;
  for (int j = 0; j < model_.num_joints; ++j) {
    if (in_arm[j] || model_.joints[j].passive) continue;
    home_[j] = torso < 3 ? kTorsoLean[torso] : 0.0;
    ++torso;
  }
  for (int j = 0; j < model_.num_joints; ++j) {
    const JointRange r = jointLimits(model_, j, home_.data());
    home_[j] = std::clamp(home_[j], r.lower, r.upper);
  }
  applyPassiveCouplings(model_, home_.data());
  LinkFrames<double> frames;
  forwardKinematics(model_, home_.data(), frames.data());
  for (int a = 0; a < model_.num_arms; ++a) world_[a] = frames[model_.arms[a].tcp_link];
}

void TrayDemo::targetsAt(double t, Pose<double>* targets) const {
  targetsAtAngle(2.0 * kPi * t / options_.lap_seconds, targets);
}

void TrayDemo::targetsAtAngle(double angle, Pose<double>* targets) const {
  Pose<double> base;
  base.R = Eigen::AngleAxisd(options_.yaw * std::sin(angle), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  base.p = Eigen::Vector3d(options_.radius * (std::cos(angle) - 1.0), options_.radius * std::sin(angle), 0.0);
  const Pose<double> to_root = base.inverse();
  for (int a = 0; a < model_.num_arms; ++a) targets[a] = to_root * world_[a];
}

}  // namespace hrik::rt
