#include <gtest/gtest.h>

#include "model_loader.h"

namespace hrik {
namespace {

std::string modelPath(const std::string& name) { return std::string(HRIK_MODEL_DIR) + "/" + name + ".yaml"; }

TEST(ShippedModels, Load) {
  for (const char* name : {"justin", "lwr", "iiwa14"}) {
    LoadError err;
    auto m = loadModel(modelPath(name), &err);
    ASSERT_TRUE(m) << err.what();
  }
}

}  // namespace
}  // namespace hrik
