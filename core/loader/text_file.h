#pragma once
// Internal to the loader: reads one whole start-up file (a sidecar, a URDF,
// a solver configuration). Every way a path can be wrong is an error naming
// the file: a path that is not UTF-8, missing, a directory or another
// non-regular file, unreadable, empty, or larger than kMaxTextFileBytes.
// Nothing here throws.
#include <cstdint>
#include <string>

#include "load_error_sink.h"

namespace hrik::loader {

// Far above any robot description (the shipped Justin URDF is 13 kB), far
// below what would exhaust memory.
constexpr std::int64_t kMaxTextFileBytes = 16 * 1024 * 1024;

// `kind` names the file in messages ("config file", "URDF file", ...).
bool readTextFile(const std::string& path, const char* kind, std::string* text, ErrorSink& sink);

// The same checks for a file the caller then reads itself (streamed inputs
// larger than a description may be), with its own size limit.
bool checkInputFile(const std::string& path, const char* kind, std::int64_t max_bytes, ErrorSink& sink);

// The path as it can be printed: bytes that are not UTF-8 as \xNN.
std::string printablePath(const std::string& path);

}  // namespace hrik::loader
