#include "urdf_reader.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include "hrik/loader/text_file.h"

namespace hrik::loader {

namespace {

// Collects urdfdom's own error messages so that they reach our error report
// instead of being printed to the console out of context.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::string quoted(const std::string& kind, const std::string& name) { return kind + " '" + name + "'"; }

const char* typeName(int type) {
  switch (type) {
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    default: return "unknown";
  }
}

}  // namespace

bool readUrdfTree(const std::string& path, Model& m, std::vector<MimicSpec>& mimics, ErrorSink& sink) {
  std::string text;
  LoadError error;
  if (!readTextFile(path, "URDF file", &text, &error)) return sink.fail(error);
  // The XML parser urdfdom uses (TinyXML) steps over a UTF-8 sequence by its
  // lead byte's length, past the end of the text when the file ends in a
  // broken one: such a file is refused before it is parsed.
  if (const std::size_t bad = firstNonText(text); bad != std::string::npos) {
    const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + bad, '\n'));
    char where[96];
    std::snprintf(where, sizeof where, "line %zu, byte %zu", line, bad + 1);
    return sink.fail(path, where, "not UTF-8 text (a NUL, or a broken UTF-8 sequence)");
  }

  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(text);
  } catch (const std::exception& e) {  // urdfdom reports most errors by returning null, not all
    if (!handler.messages.empty()) handler.messages += "; ";
    handler.messages += e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!urdf) {
    return sink.fail(path, "robot",
                     "not a valid URDF" + (handler.messages.empty() ? std::string() : ": " + handler.messages));
  }
  if (!m.name.assign(urdf->getName())) return sink.fail(path, "robot", "name too long");

  // Depth-first pre-order from the root: every parent precedes its children
  // and each branch (an arm) gets consecutive joint indices. Siblings come in
  // urdfdom's order (by link name), so the joint order is deterministic.
  std::vector<urdf::LinkConstSharedPtr> order, stack{urdf->getRoot()};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr l = stack.back();
    stack.pop_back();
    order.push_back(l);
    for (auto c = l->child_links.rbegin(); c != l->child_links.rend(); ++c) stack.push_back(*c);
  }
  if (static_cast<int>(order.size()) > kMaxLinks) {
    return sink.fail(path, "robot", std::to_string(order.size()) + " links exceed the capacity of " +
                                        std::to_string(kMaxLinks));
  }

  m.num_links = 0;
  m.num_joints = 0;
  for (const auto& ul : order) {
    Link& l = m.links[m.num_links];
    l = Link();
    if (!l.name.assign(ul->name)) return sink.fail(path, quoted("link", ul->name), "name too long");
    if (m.num_links > 0) {
      const urdf::JointSharedPtr& uj = ul->parent_joint;
      const std::string element = quoted("joint", uj->name);
      l.parent = m.findLink(ul->getParent()->name);
      const urdf::Pose& o = uj->parent_to_joint_origin_transform;
      // From urdfdom's quaternion, not getRPY(): that snaps the pitch to
      // exactly +-90 deg within 0.26 deg of it (a 4 mrad error).
      l.origin.R = Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z).normalized().toRotationMatrix();
      l.origin.p = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
      if (!l.joint_name.assign(uj->name)) return sink.fail(path, element, "name too long");
      if (uj->type == urdf::Joint::REVOLUTE || uj->type == urdf::Joint::CONTINUOUS) {
        const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
        if (!(axis.norm() > 1e-9)) return sink.fail(path, element, "axis has zero length");
        if (m.num_joints >= kMaxJoints) {
          return sink.fail(path, element, "more moving joints than the capacity of " + std::to_string(kMaxJoints));
        }
        l.kind = JointKind::kRevolute;
        l.axis = axis.normalized();
        completeLink(l);
        l.joint = m.num_joints;
        Joint& j = m.joints[m.num_joints++];
        j = Joint();
        j.name.assign(uj->name);
        j.link = m.num_links;
        if (uj->type == urdf::Joint::REVOLUTE) {
          if (!uj->limits) return sink.fail(path, element, "revolute joint without <limit>");
          j.lower = uj->limits->lower;
          j.upper = uj->limits->upper;
          if (!(j.lower <= j.upper)) return sink.fail(path, element, "lower limit above upper limit");
        }
        if (uj->limits) {
          // A limit of 0 or less would keep the joint still (or mean nothing):
          // the interpolator's default speed in its place would move it.
          const double v = uj->limits->velocity;
          if (!(std::isfinite(v) && v > 0.0)) {
            char text[64];
            std::snprintf(text, sizeof text, "velocity limit %g is not a positive finite number (rad/s)", v);
            return sink.fail(path, element, text);
          }
          j.velocity = v;
        }
        if (uj->mimic) mimics.push_back({uj->name, uj->mimic->joint_name, uj->mimic->multiplier, uj->mimic->offset});
      } else if (uj->type == urdf::Joint::FIXED) {
        l.kind = JointKind::kFixed;
      } else {
        return sink.fail(path, element,
                         std::string("joint type '") + typeName(uj->type) +
                             "' is not supported (revolute, continuous and fixed only)");
      }
    }
    ++m.num_links;
  }
  return true;
}

}  // namespace hrik::loader
