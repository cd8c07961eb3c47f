#pragma once
// Reads one whole start-up file (a sidecar, a URDF,
// a solver configuration). Every way a path can be wrong is an error naming
// the file: a path that is not UTF-8, missing, a directory or another
// non-regular file, unreadable, empty, or larger than kMaxTextFileBytes.
// Nothing here throws. The loader reads its files through it; tools check
// their own inputs (target files, replays) the same way.
#include <cstdint>
#include <string>

#include "hrik/loader/model_loader.h"

namespace hrik::loader {

// Far above any robot description (the shipped Justin URDF is 13 kB), far
// below what would exhaust memory.
constexpr std::int64_t kMaxTextFileBytes = 16 * 1024 * 1024;

// `kind` names the file in messages ("config file", "URDF file", ...).
bool readTextFile(const std::string& path, const char* kind, std::string* text, LoadError* error);

// The same checks for a file the caller then reads itself (streamed inputs
// larger than a description may be), with its own size limit.
bool checkInputFile(const std::string& path, const char* kind, std::int64_t max_bytes, LoadError* error);

// The offset of the first byte of s that does not begin a UTF-8 sequence
// (a broken, overlong or truncated one) or is NUL; npos if s is all text.
std::size_t firstNonText(const std::string& s);

// The path as it can be printed: bytes that are not UTF-8 as \xNN.
std::string printablePath(const std::string& path);

}  // namespace hrik::loader
