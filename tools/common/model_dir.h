#pragma once
// Where a tool finds the shipped robot models by default: next to an installed
// tool (<prefix>/bin/../share/hrik/models, as `cmake --install` lays them out),
// else the source tree the tool was built from.
#include <string>

namespace hrik::tools {

std::string shippedModelDir();

}  // namespace hrik::tools
