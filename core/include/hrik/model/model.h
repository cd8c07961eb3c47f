#pragma once
// The immutable description of a robot: a kinematic tree of revolute and
// fixed joints, passive couplings, variable joint limits and the S-R-S arms
// solved in closed form. Fixed capacity: one block of memory, no heap.
// Built by the loader (hrik_loader) at start-up; never changed afterwards.
#include <array>
#include <cstdint>
#include <string_view>

#include "hrik/model/capacity.h"
#include "hrik/model/fixed_name.h"
#include "hrik/math/pose.h"
#include "hrik/srs/geometry.h"

namespace hrik {

enum class JointKind : std::uint8_t { kFixed, kRevolute };

// A link and the joint that connects it to its parent.
struct Link {
  FixedName name;
  FixedName joint_name;         // joint from the parent ("" for the root)
  int parent = -1;              // parent link index, -1 for the root
  Pose<double> origin;          // parent frame -> joint frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the joint frame
  JointKind kind = JointKind::kFixed;
  int joint = -1;               // index into q for a revolute joint
  // origin.R * Rot(axis, q) = origin.R + sin q * rot_sin + (1 - cos q) * rot_versin
  // (Rodrigues with the origin folded in; see completeLink).
  Eigen::Matrix3d rot_sin = Eigen::Matrix3d::Zero(), rot_versin = Eigen::Matrix3d::Zero();
  // The common URDF case, for linkFrame's short path: an origin without
  // rotation (rpy 0) and an axis along +-x, y or z of the joint frame.
  bool origin_rotates = true;   // origin.R is not exactly the identity
  int principal_axis = -1;      // i when axis = axis_sign * e_i exactly, else -1
  double axis_sign = 1.0;
};

// Fills a link's derived members from its origin and axis.
void completeLink(Link& l);

struct Joint {
  FixedName name;
  int link = -1;                // the link this joint moves
  double lower = -kInf(), upper = kInf();
  double velocity = kInf();     // rad/s
  bool passive = false;
  static constexpr double kInf() { return __builtin_inf(); }
};

// q[joint] = g(q). Linear by default: offset + sum coeff_i q[source_i]; a user
// function (value and gradient over the whole joint vector) may replace it.
struct PassiveCoupling {
  using Function = double (*)(const double* q, int num_joints, double* gradient,
                              const void* user_data);
  int joint = -1;
  int num_terms = 0;
  std::array<int, kMaxJoints> source{};
  std::array<double, kMaxJoints> coeff{};
  double offset = 0.0;
  Function function = nullptr;
  const void* user_data = nullptr;
};

// Limits of `joint` as a piecewise-linear table over the value of `depends_on`
// (held constant beyond the ends of the table).
struct VariableLimit {
  int joint = -1;
  int depends_on = -1;
  int num_points = 0;
  std::array<double, kMaxLimitTablePoints> x{}, lower{}, upper{};
};

struct Arm {
  FixedName name;
  int base_link = -1;                        // parent link of joint 1
  int tcp_link = -1;
  std::array<int, kArmJoints> joint{};       // indices into q
  std::array<int, kArmJoints> joint_link{};  // link moved by each joint
  SrsGeometry geometry;
};

struct Model {
  FixedName name;
  int num_links = 0;
  int num_joints = 0;
  int num_passive = 0;
  int num_variable_limits = 0;
  int num_arms = 0;
  std::array<Link, kMaxLinks> links;       // parents before children
  std::array<Joint, kMaxJoints> joints;
  std::array<PassiveCoupling, kMaxPassiveJoints> passive;
  std::array<VariableLimit, kMaxVariableLimits> variable_limits;
  std::array<Arm, kMaxArms> arms;

  int findLink(std::string_view name) const;
  int findJoint(std::string_view name) const;
  int findArm(std::string_view name) const;
  int numActiveJoints() const { return num_joints - num_passive; }
};

}  // namespace hrik
