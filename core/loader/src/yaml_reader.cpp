#include "yaml_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <utility>

namespace hrik::loader {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Shortest text that reads back to v, for messages.
std::string text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string list(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

}  // namespace

std::string YamlReader::at(const std::string& element, const YAML::Node& n) const {
  const YAML::Mark mk = n.Mark();
  return mk.line >= 0 ? element + " (line " + std::to_string(mk.line + 1) + ")" : element;
}

bool YamlReader::fail(const std::string& element, const YAML::Node& n, const std::string& message) {
  return sink_.fail(path_, at(element, n), message);
}

std::string YamlReader::join(const std::string& element, const std::string& key) {
  return element.empty() ? key : element + "." + key;
}

bool YamlReader::onlyKeys(const YAML::Node& map, const std::string& element, const std::vector<std::string>& keys) {
  if (!map.IsMap()) return fail(element, map, "expected a mapping");
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    bool known = false;
    for (const std::string& s : keys) known = known || s == k;
    if (!known) return fail(join(element, k), kv.first, "unknown key (expected one of: " + list(keys) + ")");
  }
  return distinctKeys(map, element);
}

bool YamlReader::distinctKeys(const YAML::Node& map, const std::string& element) {
  std::vector<std::pair<std::string, YAML::Node>> seen;  // a YAML parser keeps one of a repeated key
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    for (const auto& [name, node] : seen)
      if (name == k)
        return fail(join(element, k), kv.first,
                    "given twice (first on line " + std::to_string(node.Mark().line + 1) + "): which one is meant?");
    seen.emplace_back(k, kv.first);
  }
  return true;
}

bool YamlReader::section(const YAML::Node& map, const std::string& element, const std::vector<std::string>& keys) {
  return !map || map.IsNull() || onlyKeys(map, element, keys);
}

bool YamlReader::string(const YAML::Node& map, const std::string& key, const std::string& element, std::string& out,
                        bool required) {
  const YAML::Node n = map[key];
  if (!n) return required ? fail(join(element, key), map, "missing") : true;
  if (!n.IsScalar() || n.Scalar().empty()) return fail(join(element, key), n, "expected a non-empty name");
  out = n.Scalar();
  return true;
}

bool YamlReader::sequence(const YAML::Node& map, const std::string& key, const std::string& element, YAML::Node& out) {
  const YAML::Node n = map[key];
  if (!n) return true;  // optional lists
  if (!n.IsSequence()) return fail(join(element, key), n, "expected a list");
  out.reset(n);
  return true;
}

bool YamlReader::integer(const YAML::Node& map, const std::string& element, const char* key, int& out, long lo,
                         long hi) {
  const YAML::Node n = map[key];
  if (!n) return true;
  const std::string e = join(element, key);
  if (!n.IsScalar()) return fail(e, n, "expected an integer");
  const std::string& s = n.Scalar();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) return fail(e, n, "'" + s + "' is not an integer");
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    return fail(e, n, "'" + s + "' is too large");
  if (v < lo || v > hi) {
    const std::string range = hi == std::numeric_limits<int>::max()
                                  ? "must be at least " + std::to_string(lo)
                                  : "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    return fail(e, n, std::to_string(v) + " is out of range: " + range);
  }
  out = static_cast<int>(v);
  return true;
}

bool YamlReader::unsignedInteger(const YAML::Node& map, const std::string& element, const char* key,
                                 std::uint64_t& out) {
  const YAML::Node n = map[key];
  if (!n) return true;
  const std::string e = join(element, key);
  if (!n.IsScalar()) return fail(e, n, "expected a non-negative integer");
  const std::string& s = n.Scalar();
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || s[0] == '-' || s[0] == '+' || end != s.c_str() + s.size() || errno == ERANGE)
    return fail(e, n, "'" + s + "' is not a non-negative 64-bit integer");
  out = v;
  return true;
}

bool YamlReader::real(const YAML::Node& map, const std::string& element, const char* key, double& out, double lo,
                      bool lo_inclusive, double hi) {
  const YAML::Node n = map[key];
  if (!n) return true;
  const std::string e = join(element, key);
  double v = 0;
  if (!number(n, e, v)) return false;
  const bool above = lo_inclusive ? v >= lo : v > lo;
  if (!above || v > hi) {
    std::string range;
    if (hi == kInf) {
      range = lo == 0.0 ? (lo_inclusive ? "must not be negative" : "must be positive")
                        : std::string("must be ") + (lo_inclusive ? ">= " : "> ") + text(lo);
    } else {
      range = std::string("must be in ") + (lo_inclusive ? "[" : "(") + text(lo) + ", " + text(hi) + "]";
    }
    return fail(e, n, text(v) + " is out of range: " + range);
  }
  out = v;
  return true;
}

bool YamlReader::number(const YAML::Node& n, const std::string& element, double& out) {
  if (!n.IsScalar()) return fail(element, n, "expected a number");
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return fail(element, n, "'" + n.Scalar() + "' is not a number");
  }
  if (!std::isfinite(out)) return fail(element, n, "must be finite");
  return true;
}

bool loadYamlFile(const std::string& path, const char* kind, ErrorSink& sink, YAML::Node& root) {
  std::string text;
  LoadError error;
  if (!readTextFile(path, kind, &text, &error)) return sink.fail(error);
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    return sink.fail(path, "line " + std::to_string(e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  return true;
}

}  // namespace hrik::loader
