#include "hrik/loader/model_loader.h"

#include <cstdio>
#include <filesystem>
#include <tuple>
#include <vector>

#include "hrik/model/kinematics.h"
#include "hrik/srs/geometry.h"
#include "sidecar_reader.h"
#include "hrik/loader/text_file.h"
#include "urdf_reader.h"

namespace hrik {

std::string LoadError::what() const { return file + ": " + element + ": " + message; }

namespace {

using loader::ErrorSink;

std::string named(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }

// A length for a message: 3 significant digits at any scale (std::to_string
// prints 1e-7 as "0.000000").
std::string metres(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g m", x);
  return buf;
}

bool addPassive(const std::string& file, const std::string& element, const std::string& joint,
                const std::vector<std::pair<std::string, double>>& terms, double offset, Model& m,
                ErrorSink& sink) {
  const int j = m.findJoint(joint);
  if (j < 0) return sink.fail(file, element, named("joint", joint) + " is not a moving joint of the URDF");
  if (m.joints[j].passive) return sink.fail(file, element, named("joint", joint) + " is declared passive twice");
  if (m.num_passive >= kMaxPassiveJoints) {
    return sink.fail(file, element, "more passive joints than the capacity of " + std::to_string(kMaxPassiveJoints));
  }
  PassiveCoupling& c = m.passive[m.num_passive];
  c = PassiveCoupling();
  c.joint = j;
  c.offset = offset;
  for (const auto& [source, coeff] : terms) {
    const int s = m.findJoint(source);
    if (s < 0) return sink.fail(file, element, "source " + named("joint", source) + " is not a moving joint");
    if (s == j) return sink.fail(file, element, "a passive joint cannot depend on itself");
    for (int i = 0; i < c.num_terms; ++i)
      if (c.source[i] == s) return sink.fail(file, element, "source " + named("joint", source) + " is listed twice");
    c.source[c.num_terms] = s;
    c.coeff[c.num_terms] = coeff;
    ++c.num_terms;
  }
  m.joints[j].passive = true;
  ++m.num_passive;
  return true;
}

// Where each coupling was declared (URDF <mimic> or sidecar entry).
struct Declared {
  std::string file, element;
};

// Couplings are evaluated in order from the active joints: a passive joint
// may not be a source of another.
bool checkPassiveSources(const std::vector<Declared>& where, const Model& m, ErrorSink& sink) {
  for (int k = 0; k < m.num_passive; ++k)
    for (int i = 0; i < m.passive[k].num_terms; ++i)
      if (m.joints[m.passive[k].source[i]].passive) {
        return sink.fail(where[k].file, where[k].element,
                         "depends on passive " + named("joint", m.joints[m.passive[k].source[i]].name.c_str()) +
                             "; couplings must depend on active joints only");
      }
  return true;
}

bool addLimitTable(const std::string& file, const loader::LimitTableSpec& t, Model& m, ErrorSink& sink) {
  const int j = m.findJoint(t.joint), x = m.findJoint(t.depends_on);
  if (j < 0) return sink.fail(file, t.element, named("joint", t.joint) + " is not a moving joint of the URDF");
  if (x < 0) return sink.fail(file, t.element, named("joint", t.depends_on) + " is not a moving joint of the URDF");
  if (x == j) return sink.fail(file, t.element, "a joint's limits cannot depend on itself");
  if (m.num_variable_limits >= kMaxVariableLimits) {
    return sink.fail(file, t.element, "more variable limits than the capacity of " + std::to_string(kMaxVariableLimits));
  }
  VariableLimit& v = m.variable_limits[m.num_variable_limits++];
  v = VariableLimit();
  v.joint = j;
  v.depends_on = x;
  for (const auto& row : t.rows) {
    v.x[v.num_points] = row[0];
    v.lower[v.num_points] = row[1];
    v.upper[v.num_points] = row[2];
    ++v.num_points;
  }
  return true;
}

// True if `descendant` hangs below `ancestor` through fixed joints only.
bool rigidlyBelow(const Model& m, int descendant, int ancestor) {
  for (int l = descendant; l != ancestor; l = m.links[l].parent) {
    if (l <= 0 || m.links[l].kind != JointKind::kFixed) return false;
  }
  return true;
}

bool addArm(const std::string& file, const loader::ArmSpec& spec, double tol, const LinkFrames<double>& zero,
            Model& m, ErrorSink& sink) {
  if (m.num_arms >= kMaxArms) return sink.fail(file, spec.element, "more arms than the capacity of " + std::to_string(kMaxArms));
  if (m.findArm(spec.name) >= 0) return sink.fail(file, spec.element, "arm name used twice");
  Arm& arm = m.arms[m.num_arms];
  arm = Arm();
  if (!arm.name.assign(spec.name)) return sink.fail(file, spec.element, "arm name longer than " + std::to_string(kMaxNameLength) + " characters");
  for (int k = 0; k < kArmJoints; ++k) {
    const int j = m.findJoint(spec.joints[k]);
    const std::string& el = spec.joint_elements[k];
    if (j < 0) {
      const std::string& n = spec.joints[k];
      for (int l = 1; l < m.num_links; ++l)
        if (m.links[l].joint_name == n)
          return sink.fail(file, el, named("joint", n) + " is fixed; arm joints must be revolute");
      return sink.fail(file, el, named("joint", n) + " does not exist in the URDF");
    }
    if (m.joints[j].passive) return sink.fail(file, el, named("joint", spec.joints[k]) + " is passive; arm joints must be active");
    for (int a = 0; a < m.num_arms; ++a)
      for (int q : m.arms[a].joint)
        if (q == j) return sink.fail(file, el, named("joint", spec.joints[k]) + " already belongs to another arm");
    arm.joint[k] = j;
    arm.joint_link[k] = m.joints[j].link;
    if (k > 0 && !rigidlyBelow(m, m.links[arm.joint_link[k]].parent, arm.joint_link[k - 1])) {
      return sink.fail(file, el, named("joint", spec.joints[k]) + " does not follow " + named("joint", spec.joints[k - 1]) +
                                     " directly (only fixed joints may stand between arm joints)");
    }
  }
  arm.base_link = m.links[arm.joint_link[0]].parent;
  arm.tcp_link = m.findLink(spec.tcp);
  if (arm.tcp_link < 0) return sink.fail(file, spec.tcp_element, named("link", spec.tcp) + " does not exist in the URDF");
  if (!rigidlyBelow(m, arm.tcp_link, arm.joint_link[6])) {
    return sink.fail(file, spec.tcp_element, named("link", spec.tcp) + " is not rigidly attached after the 7th joint");
  }

  // Zero-configuration geometry in the arm base frame.
  const Pose<double> base_inv = zero[arm.base_link].inverse();
  SrsGeometry& g = arm.geometry;
  Eigen::Vector3d point[kArmJoints];
  for (int k = 0; k < kArmJoints; ++k) {
    const Pose<double> f = base_inv * zero[arm.joint_link[k]];
    g.axis[k] = f.R * m.links[arm.joint_link[k]].axis;
    point[k] = f.p;
  }
  g.tcp0 = base_inv * zero[arm.tcp_link];
  const LineMeeting s = meetingPoint(point, g.axis, 3);
  const LineMeeting w = meetingPoint(point + 4, g.axis + 4, 3);
  auto names = [&spec](int a) { return spec.joints[a] + ", " + spec.joints[a + 1] + ", " + spec.joints[a + 2]; };
  for (const auto& [meet, first, what] : {std::tuple{s, 0, "shoulder"}, std::tuple{w, 4, "wrist"}}) {
    if (!meet.well_defined || meet.max_distance > tol) {
      return sink.fail(file, spec.element,
                       std::string("not S-R-S: the axes of ") + names(first) + " (" + what + ") do not meet in one point" +
                           (meet.well_defined ? " (miss " + metres(meet.max_distance) + " > tolerance " + metres(tol) + ")"
                                              : " (they are parallel)"));
    }
    for (int k = first; k < first + 2; ++k)
      if (std::abs(g.axis[k].dot(g.axis[k + 1])) > 1.0 - 1e-9) {
        return sink.fail(file, spec.element, "not S-R-S: consecutive axes of " + spec.joints[k] + " and " +
                                                 spec.joints[k + 1] + " are parallel");
      }
  }
  g.shoulder = s.point;
  g.wrist = w.point;
  g.elbow = point[3] + g.axis[3] * g.axis[3].dot(g.shoulder - point[3]);
  if ((g.elbow - g.shoulder).norm() < tol ||
      (g.wrist - point[3] - g.axis[3] * g.axis[3].dot(g.wrist - point[3])).norm() < tol) {
    return sink.fail(file, spec.element, "not S-R-S: the axis of " + spec.joints[3] +
                                             " passes through the shoulder or wrist centre (no elbow)");
  }
  const Pose<double> link4_inv = (base_inv * zero[arm.joint_link[3]]).inverse();
  g.elbow_in_link4 = link4_inv * g.elbow;
  g.wrist_in_link4 = link4_inv * g.wrist;
  completeSrsGeometry(g);
  if (!(g.reach_amp > 1e-9)) {
    return sink.fail(file, spec.element, "not S-R-S: the elbow joint does not change the shoulder-wrist distance");
  }
  ++m.num_arms;
  return true;
}

}  // namespace

namespace {

std::unique_ptr<Model> loadModelOrThrow(const std::string& config_path, LoadError* error) {
  ErrorSink sink;
  auto fail = [&]() -> std::unique_ptr<Model> {
    if (error) *error = sink.error;
    return nullptr;
  };
  loader::Sidecar sidecar;
  if (!loader::readSidecar(config_path, sidecar, sink)) return fail();

  std::filesystem::path urdf_path(sidecar.urdf);
  if (urdf_path.is_relative()) urdf_path = std::filesystem::path(config_path).parent_path() / urdf_path;

  auto m = std::make_unique<Model>();
  std::vector<loader::MimicSpec> mimics;
  if (!loader::readUrdfTree(urdf_path.string(), *m, mimics, sink)) return fail();
  if (!sidecar.name.empty() && !m->name.assign(sidecar.name)) {
    sink.fail(config_path, "name", "name too long");
    return fail();
  }
  std::vector<Declared> where;
  for (const auto& mim : mimics) {
    where.push_back({urdf_path.string(), named("joint", mim.joint) + " <mimic>"});
    if (!addPassive(where.back().file, where.back().element, mim.joint, {{mim.source, mim.multiplier}}, mim.offset, *m,
                    sink))
      return fail();
  }
  for (const auto& p : sidecar.passive) {
    where.push_back({config_path, p.element});
    if (!addPassive(config_path, p.element, p.joint, p.terms, p.offset, *m, sink)) return fail();
  }
  if (!checkPassiveSources(where, *m, sink)) return fail();
  for (const auto& t : sidecar.limits)
    if (!addLimitTable(config_path, t, *m, sink)) return fail();

  JointVector<double> zeros{};
  LinkFrames<double> frames;
  forwardKinematics(*m, zeros.data(), frames.data());
  for (const auto& a : sidecar.arms)
    if (!addArm(config_path, a, sidecar.srs_tolerance, frames, *m, sink)) return fail();
  return m;
}

}  // namespace

std::unique_ptr<Model> loadModel(const std::string& config_path, LoadError* error) {
  try {
    return loadModelOrThrow(config_path, error);
  } catch (const std::exception& e) {  // out of memory, or a library's exception nobody foresaw
    if (error) *error = {loader::printablePath(config_path), "file", std::string("cannot load: ") + e.what()};
    return nullptr;
  }
}

}  // namespace hrik
