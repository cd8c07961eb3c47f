#include "hrik/model.h"

namespace hrik {

void completeLink(Link& l) {
  Eigen::Matrix3d K;
  K << 0, -l.axis.z(), l.axis.y(), l.axis.z(), 0, -l.axis.x(), -l.axis.y(), l.axis.x(), 0;
  l.rot_sin = l.origin.R * K;
  l.rot_versin = l.origin.R * K * K;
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
