#pragma once
// No exception escapes a tool's main: run(tool, argc, argv, body) returns
// body's exit code, or reports what was thrown ("tool: error: ...") and
// returns 2, the code of start-up and I/O errors.
#include <cstdio>
#include <exception>

namespace hrik::tools {

template <class Body>
int guardedMain(const char* tool, int argc, char** argv, Body body) {
  try {
    return body(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: error: an unknown exception\n", tool);
  }
  return 2;
}

}  // namespace hrik::tools
