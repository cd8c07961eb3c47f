#include "hrik/loader/solver_config.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <sstream>

#include "load_error_sink.h"

namespace hrik {

namespace {

using loader::ErrorSink;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Shortest text that reads back to v, for messages.
std::string text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// Reads one mapping of the configuration with the key and its line in every
// message. Sections are read as `section.key`.
class ConfigReader {
 public:
  ConfigReader(const std::string& path, ErrorSink& sink) : path_(path), sink_(sink) {}

  std::string at(const std::string& element, const YAML::Node& n) const {
    const YAML::Mark mk = n.Mark();
    return mk.line >= 0 ? element + " (line " + std::to_string(mk.line + 1) + ")" : element;
  }
  bool fail(const std::string& element, const YAML::Node& n, const std::string& msg) {
    return sink_.fail(path_, at(element, n), msg);
  }

  // A missing section is an empty one: every key keeps its default.
  bool section(const YAML::Node& map, const std::string& element, const std::vector<std::string>& keys) {
    if (!map || map.IsNull()) return true;
    if (!map.IsMap()) return fail(element, map, "expected a mapping");
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      bool known = false;
      for (const std::string& s : keys) known = known || s == k;
      if (!known) {
        std::string list;
        for (const std::string& s : keys) list += (list.empty() ? "" : ", ") + s;
        return fail(join(element, k), kv.first, "unknown key (expected one of: " + list + ")");
      }
    }
    return true;
  }

  // An integer in [lo, hi].
  bool integer(const YAML::Node& map, const std::string& element, const char* key, int& out, long lo, long hi) {
    const YAML::Node n = map[key];
    if (!n) return true;
    const std::string e = join(element, key);
    long long v = 0;
    if (!wholeNumber(n, e, v)) return false;
    if (v < lo || v > hi) {
      const std::string range = hi == std::numeric_limits<int>::max()
                                    ? "must be at least " + std::to_string(lo)
                                    : "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
      return fail(e, n, std::to_string(v) + " is out of range: " + range);
    }
    out = static_cast<int>(v);
    return true;
  }

  bool unsignedInteger(const YAML::Node& map, const std::string& element, const char* key, std::uint64_t& out) {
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

  // A finite number above lo (or equal to it if lo_inclusive) and at most hi.
  bool real(const YAML::Node& map, const std::string& element, const char* key, double& out, double lo,
            bool lo_inclusive, double hi = kInf) {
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

  bool number(const YAML::Node& n, const std::string& element, double& out) {
    if (!n.IsScalar()) return fail(element, n, "expected a number");
    try {
      out = n.as<double>();
    } catch (const YAML::Exception&) {
      return fail(element, n, "'" + n.Scalar() + "' is not a number");
    }
    if (!std::isfinite(out)) return fail(element, n, "must be finite");
    return true;
  }

  static std::string join(const std::string& element, const std::string& key) {
    return element.empty() ? key : element + "." + key;
  }

 private:
  bool wholeNumber(const YAML::Node& n, const std::string& element, long long& out) {
    if (!n.IsScalar()) return fail(element, n, "expected an integer");
    const std::string& s = n.Scalar();
    char* end = nullptr;
    errno = 0;
    out = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
      return fail(element, n, "'" + s + "' is not an integer");
    if (out < std::numeric_limits<int>::min() || out > std::numeric_limits<int>::max())
      return fail(element, n, "'" + s + "' is too large");
    return true;
  }

  std::string path_;
  ErrorSink& sink_;
};

constexpr int kIntMax = std::numeric_limits<int>::max();
// A margin written in degrees, stored in radians: (v * pi) / 180 gives the
// defaults' own bits for 15.
bool degrees(ConfigReader& r, const YAML::Node& map, const std::string& element, const char* key, double& radians) {
  if (!map[key]) return true;
  double deg = 0;
  if (!r.real(map, element, key, deg, 0.0, false, 180.0)) return false;
  radians = deg * kPi / 180.0;
  return true;
}

bool readElbowPoints(ConfigReader& r, const YAML::Node& map, SolverConfig& out) {
  const std::string element = "whole_body.elbow_points";
  if (!map || map.IsNull()) return true;
  if (!map.IsMap()) return r.fail(element, map, "expected a mapping of arm name to [x, y, z]");
  for (const auto& kv : map) {
    ElbowPointConfig p;
    p.arm = kv.first.as<std::string>();
    const std::string e = element + "." + p.arm;
    const YAML::Node v = kv.second;
    if (!v.IsSequence() || v.size() != 3) return r.fail(e, v, "expected [x, y, z] in metres");
    for (int i = 0; i < 3; ++i)
      if (!r.number(v[i], e, p.point(i))) return false;
    p.element = r.at(e, kv.first);
    out.elbow_points.push_back(p);
  }
  return true;
}

bool noteElbowWeight(ConfigReader& r, const YAML::Node& weights, SolverConfig& out) {
  if (weights && weights.IsMap() && weights["c1_elbow"])
    out.elbow_weight_element = r.at("whole_body.weights.c1_elbow", weights["c1_elbow"]);
  return true;
}

// `<section>.derivatives`: one of `allowed`, by name (toString).
bool readDerivatives(ConfigReader& r, const YAML::Node& n, const std::string& section,
                     std::initializer_list<Derivatives> allowed, Derivatives& out) {
  const YAML::Node d = n["derivatives"];
  if (!d) return true;
  std::string names;
  for (const Derivatives a : allowed) names += std::string(names.empty() ? "" : ", ") + toString(a);
  const std::string key = section + ".derivatives";
  if (!d.IsScalar()) return r.fail(key, d, "expected one of: " + names);
  for (const Derivatives a : allowed) {
    if (d.Scalar() != toString(a)) continue;
    out = a;
    return true;
  }
  return r.fail(key, d, "'" + d.Scalar() + "' is not one of: " + names);
}

bool readWholeBody(ConfigReader& r, const YAML::Node& n, SolverConfig& out) {
  const std::string e = "whole_body";
  WholeBodyOptions& o = out.whole_body;
  if (!r.section(n, e,
                 {"max_iterations", "max_recovery_rounds", "cost_change_tolerance", "step_tolerance", "restarts", "seed",
                  "restart_search_levels", "restart_draws", "derivatives", "difference_step", "limit_margin_deg", "singular_margin", "reach_margin", "still_scale", "weights",
                  "elbow_points"}))
    return false;
  if (!n || n.IsNull()) return true;
  const std::string w = e + ".weights";
  const YAML::Node weights = n["weights"];
  return readDerivatives(r, n, e, {Derivatives::kImplicit, Derivatives::kFiniteDifferences}, o.derivatives) &&
         r.integer(n, e, "max_iterations", o.max_iterations, 1, kIntMax) &&
         r.integer(n, e, "max_recovery_rounds", o.max_recovery_rounds, 0, kIntMax) &&
         r.real(n, e, "cost_change_tolerance", o.cost_change_tolerance, 0.0, true, 1.0) &&
         r.real(n, e, "step_tolerance", o.step_tolerance, 0.0, true, 1.0) &&
         r.integer(n, e, "restarts", o.restarts, 0, kIntMax) && r.unsignedInteger(n, e, "seed", o.seed) &&
         r.integer(n, e, "restart_search_levels", o.restart_search_levels, 0, 16) &&
         r.integer(n, e, "restart_draws", o.restart_draws, 1, 100000) &&
         r.real(n, e, "difference_step", o.difference_step, 0.0, false, 0.1) &&
         degrees(r, n, e, "limit_margin_deg", o.limit_margin) &&
         r.real(n, e, "singular_margin", o.singular_margin, 0.0, false, 1.0) &&
         r.real(n, e, "reach_margin", o.reach_margin, 0.0, true, 1.0) &&
         r.real(n, e, "still_scale", o.still_scale, 0.0, false) &&
         r.section(weights, w,
                   {"reach", "beyond_limit", "c1_elbow", "c2_limits", "c3_motion", "c4_motion_still",
                    "c5_singular"}) &&
         (!weights || weights.IsNull() ||
          (r.real(weights, w, "reach", o.weight_reach, 0.0, true) &&
           r.real(weights, w, "beyond_limit", o.weight_beyond_limit, 0.0, true) &&
           r.real(weights, w, "c1_elbow", o.weight_elbow, 0.0, true) &&
           r.real(weights, w, "c2_limits", o.weight_limits, 0.0, true) &&
           r.real(weights, w, "c3_motion", o.weight_motion, 0.0, true) &&
           r.real(weights, w, "c4_motion_still", o.weight_motion_still, 0.0, true) &&
           r.real(weights, w, "c5_singular", o.weight_singular, 0.0, true))) &&
         readElbowPoints(r, n["elbow_points"], out) && noteElbowWeight(r, weights, out);
}

bool readArm(ConfigReader& r, const YAML::Node& n, SolverConfig& out) {
  const std::string e = "arm";
  ArmIkOptions& o = out.arm;
  if (!r.section(n, e,
                 {"max_iterations", "derivatives", "difference_step", "search_levels", "limit_margin_deg",
                  "singular_margin", "weights"}))
    return false;
  if (!n || n.IsNull()) return true;
  if (!readDerivatives(r, n, e, {Derivatives::kFiniteDifferences, Derivatives::kAutomatic}, o.derivatives))
    return false;
  const std::string w = e + ".weights";
  const YAML::Node weights = n["weights"];
  return r.integer(n, e, "max_iterations", o.max_iterations, 1, kIntMax) &&
         r.real(n, e, "difference_step", o.difference_step, 0.0, false, 0.1) &&
         r.integer(n, e, "search_levels", o.search_levels, 0, 16) &&
         degrees(r, n, e, "limit_margin_deg", o.limit_margin) &&
         r.real(n, e, "singular_margin", o.singular_margin, 0.0, false, 1.0) &&
         r.section(weights, w, {"c2_limits", "c3_motion", "c5_singular"}) &&
         (!weights || weights.IsNull() ||
          (r.real(weights, w, "c2_limits", o.weight_limits, 0.0, true) &&
           r.real(weights, w, "c3_motion", o.weight_motion, 0.0, true) &&
           r.real(weights, w, "c5_singular", o.weight_singular, 0.0, true)));
}

bool readTolerances(ConfigReader& r, const YAML::Node& n, SolverConfig& out) {
  const std::string e = "tolerances";
  ValidityTolerances& t = out.tolerances;
  return r.section(n, e, {"position", "rotation", "limits", "coupling"}) &&
         (!n || n.IsNull() ||
          (r.real(n, e, "position", t.position, 0.0, false) && r.real(n, e, "rotation", t.rotation, 0.0, false) &&
           r.real(n, e, "limits", t.limits, 0.0, true) && r.real(n, e, "coupling", t.coupling, 0.0, true)));
}

bool readVariant(ConfigReader& r, const YAML::Node& root, SolverConfig& out) {
  const YAML::Node v = root["variant"];
  if (!v) return true;
  std::string names;
  for (const SolverVariantName& n : kSolverVariants) names += (names.empty() ? "" : ", ") + std::string(n.name);
  if (!v.IsScalar()) return r.fail("variant", v, "expected one of: " + names);
  if (!solverVariantFromName(v.Scalar(), &out.variant))
    return r.fail("variant", v, "'" + v.Scalar() + "' is not one of: " + names);
  return true;
}

bool readDocument(const std::string& path, SolverConfig& out, ErrorSink& sink) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return sink.fail(path, "file", "cannot open the solver config file");
  } catch (const YAML::ParserException& e) {
    return sink.fail(path, "line " + std::to_string(e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  ConfigReader r(path, sink);
  if (root && !root.IsNull() && !root.IsMap())
    return sink.fail(path, "document", "expected a mapping at the top level");
  if (!root || root.IsNull()) return true;  // an empty file: all defaults
  if (!r.section(root, "", {"variant", "whole_body", "arm", "tolerances"}) || !readVariant(r, root, out) ||
      !readWholeBody(r, root["whole_body"], out) || !readArm(r, root["arm"], out) ||
      !readTolerances(r, root["tolerances"], out))
    return false;
  // Restarts are what makes the iterative variant; none would make it the plain one.
  if (out.variant == SolverVariant::kSubchainsIterative && out.whole_body.restarts < 1) {
    const YAML::Node body = root["whole_body"];
    const YAML::Node restarts = body["restarts"];  // present: only a configured 0 gets here
    return r.fail("whole_body.restarts", restarts ? restarts : root, "subchains-iterative needs at least 1 restart");
  }
  return true;
}

}  // namespace

bool loadSolverConfig(const std::string& path, SolverConfig* out, LoadError* error) {
  ErrorSink sink;
  SolverConfig c;
  c.file = path;
  bool ok = false;
  try {
    ok = readDocument(path, c, sink);
  } catch (const YAML::Exception& e) {  // anything the checks above did not foresee
    ok = sink.fail(path, e.mark.line >= 0 ? "line " + std::to_string(e.mark.line + 1) : "document", e.msg);
  }
  if (!ok) {
    if (error) *error = sink.error;
    return false;
  }
  *out = c;
  return true;
}

bool toSolverSettings(const SolverConfig& config, const Model& model, SolverSettings* out, LoadError* error) {
  SolverSettings s;
  s.variant = config.variant;
  s.whole_body = config.whole_body;
  s.arm = config.arm;
  s.whole_body.tolerances = config.tolerances;
  s.arm.tolerances = config.tolerances;
  s.nonlinear.tolerances = config.tolerances;
  std::array<bool, kMaxArms> has_point{};
  for (const ElbowPointConfig& p : config.elbow_points) {
    const int a = model.findArm(p.arm);
    if (a < 0) {
      std::string names;
      for (int k = 0; k < model.num_arms; ++k)
        names += (names.empty() ? "" : ", ") + std::string(model.arms[k].name.view());
      if (error) *error = {config.file, p.element, "model '" + std::string(model.name.view()) +
                                                       "' has no arm '" + p.arm + "' (its arms: " + names + ")"};
      return false;
    }
    s.whole_body.elbow_points[a] = p.point;
    has_point[a] = true;
  }
  // c1 pulls every arm's elbow to its point: a missing one would pull to the origin.
  if (s.whole_body.weight_elbow > 0.0) {
    for (int a = 0; a < model.num_arms; ++a) {
      if (has_point[a]) continue;
      if (error)
        *error = {config.file, config.elbow_weight_element.empty() ? "whole_body.weights.c1_elbow" : config.elbow_weight_element,
                  "is positive but whole_body.elbow_points has no point for arm '" +
                      std::string(model.arms[a].name.view()) + "'"};
      return false;
    }
  }
  *out = s;
  return true;
}

}  // namespace hrik
