// Every fuzz target on its seed corpus and on every input that once broke
// it (tests/fuzz/regressions/<target>/): in the normal and sanitized builds,
// so a fixed crash stays fixed without libFuzzer.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_targets.h"

namespace hrik::fuzz {
namespace {

namespace fs = std::filesystem;

}  // namespace

// Test names and messages show the target's name.
void PrintTo(const Target& t, std::ostream* os) { *os << t.name; }

namespace {

class FuzzReplay : public ::testing::TestWithParam<Target> {};

int replay(const Target& t, const fs::path& dir) {
  int n = 0;
  if (!fs::is_directory(dir)) return 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(entry.path().string());
    EXPECT_EQ(t.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
    ++n;
  }
  return n;
}

TEST_P(FuzzReplay, SeedCorpusAndRegressions) {
  const fs::path root(HRIK_FUZZ_DIR);
  EXPECT_GE(replay(GetParam(), root / "corpus" / GetParam().name), 2) << "a seed corpus for " << GetParam().name;
  replay(GetParam(), root / "regressions" / GetParam().name);
  // And the degenerate inputs.
  const std::uint8_t zeros[64] = {};
  for (std::size_t n : {0, 1, 7, 8, 9, 64}) EXPECT_EQ(GetParam().run(zeros, n), 0);
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(kTargets),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace hrik::fuzz
