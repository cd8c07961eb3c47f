#pragma once
// Internal to the loader: reading the start-up YAML files (the sidecar and the
// solver configuration). Every message names the file, the element with its
// line, and what is wrong; the first error wins (ErrorSink).
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "hrik/loader/text_file.h"
#include "load_error_sink.h"

namespace hrik::loader {

class YamlReader {
 public:
  YamlReader(const std::string& path, ErrorSink& sink) : path_(path), sink_(sink) {}

  // "element (line n)", or the element alone where the node has no line.
  std::string at(const std::string& element, const YAML::Node& n) const;
  // Records the error; always false, so callers can `return r.fail(...)`.
  bool fail(const std::string& element, const YAML::Node& n, const std::string& message);

  // A mapping whose keys are all in `keys` (listed in this order when one is not).
  bool onlyKeys(const YAML::Node& map, const std::string& element, const std::vector<std::string>& keys);
  // No key of the mapping given twice (onlyKeys checks it too).
  bool distinctKeys(const YAML::Node& map, const std::string& element);
  // The same, but a missing or empty section is fine: every key keeps its default.
  bool section(const YAML::Node& map, const std::string& element, const std::vector<std::string>& keys);

  // Readers of map[key]: true and `out` untouched when the key is missing
  // (unless required), false with a message when its value is wrong.
  bool string(const YAML::Node& map, const std::string& key, const std::string& element, std::string& out,
              bool required = true);
  bool sequence(const YAML::Node& map, const std::string& key, const std::string& element, YAML::Node& out);
  // An integer in [lo, hi].
  bool integer(const YAML::Node& map, const std::string& element, const char* key, int& out, long lo, long hi);
  bool unsignedInteger(const YAML::Node& map, const std::string& element, const char* key, std::uint64_t& out);
  // A finite number above lo (or equal to it if lo_inclusive) and at most hi.
  bool real(const YAML::Node& map, const std::string& element, const char* key, double& out, double lo,
            bool lo_inclusive, double hi = std::numeric_limits<double>::infinity());

  // A finite number.
  bool number(const YAML::Node& n, const std::string& element, double& out);

  // "element.key", or key alone at the top level.
  static std::string join(const std::string& element, const std::string& key);

 private:
  std::string path_;
  ErrorSink& sink_;
};

// Reads the file through readTextFile (every check of the path, named by
// `kind`, e.g. "config file") and parses it; false with the message otherwise.
bool loadYamlFile(const std::string& path, const char* kind, ErrorSink& sink, YAML::Node& root);

// Runs read() and turns any YAML exception it did not foresee (a check that
// is missing) into a message naming the file and line: none escapes.
template <class Read>
bool readGuarded(const std::string& path, ErrorSink& sink, Read&& read) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    return sink.fail(path, e.mark.line >= 0 ? "line " + std::to_string(e.mark.line + 1) : "document", e.msg);
  } catch (const std::exception& e) {  // out of memory, or a library's exception nobody foresaw
    return sink.fail(printablePath(path), "file", std::string("cannot load: ") + e.what());
  }
}

}  // namespace hrik::loader
