#pragma once
// Geometry of one S-R-S arm in its base frame at zero joint angles: what the
// closed forms need, derived once at load time from the URDF chain.
#include <Eigen/Core>

#include "hrik/model/capacity.h"
#include "hrik/math/pose.h"
#include "hrik/srs/subproblems.h"

namespace hrik {

struct SrsGeometry {
  // Unit joint axes, arm base frame, q = 0.
  Eigen::Vector3d axis[kArmJoints] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::Zero()};
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();          // S: where axes 1-3 meet
  Eigen::Vector3d elbow = Eigen::Vector3d::Zero();             // E0: point of axis 4 closest to S
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();             // W0: where axes 5-7 meet
  Eigen::Vector3d e = Eigen::Vector3d::Zero();                 // E0 - S
  Eigen::Vector3d u = Eigen::Vector3d::Zero();                 // W0 - E0
  Pose<double> tcp0;                 // TCP frame at q = 0
  Eigen::Vector3d wrist_in_tcp = Eigen::Vector3d::Zero();      // W0 in the TCP frame (constant)
  // |e + R4(q4) u|^2 = reach_k0 + reach_kc cos q4 + reach_ks sin q4.
  double reach_k0 = 0, reach_kc = 0, reach_ks = 0;
  double min_reach = 0, max_reach = 0;  // shoulder-wrist distance range, metres
  // The same as reach_amp * cos(q4 - reach_phase) + reach_k0.
  double reach_amp = 0, inv_reach_amp = 0, reach_phase = 0, reach_phase_cos = 1, reach_phase_sin = 0;
  Eigen::Vector3d normal3 = Eigen::Vector3d::Zero();          // a unit vector normal to axis 3
  Eigen::Vector3d normal7 = Eigen::Vector3d::Zero();          // a unit vector normal to axis 7
  Eigen::Vector3d axis7_in_tcp = Eigen::Vector3d::Zero();     // axis 7 and normal7 at q = 0, TCP frame
  Eigen::Vector3d normal7_in_tcp = Eigen::Vector3d::Zero();
  // Elbow and wrist centre in the frame of the link after joint 4 (for FK).
  Eigen::Vector3d elbow_in_link4 = Eigen::Vector3d::Zero(), wrist_in_link4 = Eigen::Vector3d::Zero();
  // twoAngles' circles of the arm-angle shoulder (axis 3 about axis 2, seen
  // along axis 1) and of the wrist (axis 7 about axis 6, along axis 5).
  TwoAnglesCircle<double> shoulder_circle, wrist_circle;
};

// Fills the derived members (e, u, reach constants, wrist_in_tcp, the
// circles) from axis, shoulder, elbow, wrist and tcp0.
void completeSrsGeometry(SrsGeometry& g);

// Least-squares meeting point of n lines and the largest distance of any line
// from it: the loader's S-R-S check.
struct LineMeeting {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double max_distance;
  bool well_defined;  // false if the lines are (nearly) parallel
};
LineMeeting meetingPoint(const Eigen::Vector3d* points, const Eigen::Vector3d* dirs, int n);

}  // namespace hrik
