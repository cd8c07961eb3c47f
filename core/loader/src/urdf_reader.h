#pragma once
// Internal to the loader: URDF -> the tree part of a Model (links, joints).
#include <string>
#include <vector>

#include "hrik/model/model.h"
#include "load_error_sink.h"

namespace hrik::loader {

struct MimicSpec {  // URDF <mimic>: joint = multiplier * source + offset
  std::string joint, source;
  double multiplier, offset;
};

// Fills m.name, links (parents before children) and joints. Revolute and
// continuous joints move, fixed joints are rigid; any other type is an error.
bool readUrdfTree(const std::string& path, Model& m, std::vector<MimicSpec>& mimics, ErrorSink& sink);

}  // namespace hrik::loader
