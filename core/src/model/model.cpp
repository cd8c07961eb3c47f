#include "hrik/model/model.h"

#include <cmath>

namespace hrik {

void completeLink(Link& l) {
  Eigen::Matrix3d K;
  K << 0, -l.axis.z(), l.axis.y(), l.axis.z(), 0, -l.axis.x(), -l.axis.y(), l.axis.x(), 0;
  l.rot_sin = l.origin.R * K;
  l.rot_versin = l.origin.R * K * K;
  l.origin_rotates = l.origin.R != Eigen::Matrix3d::Identity();
  l.principal_axis = -1;
  for (int i = 0; i < 3; ++i)
    if (std::abs(l.axis(i)) == 1.0 && l.axis((i + 1) % 3) == 0.0 && l.axis((i + 2) % 3) == 0.0)
      l.principal_axis = i, l.axis_sign = l.axis(i);
}

int Model::findLink(std::string_view n) const {
  for (int i = 0; i < num_links; ++i)
    if (links[i].name == n) return i;
  return -1;
}

int Model::findJoint(std::string_view n) const {
  for (int i = 0; i < num_joints; ++i)
    if (joints[i].name == n) return i;
  return -1;
}

int Model::findArm(std::string_view n) const {
  for (int i = 0; i < num_arms; ++i)
    if (arms[i].name == n) return i;
  return -1;
}

}  // namespace hrik
