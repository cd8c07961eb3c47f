#include "hrik/loader/solver_config.h"

#include <initializer_list>
#include <limits>

#include "yaml_reader.h"

namespace hrik {

namespace {

using loader::ErrorSink;
using loader::YamlReader;

constexpr int kIntMax = std::numeric_limits<int>::max();
// One LM run is a stage the deadline cannot cut (it is checked between
// stages): these bound it. 100 iterations of Justin's whole body take about
// 1 ms, half the IK task's default deadline.
constexpr int kMaxLmIterations = 100;
constexpr int kMaxRecoveryRounds = 100;

bool readElbowPoints(YamlReader& r, const YAML::Node& map, SolverConfig& out) {
  const std::string element = "criteria.elbow_points";
  if (!map || map.IsNull()) return true;
  if (!map.IsMap()) return r.fail(element, map, "expected a mapping of arm name to [x, y, z]");
  if (!r.distinctKeys(map, element)) return false;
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

bool noteElbowWeight(YamlReader& r, const YAML::Node& weights, SolverConfig& out) {
  if (weights && weights.IsMap() && weights["c1_elbow"])
    out.elbow_weight_element = r.at("criteria.weights.c1_elbow", weights["c1_elbow"]);
  return true;
}

// One row of kCriteriaKeys. A margin written in degrees is stored in
// radians: (v * pi) / 180 gives the default's own bits for 15.
bool readCriteriaKey(YamlReader& r, const YAML::Node& map, const std::string& element, const CriteriaKey& k,
                     Criteria& out) {
  double& v = out.*(k.member);
  if (!k.degrees) return r.real(map, element, k.key, v, k.lower, k.lower_inclusive, k.upper);
  if (!map[k.key]) return true;
  double deg = 0;
  if (!r.real(map, element, k.key, deg, k.lower, k.lower_inclusive, k.upper)) return false;
  v = deg * kPi / 180.0;
  return true;
}

// `criteria`: kCriteriaKeys, its `weights`, and the elbow points.
bool readCriteria(YamlReader& r, const YAML::Node& n, SolverConfig& out) {
  const std::string e = "criteria", w = e + ".weights";
  std::vector<std::string> keys, weight_keys;
  for (const CriteriaKey& k : kCriteriaKeys) (k.weight ? weight_keys : keys).push_back(k.key);
  keys.push_back("weights");
  keys.push_back("elbow_points");
  if (!r.section(n, e, keys)) return false;
  if (!n || n.IsNull()) return true;
  const YAML::Node weights = n["weights"];
  if (!r.section(weights, w, weight_keys)) return false;
  for (const CriteriaKey& k : kCriteriaKeys) {
    if (k.weight && (!weights || weights.IsNull())) continue;
    if (!readCriteriaKey(r, k.weight ? weights : n, k.weight ? w : e, k, out.criteria)) return false;
  }
  return readElbowPoints(r, n["elbow_points"], out) && noteElbowWeight(r, weights, out);
}

// `<section>.derivatives`: one of `allowed`, by name (toString).
bool readDerivatives(YamlReader& r, const YAML::Node& n, const std::string& section,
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

bool readWholeBody(YamlReader& r, const YAML::Node& n, SolverConfig& out) {
  const std::string e = "whole_body";
  WholeBodyOptions& o = out.whole_body;
  if (!r.section(n, e,
                 {"max_iterations", "max_recovery_rounds", "restoration_rounds", "cost_change_tolerance",
                  "step_tolerance", "restarts", "seed", "restart_search_levels", "restart_draws", "derivatives",
                  "difference_step", "acquisition_levels", "acquisition_torsos"}))
    return false;
  if (!n || n.IsNull()) return true;
  return readDerivatives(r, n, e, {Derivatives::kImplicit, Derivatives::kFiniteDifferences}, o.derivatives) &&
         r.integer(n, e, "max_iterations", o.max_iterations, 1, kMaxLmIterations) &&
         r.integer(n, e, "max_recovery_rounds", o.max_recovery_rounds, 0, kMaxRecoveryRounds) &&
         r.integer(n, e, "restoration_rounds", o.restoration_rounds, 0, 16) &&
         r.real(n, e, "cost_change_tolerance", o.cost_change_tolerance, 0.0, true, 1.0) &&
         r.real(n, e, "step_tolerance", o.step_tolerance, 0.0, true, 1.0) &&
         r.integer(n, e, "restarts", o.restarts, 0, kIntMax) && r.unsignedInteger(n, e, "seed", o.seed) &&
         r.integer(n, e, "restart_search_levels", o.restart_search_levels, 0, 16) &&
         r.integer(n, e, "restart_draws", o.restart_draws, 1, 100000) &&
         r.real(n, e, "difference_step", o.difference_step, 0.0, false, 0.1) &&
         r.integer(n, e, "acquisition_levels", o.acquisition_levels, 0, 16) &&
         r.integer(n, e, "acquisition_torsos", o.acquisition_torsos, 0, kMaxAcquisitionTorsos);
}

bool readArm(YamlReader& r, const YAML::Node& n, SolverConfig& out) {
  const std::string e = "arm";
  ArmIkOptions& o = out.arm;
  if (!r.section(n, e, {"max_iterations", "derivatives", "difference_step", "search_levels", "acquisition_levels"}))
    return false;
  if (!n || n.IsNull()) return true;
  return readDerivatives(r, n, e, {Derivatives::kFiniteDifferences, Derivatives::kAutomatic}, o.derivatives) &&
         r.integer(n, e, "max_iterations", o.max_iterations, 1, kMaxLmIterations) &&
         r.real(n, e, "difference_step", o.difference_step, 0.0, false, 0.1) &&
         r.integer(n, e, "search_levels", o.search_levels, 0, 16) &&
         r.integer(n, e, "acquisition_levels", o.acquisition_levels, 0, 16);
}

bool readTolerances(YamlReader& r, const YAML::Node& n, SolverConfig& out) {
  const std::string e = "tolerances";
  ValidityTolerances& t = out.tolerances;
  return r.section(n, e, {"position", "rotation", "limits", "coupling"}) &&
         (!n || n.IsNull() ||
          (r.real(n, e, "position", t.position, 0.0, false) && r.real(n, e, "rotation", t.rotation, 0.0, false) &&
           r.real(n, e, "limits", t.limits, 0.0, true) && r.real(n, e, "coupling", t.coupling, 0.0, true)));
}

bool readTracking(YamlReader& r, const YAML::Node& n, SolverConfig& out) {
  const std::string e = "tracking";
  Continuity& c = out.tracking;
  return r.section(n, e, {"max_step", "velocity_share"}) &&
         (!n || n.IsNull() ||
          (r.real(n, e, "max_step", c.max_step, 0.0, false) &&
           r.real(n, e, "velocity_share", c.velocity_share, 0.0, false, 1.0)));
}

bool readVariant(YamlReader& r, const YAML::Node& root, SolverConfig& out) {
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
  if (!loader::loadYamlFile(path, "solver config file", sink, root)) return false;
  YamlReader r(path, sink);
  if (root && !root.IsNull() && !root.IsMap())
    return sink.fail(path, "document", "expected a mapping at the top level");
  if (!root || root.IsNull()) return true;  // an empty file: all defaults
  if (!r.section(root, "", {"variant", "criteria", "whole_body", "arm", "tolerances", "tracking"}) ||
      !readVariant(r, root, out) || !readCriteria(r, root["criteria"], out) ||
      !readWholeBody(r, root["whole_body"], out) || !readArm(r, root["arm"], out) ||
      !readTolerances(r, root["tolerances"], out) || !readTracking(r, root["tracking"], out))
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
  const bool ok = loader::readGuarded(path, sink, [&] { return readDocument(path, c, sink); });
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
  s.criteria = config.criteria;
  s.whole_body = config.whole_body;
  s.arm = config.arm;
  s.whole_body.tolerances = config.tolerances;
  s.arm.tolerances = config.tolerances;
  s.nonlinear.tolerances = config.tolerances;
  s.continuity = config.tracking;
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
    s.criteria.elbow_points[a] = p.point;
    has_point[a] = true;
  }
  // c1 pulls every arm's elbow to its point: a missing one would pull to the origin.
  if (s.criteria.weight_elbow > 0.0) {
    for (int a = 0; a < model.num_arms; ++a) {
      if (has_point[a]) continue;
      if (error)
        *error = {config.file, config.elbow_weight_element.empty() ? "criteria.weights.c1_elbow" : config.elbow_weight_element,
                  "is positive but criteria.elbow_points has no point for arm '" +
                      std::string(model.arms[a].name.view()) + "'"};
      return false;
    }
  }
  *out = s;
  return true;
}

}  // namespace hrik
