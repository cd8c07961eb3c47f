#pragma once
// Internal to the loader: a first-error-wins record of what went wrong.
#include <string>

#include "hrik/loader/model_loader.h"

namespace hrik::loader {

struct ErrorSink {
  LoadError error;
  bool failed = false;
  // Always returns false so callers can `return sink.fail(...)`.
  bool fail(const std::string& file, const std::string& element, const std::string& message) {
    if (!failed) error = {file, element, message}, failed = true;
    return false;
  }
  bool fail(const LoadError& e) { return fail(e.file, e.element, e.message); }
};

}  // namespace hrik::loader
