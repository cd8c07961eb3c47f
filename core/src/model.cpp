#include "hrik/model.h"

namespace hrik {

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
