// One libFuzzer binary per target: HRIK_FUZZ_ENTRY names its function.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return hrik::fuzz::HRIK_FUZZ_ENTRY(data, size);
}
