#include "sidecar_reader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "hrik/loader/model_loader.h"

namespace hrik::loader {

namespace {

// Reads one YAML document with the file name and line in every message.
class Reader {
 public:
  Reader(const std::string& path, ErrorSink& sink) : path_(path), sink_(sink) {}

  std::string at(const std::string& element, const YAML::Node& n) const {
    const YAML::Mark mk = n.Mark();
    return mk.line >= 0 ? element + " (line " + std::to_string(mk.line + 1) + ")" : element;
  }
  bool fail(const std::string& element, const YAML::Node& n, const std::string& msg) {
    return sink_.fail(path_, at(element, n), msg);
  }

  bool onlyKeys(const YAML::Node& map, const std::string& element, const std::set<std::string>& keys) {
    if (!map.IsMap()) return fail(element, map, "expected a mapping");
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!keys.count(k)) {
        std::string known;
        for (const auto& s : keys) known += (known.empty() ? "" : ", ") + s;
        return fail(element + "." + k, kv.first, "unknown key (expected one of: " + known + ")");
      }
    }
    return true;
  }

  bool string(const YAML::Node& map, const std::string& key, const std::string& element, std::string& out,
              bool required = true) {
    const YAML::Node n = map[key];
    if (!n) return required ? fail(element + "." + key, map, "missing") : true;
    if (!n.IsScalar() || n.Scalar().empty()) return fail(element + "." + key, n, "expected a non-empty name");
    out = n.Scalar();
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

  bool sequence(const YAML::Node& map, const std::string& key, const std::string& element, YAML::Node& out) {
    const YAML::Node n = map[key];
    if (!n) return true;  // optional lists
    if (!n.IsSequence()) return fail(element + "." + key, n, "expected a list");
    out.reset(n);
    return true;
  }

 private:
  std::string path_;
  ErrorSink& sink_;
};

bool readPassive(Reader& r, const YAML::Node& list, Sidecar& out) {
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

bool readLimits(Reader& r, const YAML::Node& list, Sidecar& out) {
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    LimitTableSpec t;
    t.element = "variable_limits[" + std::to_string(i) + "]";
    if (!r.onlyKeys(n, t.element, {"joint", "depends_on", "table"})) return false;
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

bool readArms(Reader& r, const YAML::Node& list, Sidecar& out) {
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    ArmSpec a;
    a.element = "arms[" + std::to_string(i) + "]";
    if (!r.onlyKeys(n, a.element, {"name", "joints", "tcp"})) return false;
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

}  // namespace

bool readSidecarDocument(const std::string& path, Sidecar& out, ErrorSink& sink) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return sink.fail(path, "file", "cannot open the config file");
  } catch (const YAML::ParserException& e) {
    return sink.fail(path, "line " + std::to_string(e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  Reader r(path, sink);
  if (!root || !root.IsMap()) return sink.fail(path, "document", "expected a mapping at the top level");
  if (!r.onlyKeys(root, "config", {"name", "urdf", "srs_tolerance", "passive_joints", "variable_limits", "arms"}))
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

bool readSidecar(const std::string& path, Sidecar& out, ErrorSink& sink) {
  try {
    return readSidecarDocument(path, out, sink);
  } catch (const YAML::Exception& e) {  // anything the checks above did not foresee
    return sink.fail(path, e.mark.line >= 0 ? "line " + std::to_string(e.mark.line + 1) : "document", e.msg);
  }
}

}  // namespace hrik::loader
