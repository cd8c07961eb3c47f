#pragma once
// Start-up only: builds an immutable Model from a sidecar config (YAML) and
// the URDF it names. Every failure names the file, the element and what is
// wrong; nothing here runs in the real-time path.
#include <memory>
#include <string>

#include "hrik/model/model.h"

namespace hrik {

struct LoadError {
  std::string file;     // the file at fault
  std::string element;  // e.g. "joint 'torso_2'" or "arms[0].joints[3] (line 12)"
  std::string message;  // what is wrong
  std::string what() const;
};

// Default tolerance for "axes meet in one point", metres.
constexpr double kDefaultSrsTolerance = 1e-6;

// Loads the model described by the sidecar at config_path. The sidecar's
// `urdf` entry is resolved relative to the sidecar's directory. Returns null
// and fills *error on failure.
std::unique_ptr<Model> loadModel(const std::string& config_path, LoadError* error);

}  // namespace hrik
