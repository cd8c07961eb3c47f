#include "sidecar_reader.h"

#include "hrik/loader/model_loader.h"
#include "yaml_reader.h"

namespace hrik::loader {

namespace {

bool readPassive(YamlReader& r, const YAML::Node& list, Sidecar& out) {
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    PassiveSpec p;
    p.element = "passive_joints[" + std::to_string(i) + "]";
    if (!r.onlyKeys(n, p.element, {"joint", "offset", "terms"})) return false;
    if (!r.string(n, "joint", p.element, p.joint)) return false;
    p.element = r.at(p.element + " '" + p.joint + "'", n);
    if (n["offset"] && !r.number(n["offset"], p.element + ".offset", p.offset)) return false;
    const YAML::Node terms = n["terms"];
    if (!terms || !terms.IsMap() || terms.size() == 0) {
      return r.fail(p.element + ".terms", n, "expected a mapping of source joint to coefficient");
    }
    for (const auto& kv : terms) {
      double c;
      const std::string src = kv.first.as<std::string>();
      if (!r.number(kv.second, p.element + ".terms." + src, c)) return false;
      p.terms.emplace_back(src, c);
    }
    out.passive.push_back(p);
  }
  return true;
}

bool readLimits(YamlReader& r, const YAML::Node& list, Sidecar& out) {
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    LimitTableSpec t;
    t.element = "variable_limits[" + std::to_string(i) + "]";
    if (!r.onlyKeys(n, t.element, {"depends_on", "joint", "table"})) return false;
    if (!r.string(n, "joint", t.element, t.joint) || !r.string(n, "depends_on", t.element, t.depends_on))
      return false;
    const YAML::Node table = n["table"];
    const std::string te = t.element + ".table";
    if (!table || !table.IsSequence()) return r.fail(te, n, "expected a list of [x, lower, upper] rows");
    for (size_t k = 0; k < table.size(); ++k) {
      const std::string re = te + "[" + std::to_string(k) + "]";
      const YAML::Node row = table[k];
      if (!row.IsSequence() || row.size() != 3) return r.fail(re, row, "expected [x, lower, upper]");
      std::array<double, 3> v;
      for (int c = 0; c < 3; ++c)
        if (!r.number(row[c], re, v[c])) return false;
      if (v[1] > v[2]) return r.fail(re, row, "lower limit above upper limit");
      if (!t.rows.empty() && !(v[0] > t.rows.back()[0])) return r.fail(re, row, "x values must increase");
      t.rows.push_back(v);
    }
    if (t.rows.size() < 2) return r.fail(te, table, "needs at least two rows");
    if (static_cast<int>(t.rows.size()) > kMaxLimitTablePoints) {
      return r.fail(te, table, "more rows than the capacity of " + std::to_string(kMaxLimitTablePoints));
    }
    t.element = r.at(t.element, n);
    out.limits.push_back(t);
  }
  return true;
}

bool readArms(YamlReader& r, const YAML::Node& list, Sidecar& out) {
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    ArmSpec a;
    a.element = "arms[" + std::to_string(i) + "]";
    if (!r.onlyKeys(n, a.element, {"joints", "name", "tcp"})) return false;
    if (!r.string(n, "name", a.element, a.name) || !r.string(n, "tcp", a.element, a.tcp)) return false;
    const YAML::Node joints = n["joints"];
    if (!joints || !joints.IsSequence() || joints.size() != kArmJoints) {
      return r.fail(a.element + ".joints", joints ? joints : n, "expected a list of exactly 7 joint names");
    }
    for (size_t k = 0; k < joints.size(); ++k) {
      const std::string je = a.element + ".joints[" + std::to_string(k) + "]";
      if (!joints[k].IsScalar()) return r.fail(je, joints[k], "expected a joint name");
      a.joints.push_back(joints[k].Scalar());
      a.joint_elements.push_back(r.at(je, joints[k]));
    }
    a.tcp_element = r.at(a.element + ".tcp", n["tcp"]);
    a.element = r.at(a.element + " '" + a.name + "'", n);
    out.arms.push_back(a);
  }
  return true;
}

bool readSidecarDocument(const std::string& path, Sidecar& out, ErrorSink& sink) {
  YAML::Node root;
  if (!loadYamlFile(path, "model file", sink, root)) return false;
  YamlReader r(path, sink);
  if (!root || !root.IsMap()) return sink.fail(path, "document", "expected a mapping at the top level");
  if (!r.onlyKeys(root, "config", {"arms", "name", "passive_joints", "srs_tolerance", "urdf", "variable_limits"}))
    return false;
  if (!r.string(root, "name", "config", out.name, false) || !r.string(root, "urdf", "config", out.urdf))
    return false;
  out.srs_tolerance = kDefaultSrsTolerance;
  if (root["srs_tolerance"]) {
    if (!r.number(root["srs_tolerance"], "srs_tolerance", out.srs_tolerance)) return false;
    if (!(out.srs_tolerance > 0.0)) return r.fail("srs_tolerance", root["srs_tolerance"], "must be positive");
  }
  YAML::Node passive, limits, arms;
  if (!r.sequence(root, "passive_joints", "config", passive) || !r.sequence(root, "variable_limits", "config", limits) ||
      !r.sequence(root, "arms", "config", arms))
    return false;
  return (!passive || readPassive(r, passive, out)) && (!limits || readLimits(r, limits, out)) &&
         (!arms || readArms(r, arms, out));
}

}  // namespace

bool readSidecar(const std::string& path, Sidecar& out, ErrorSink& sink) {
  return readGuarded(path, sink, [&] { return readSidecarDocument(path, out, sink); });
}

}  // namespace hrik::loader
