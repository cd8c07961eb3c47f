// Every error path of the loader (sidecar YAML, URDF, model assembly): each
// test writes a small URDF + sidecar into a fresh directory, perturbs one
// thing of an otherwise valid S-R-S arm, and checks that loading fails with
// the right file, the element at fault and a meaningful message. A few
// positive tests check that unusual but valid models still load.
#include <gtest/gtest.h>

#include <algorithm>
#include <unistd.h>

#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "hrik/model/kinematics.h"
#include "hrik/srs/analysis.h"
#include "hrik/loader/model_loader.h"

namespace hrik {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- URDF text

struct UrdfJoint {
  std::string name, type, parent, child;
  std::string xyz = "0 0 0", rpy = "0 0 0", axis = "0 0 1";
  // Emitted for revolute joints only; "" for none.
  std::string limit = R"(<limit lower="-2.9" upper="2.9" effort="10" velocity="2"/>)";
  std::string extra;  // further elements, e.g. <mimic .../>
};

// A URDF under construction: links and joints in order, each editable by name
// before the text is produced.
class Urdf {
 public:
  std::string robot = "test_robot";

  void link(const std::string& name) { links_.push_back(name); }
  // Adds `child` and the joint connecting it to `parent`.
  UrdfJoint& joint(const std::string& name, const std::string& type, const std::string& parent,
                   const std::string& child) {
    link(child);
    UrdfJoint& j = joints_.emplace_back();
    j.name = name, j.type = type, j.parent = parent, j.child = child;
    return j;
  }
  UrdfJoint& operator[](const std::string& name) {
    for (auto& j : joints_)
      if (j.name == name) return j;
    ADD_FAILURE() << "test URDF has no joint " << name;
    return joints_.front();
  }
  std::string text() const {
    std::ostringstream s;
    s << "<?xml version=\"1.0\"?>\n<robot name=\"" << robot << "\">\n";
    for (const auto& l : links_) s << "  <link name=\"" << l << "\"/>\n";
    for (const auto& j : joints_) {
      s << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n"
        << "    <parent link=\"" << j.parent << "\"/>\n    <child link=\"" << j.child << "\"/>\n"
        << "    <origin xyz=\"" << j.xyz << "\" rpy=\"" << j.rpy << "\"/>\n";
      if (j.type != "fixed") s << "    <axis xyz=\"" << j.axis << "\"/>\n";
      if (j.type != "fixed" && j.type != "continuous" && !j.limit.empty()) s << "    " << j.limit << "\n";
      s << j.extra << "  </joint>\n";
    }
    s << "</robot>\n";
    return s.str();
  }

 private:
  std::vector<std::string> links_;
  std::deque<UrdfJoint> joints_;  // deque: references stay valid while adding
};

// Appends a valid S-R-S arm with the lwr geometry (shoulder 0.31, upper arm
// 0.40, forearm 0.39, TCP 0.1 beyond the wrist) below `parent`: links
// <p>link_1..7 and <p>tcp, joints <p>joint_1..7 and the fixed <p>tcp_mount.
void addSrsArm(Urdf& u, const std::string& prefix = "", const std::string& parent = "base") {
  const char* axes[7] = {"0 0 1", "0 1 0", "0 0 1", "0 1 0", "0 0 1", "0 1 0", "0 0 1"};
  const char* z[7] = {"0", "0.31", "0", "0.4", "0.39", "0", "0"};
  std::string prev = parent;
  for (int k = 1; k <= 7; ++k) {
    const std::string child = prefix + "link_" + std::to_string(k);
    UrdfJoint& j = u.joint(prefix + "joint_" + std::to_string(k), "revolute", prev, child);
    j.xyz = std::string("0 0 ") + z[k - 1];
    j.axis = axes[k - 1];
    prev = child;
  }
  u.joint(prefix + "tcp_mount", "fixed", prev, prefix + "tcp").xyz = "0 0 0.1";
}

Urdf srsArmUrdf() {
  Urdf u;
  u.link("base");
  addSrsArm(u);
  return u;
}

// ------------------------------------------------------------- sidecar text

std::string jointList(const std::string& prefix = "", int n = 7) {
  std::string s = "[";
  for (int k = 1; k <= n; ++k) s += (k > 1 ? ", " : "") + prefix + "joint_" + std::to_string(k);
  return s + "]";
}

// One entry of the `arms:` list.
std::string armEntry(const std::string& name = "arm", const std::string& joints = jointList(),
                     const std::string& tcp = "tcp") {
  return "  - name: " + name + "\n    joints: " + joints + "\n    tcp: " + tcp + "\n";
}

// A sidecar naming robot.urdf with the given extra sections.
std::string config(const std::string& body = "arms:\n" + armEntry()) { return "urdf: robot.urdf\n" + body; }

// ------------------------------------------------------------------ fixture

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class LoaderErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& c : test)
      if (c == '/') c = '_';
    dir_ = fs::temp_directory_path() / ("hrik_loader_" + std::to_string(::getpid()) + "_" + test);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }

  // Writes robot.urdf and robot.yaml and loads the latter.
  std::unique_ptr<Model> load(const Urdf& urdf, const std::string& yaml) {
    write("robot.urdf", urdf.text());
    write("robot.yaml", yaml);
    error_ = LoadError();
    return loadModel(path("robot.yaml"), &error_);
  }

  // Loading must fail, blaming `file` (a name in the test directory), an
  // element containing `element` and a message containing `message`.
  void expectError(const Urdf& urdf, const std::string& yaml, const std::string& file, const std::string& element,
                   const std::string& message) {
    const auto m = load(urdf, yaml);
    EXPECT_FALSE(m) << "loaded although it should not";
    checkError(file, element, message);
  }
  void checkError(const std::string& file, const std::string& element, const std::string& message) const {
    EXPECT_EQ(fs::path(error_.file).lexically_normal(), (dir_ / file).lexically_normal()) << error_.what();
    EXPECT_TRUE(contains(error_.element, element)) << "element '" << element << "' not in: " << error_.what();
    EXPECT_TRUE(contains(error_.message, message)) << "message '" << message << "' not in: " << error_.what();
  }

  fs::path dir_;
  LoadError error_;
};

// ------------------------------------------------------ the valid baseline

// The baseline every error test perturbs must itself load; otherwise the
// error tests would pass for the wrong reason.
TEST_F(LoaderErrors, BaselineArmLoads) {
  const auto m = load(srsArmUrdf(), config());
  ASSERT_TRUE(m) << error_.what();
  EXPECT_EQ(m->num_joints, 7);
  EXPECT_EQ(m->num_arms, 1);
  EXPECT_EQ(m->name.view(), "test_robot");
}

// ------------------------------------------------------------ config file

TEST_F(LoaderErrors, MissingConfigFile) {
  EXPECT_FALSE(loadModel(path("absent.yaml"), &error_));
  checkError("absent.yaml", "file", "cannot open the model file");
}

TEST_F(LoaderErrors, InvalidYaml) {
  expectError(srsArmUrdf(), "urdf: robot.urdf\narms: [unclosed\n", "robot.yaml", "line", "not valid YAML");
}

TEST_F(LoaderErrors, TopLevelNotAMapping) {
  expectError(srsArmUrdf(), "- urdf\n- robot.urdf\n", "robot.yaml", "document", "expected a mapping");
}

TEST_F(LoaderErrors, EmptyConfig) { expectError(srsArmUrdf(), "", "robot.yaml", "file", "is empty"); }
TEST_F(LoaderErrors, CommentOnlyConfig) {
  expectError(srsArmUrdf(), "# nothing\n", "robot.yaml", "document", "expected a mapping");
}

TEST_F(LoaderErrors, UnknownTopLevelKey) {
  expectError(srsArmUrdf(), config() + "tolerance: 1\n", "robot.yaml", "config.tolerance (line 6)", "unknown key");
}

TEST_F(LoaderErrors, UnknownKeyInArm) {
  expectError(srsArmUrdf(), config("arms:\n" + armEntry() + "    tcp_link: tcp\n"), "robot.yaml", "arms[0].tcp_link",
              "unknown key");
}

TEST_F(LoaderErrors, UnknownKeyInPassiveJoint) {
  expectError(srsArmUrdf(), config("passive_joints:\n  - joint: joint_2\n    terms: {joint_1: 1}\n    gain: 2\n"),
              "robot.yaml", "passive_joints[0].gain", "unknown key");
}

TEST_F(LoaderErrors, UnknownKeyInVariableLimit) {
  expectError(srsArmUrdf(),
              config("variable_limits:\n  - joint: joint_2\n    depends_on: joint_1\n"
                     "    table: [[0, -1, 1], [1, -1, 1]]\n    mode: linear\n"),
              "robot.yaml", "variable_limits[0].mode", "unknown key");
}

TEST_F(LoaderErrors, MissingUrdfKey) {
  expectError(srsArmUrdf(), "name: robot\n", "robot.yaml", "config.urdf", "missing");
}

TEST_F(LoaderErrors, UrdfKeyNotAName) {
  expectError(srsArmUrdf(), "urdf: [a, b]\n", "robot.yaml", "config.urdf", "expected a non-empty name");
}

TEST_F(LoaderErrors, SectionNotAList) {
  expectError(srsArmUrdf(), config("arms: {name: arm}\n"), "robot.yaml", "config.arms", "expected a list");
}

TEST_F(LoaderErrors, ListEntryNotAMapping) {
  expectError(srsArmUrdf(), config("arms:\n  - arm\n"), "robot.yaml", "arms[0]", "expected a mapping");
}

// A non-scalar key is not foreseen by the checks; the catch-all must still
// name the config file rather than let the exception escape.
TEST_F(LoaderErrors, NonScalarKeyIsCaught) {
  expectError(srsArmUrdf(), config("arms:\n  - {[name]: arm}\n"), "robot.yaml", "line", "");
  EXPECT_FALSE(error_.message.empty());
}

TEST_F(LoaderErrors, SrsToleranceNotPositive) {
  for (const char* tol : {"0", "-1e-6"}) {
    SCOPED_TRACE(tol);
    expectError(srsArmUrdf(), config() + "srs_tolerance: " + tol + "\n", "robot.yaml", "srs_tolerance (line 6)",
                "must be positive");
  }
}

TEST_F(LoaderErrors, SrsToleranceNotANumber) {
  expectError(srsArmUrdf(), config() + "srs_tolerance: tight\n", "robot.yaml", "srs_tolerance", "'tight' is not a number");
}

TEST_F(LoaderErrors, SidecarNameTooLong) {
  expectError(srsArmUrdf(), "name: " + std::string(kMaxNameLength + 1, 'n') + "\n" + config(), "robot.yaml", "name",
              "name too long");
}

// ---------------------------------------------------------------- URDF file

TEST_F(LoaderErrors, MissingUrdfFile) {
  expectError(srsArmUrdf(), "urdf: absent.urdf\n", "absent.urdf", "file", "cannot open the URDF file");
}

// The URDF path is relative to the sidecar, not to the working directory.
TEST_F(LoaderErrors, UrdfResolvedRelativeToSidecar) {
  fs::create_directories(dir_ / "sub");
  write("sub/robot.yaml", "urdf: ../robot.urdf\narms:\n" + armEntry());
  write("robot.urdf", srsArmUrdf().text());
  EXPECT_TRUE(loadModel(path("sub/robot.yaml"), &error_)) << error_.what();
  write("sub/robot.yaml", "urdf: robot.urdf\n");  // there is no sub/robot.urdf
  EXPECT_FALSE(loadModel(path("sub/robot.yaml"), &error_));
  checkError("sub/robot.urdf", "file", "cannot open the URDF file");
}

TEST_F(LoaderErrors, UrdfNotXml) {
  write("robot.urdf", "<robot name=\"x\"><link name=\"a\"></robot");
  write("robot.yaml", config());
  EXPECT_FALSE(loadModel(path("robot.yaml"), &error_));
  checkError("robot.urdf", "robot", "not a valid URDF");
}

// A URDF that is not UTF-8 text is refused before its XML parser sees it
// (which, on a file ending in a broken sequence, reads past its end): the
// line and byte are named.
TEST_F(LoaderErrors, UrdfNotUtf8Text) {
  const std::string good = srsArmUrdf().text();
  const std::string lines_before = std::to_string(1 + std::count(good.begin(), good.end(), '\n'));
  for (const std::string& tail : {std::string("\xEE\xEE\n"), std::string("<!--\xC3-->"), std::string("a\0b", 3),
                                  std::string("\xED\xA0\x80")}) {  // truncated, broken, NUL, a surrogate
    write("robot.urdf", good + tail);
    write("robot.yaml", config());
    EXPECT_FALSE(loadModel(path("robot.yaml"), &error_));
    checkError("robot.urdf", "line " + lines_before + ", byte", "not UTF-8 text");
  }
  write("robot.urdf", good + "<!-- \xC3\xA4 -->\n");  // UTF-8 is fine
  EXPECT_TRUE(loadModel(path("robot.yaml"), &error_)) << error_.what();
}

// urdfdom's own complaint must reach the report (here: an unknown parent link).
TEST_F(LoaderErrors, UrdfParseErrorCarriesUrdfdomMessage) {
  Urdf u = srsArmUrdf();
  u["joint_3"].parent = "no_such_link";
  expectError(u, config(), "robot.urdf", "robot", "not a valid URDF: ");
  EXPECT_TRUE(contains(error_.message, "no_such_link")) << error_.what();
}

class LoaderJointType : public LoaderErrors, public ::testing::WithParamInterface<const char*> {};

TEST_P(LoaderJointType, Unsupported) {
  Urdf u = srsArmUrdf();
  u["joint_4"].type = GetParam();
  expectError(u, config(), "robot.urdf", "joint 'joint_4'",
              std::string("joint type '") + GetParam() + "' is not supported");
}
INSTANTIATE_TEST_SUITE_P(LoaderErrors, LoaderJointType, ::testing::Values("prismatic", "floating", "planar"));

// urdfdom itself rejects this (so the loader's own <limit> check is never
// reached); its message must still name the joint.
TEST_F(LoaderErrors, RevoluteWithoutLimit) {
  Urdf u = srsArmUrdf();
  u["joint_2"].limit = "";
  expectError(u, config(), "robot.urdf", "robot", "does not specify limits");
  EXPECT_TRUE(contains(error_.message, "joint_2")) << error_.what();
}

// A continuous joint needs no <limit>: it loads with infinite limits.
TEST_F(LoaderErrors, ContinuousJointHasNoLimits) {
  Urdf u = srsArmUrdf();
  u["joint_7"].type = "continuous";
  const auto m = load(u, config());
  ASSERT_TRUE(m) << error_.what();
  const Joint& j = m->joints[m->findJoint("joint_7")];
  EXPECT_TRUE(std::isinf(j.lower) && j.lower < 0);
  EXPECT_TRUE(std::isinf(j.upper) && j.upper > 0);
}

TEST_F(LoaderErrors, ZeroAxis) {
  Urdf u = srsArmUrdf();
  u["joint_5"].axis = "0 0 0";
  expectError(u, config(), "robot.urdf", "joint 'joint_5'", "axis has zero length");
}

// A velocity limit of 0 would keep the joint still, a negative one means
// nothing: neither may be read as "no limit" (the interpolator's default
// speed would then move the joint).
TEST_F(LoaderErrors, VelocityLimitNotPositive) {
  for (const char* v : {"0", "-1", "-0"}) {  // (urdfdom itself refuses nan and inf)
    SCOPED_TRACE(v);
    Urdf u = srsArmUrdf();
    u["joint_2"].limit = std::string(R"(<limit lower="-1" upper="1" effort="10" velocity=")") + v + R"("/>)";
    expectError(u, config(), "robot.urdf", "joint 'joint_2'", "velocity limit");
    expectError(u, config(), "robot.urdf", "joint 'joint_2'", "is not a positive finite number");
  }
}

TEST_F(LoaderErrors, LowerLimitAboveUpper) {
  Urdf u = srsArmUrdf();
  u["joint_6"].limit = R"(<limit lower="1" upper="-1" effort="10" velocity="2"/>)";
  expectError(u, config(), "robot.urdf", "joint 'joint_6'", "lower limit above upper limit");
}

TEST_F(LoaderErrors, TooManyLinks) {
  Urdf u = srsArmUrdf();  // 9 links; a fixed chain brings it past kMaxLinks
  std::string prev = "tcp";
  for (int i = 0; i < kMaxLinks - 8; ++i) {
    const std::string child = "extra_" + std::to_string(i);
    u.joint(child + "_mount", "fixed", prev, child);
    prev = child;
  }
  expectError(u, config(), "robot.urdf", "robot", std::to_string(kMaxLinks + 1) + " links exceed the capacity");
}

TEST_F(LoaderErrors, ExactlyMaxLinksLoad) {
  Urdf u = srsArmUrdf();
  std::string prev = "tcp";
  for (int i = 0; i < kMaxLinks - 9; ++i) {
    const std::string child = "extra_" + std::to_string(i);
    u.joint(child + "_mount", "fixed", prev, child);
    prev = child;
  }
  const auto m = load(u, config());
  ASSERT_TRUE(m) << error_.what();
  EXPECT_EQ(m->num_links, kMaxLinks);
}

TEST_F(LoaderErrors, TooManyJoints) {
  Urdf u = srsArmUrdf();  // 7 moving joints; add a revolute chain past kMaxJoints
  std::string prev = "tcp";
  for (int i = 0; i < kMaxJoints - 6; ++i) {
    const std::string child = "extra_" + std::to_string(i);
    u.joint("extra_joint_" + std::to_string(i), "continuous", prev, child);
    prev = child;
  }
  expectError(u, config(), "robot.urdf", "joint 'extra_joint_" + std::to_string(kMaxJoints - 7) + "'",
              "more moving joints than the capacity of " + std::to_string(kMaxJoints));
}

TEST_F(LoaderErrors, LinkNameTooLong) {
  Urdf u = srsArmUrdf();
  const std::string name(kMaxNameLength + 1, 'l');
  u.joint("long_mount", "fixed", "tcp", name);
  expectError(u, config(), "robot.urdf", "link '" + name + "'", "name too long");
}

TEST_F(LoaderErrors, JointNameTooLong) {
  Urdf u = srsArmUrdf();
  const std::string name(kMaxNameLength + 1, 'j');
  u.joint(name, "fixed", "tcp", "tool");
  expectError(u, config(), "robot.urdf", "joint '" + name + "'", "name too long");
}

TEST_F(LoaderErrors, RobotNameTooLong) {
  Urdf u = srsArmUrdf();
  u.robot = std::string(kMaxNameLength + 1, 'r');
  expectError(u, config(), "robot.urdf", "robot", "name too long");
}

// ---------------------------------------------------------- passive joints

std::string passive(const std::string& joint, const std::string& terms, const std::string& extra = "") {
  return "  - joint: " + joint + "\n    terms: " + terms + "\n" + extra;
}

// The arm plus a two-joint gripper on the TCP for passive-joint tests.
Urdf armWithGripper() {
  Urdf u = srsArmUrdf();
  u.joint("finger_1", "revolute", "tcp", "finger_link_1").axis = "1 0 0";
  u.joint("finger_2", "revolute", "tcp", "finger_link_2").axis = "1 0 0";
  return u;
}

TEST_F(LoaderErrors, PassiveJointUnknown) {
  expectError(armWithGripper(), config("passive_joints:\n" + passive("finger_9", "{finger_1: 1}")), "robot.yaml",
              "passive_joints[0] 'finger_9' (line 3)", "joint 'finger_9' is not a moving joint");
}

TEST_F(LoaderErrors, PassiveJointFixed) {
  expectError(armWithGripper(), config("passive_joints:\n" + passive("tcp_mount", "{finger_1: 1}")), "robot.yaml",
              "passive_joints[0] 'tcp_mount'", "is not a moving joint");
}

TEST_F(LoaderErrors, PassiveSourceUnknown) {
  expectError(armWithGripper(), config("passive_joints:\n" + passive("finger_2", "{finger_9: 1}")), "robot.yaml",
              "passive_joints[0] 'finger_2'", "source joint 'finger_9' is not a moving joint");
}

TEST_F(LoaderErrors, PassiveJointTwice) {
  expectError(armWithGripper(),
              config("passive_joints:\n" + passive("finger_2", "{finger_1: 1}") + passive("finger_2", "{joint_7: 1}")),
              "robot.yaml", "passive_joints[1] 'finger_2' (line 5)", "declared passive twice");
}

// yaml-cpp keeps duplicate mapping keys, so a source listed twice would be
// summed silently (and enough duplicates overflow PassiveCoupling::source).
// Disabled until the loader rejects it; see the helper report.
TEST_F(LoaderErrors, PassiveSourceListedTwice) {
  expectError(armWithGripper(), config("passive_joints:\n" + passive("finger_2", "{finger_1: 1, finger_1: 2}")),
              "robot.yaml", "passive_joints[0] 'finger_2'", "finger_1");
}

TEST_F(LoaderErrors, PassiveJointOnItself) {
  expectError(armWithGripper(), config("passive_joints:\n" + passive("finger_2", "{finger_1: 1, finger_2: 0.5}")),
              "robot.yaml", "passive_joints[0] 'finger_2'", "cannot depend on itself");
}

TEST_F(LoaderErrors, PassiveDependsOnPassive) {
  expectError(armWithGripper(),
              config("passive_joints:\n" + passive("finger_1", "{joint_7: 1}") + passive("finger_2", "{finger_1: 1}")),
              "robot.yaml", "'finger_2'", "depends on passive joint 'finger_1'");
}

TEST_F(LoaderErrors, PassiveWithoutTerms) {
  expectError(armWithGripper(), config("passive_joints:\n  - joint: finger_2\n    offset: 0.1\n"), "robot.yaml",
              "passive_joints[0] 'finger_2' (line 3).terms", "expected a mapping of source joint to coefficient");
}

TEST_F(LoaderErrors, PassiveCoefficientNotANumber) {
  expectError(armWithGripper(), config("passive_joints:\n" + passive("finger_2", "{finger_1: half}")), "robot.yaml",
              "terms.finger_1", "'half' is not a number");
}

TEST_F(LoaderErrors, PassiveOffsetNotFinite) {
  expectError(armWithGripper(), config("passive_joints:\n" + passive("finger_2", "{finger_1: 1}", "    offset: .nan\n")),
              "robot.yaml", "offset", "must be finite");
}

TEST_F(LoaderErrors, TooManyPassiveJoints) {
  Urdf u = srsArmUrdf();
  std::string list = "passive_joints:\n";
  for (int i = 0; i <= kMaxPassiveJoints; ++i) {
    const std::string f = "finger_" + std::to_string(i);
    u.joint(f, "continuous", "tcp", f + "_link");
    list += passive(f, "{joint_7: 1}");
  }
  expectError(u, config(list), "robot.yaml", "passive_joints[" + std::to_string(kMaxPassiveJoints) + "]",
              "more passive joints than the capacity of " + std::to_string(kMaxPassiveJoints));
}

// ------------------------------------------------------------------- mimic

// A URDF <mimic> makes the joint passive: q = multiplier * q_source + offset.
TEST_F(LoaderErrors, MimicJointBecomesPassive) {
  Urdf u = armWithGripper();
  u["finger_2"].extra = "    <mimic joint=\"finger_1\" multiplier=\"-2\" offset=\"0.25\"/>\n";
  const auto m = load(u, config());
  ASSERT_TRUE(m) << error_.what();
  const int f1 = m->findJoint("finger_1"), f2 = m->findJoint("finger_2");
  ASSERT_GE(f1, 0);
  ASSERT_GE(f2, 0);
  EXPECT_EQ(m->num_passive, 1);
  EXPECT_EQ(m->numActiveJoints(), 8);
  EXPECT_TRUE(m->joints[f2].passive);
  EXPECT_FALSE(m->joints[f1].passive);
  JointVector<double> q{};
  q[f1] = 0.3;
  q[f2] = 99.0;
  applyPassiveCouplings(*m, q.data());
  EXPECT_DOUBLE_EQ(q[f2], -2.0 * 0.3 + 0.25);
  EXPECT_DOUBLE_EQ(q[f1], 0.3);
}

TEST_F(LoaderErrors, MimicOfUnknownJoint) {
  Urdf u = armWithGripper();
  u["finger_2"].extra = "    <mimic joint=\"finger_9\"/>\n";
  expectError(u, config(), "robot.urdf", "joint 'finger_2' <mimic>", "source joint 'finger_9' is not a moving joint");
}

// The sidecar may not declare a mimic joint passive a second time.
TEST_F(LoaderErrors, MimicJointDeclaredPassiveAgain) {
  Urdf u = armWithGripper();
  u["finger_2"].extra = "    <mimic joint=\"finger_1\"/>\n";
  expectError(u, config("passive_joints:\n" + passive("finger_2", "{joint_7: 1}")), "robot.yaml",
              "passive_joints[0] 'finger_2'", "declared passive twice");
}

// A mimic of a mimic: both couplings come from the URDF, so the URDF is at
// fault, not the sidecar (which does not mention either joint). Disabled:
// the loader currently blames the sidecar; see the helper report.
TEST_F(LoaderErrors, MimicOfMimicBlamesUrdf) {
  Urdf u = armWithGripper();
  u["finger_1"].extra = "    <mimic joint=\"joint_7\"/>\n";
  u["finger_2"].extra = "    <mimic joint=\"finger_1\"/>\n";
  expectError(u, config(), "robot.urdf", "finger_2", "depends on passive joint 'finger_1'");
}

// ---------------------------------------------------------- variable limits

std::string limitTable(const std::string& rows, const std::string& joint = "joint_2",
                       const std::string& depends_on = "joint_1") {
  return "variable_limits:\n  - joint: " + joint + "\n    depends_on: " + depends_on + "\n    table:\n" + rows;
}
const std::string kGoodRows = "      - [-1, -1, 1]\n      - [1, -0.5, 0.5]\n";

TEST_F(LoaderErrors, VariableLimitLoads) {
  const auto m = load(srsArmUrdf(), config(limitTable(kGoodRows)));
  ASSERT_TRUE(m) << error_.what();
  ASSERT_EQ(m->num_variable_limits, 1);
  EXPECT_EQ(m->variable_limits[0].num_points, 2);
  EXPECT_EQ(m->variable_limits[0].joint, m->findJoint("joint_2"));
  EXPECT_EQ(m->variable_limits[0].depends_on, m->findJoint("joint_1"));
}

TEST_F(LoaderErrors, LimitTableTooFewRows) {
  expectError(srsArmUrdf(), config(limitTable("      - [0, -1, 1]\n")), "robot.yaml", "variable_limits[0].table",
              "needs at least two rows");
}

TEST_F(LoaderErrors, LimitTableXNotIncreasing) {
  for (const char* x : {"-1", "-2"}) {  // equal and decreasing
    SCOPED_TRACE(x);
    expectError(srsArmUrdf(), config(limitTable(kGoodRows + "      - [" + x + ", -1, 1]\n")), "robot.yaml",
                "variable_limits[0].table[2] (line 8)", "x values must increase");
  }
}

TEST_F(LoaderErrors, LimitTableLowerAboveUpper) {
  expectError(srsArmUrdf(), config(limitTable("      - [-1, 0.5, 0.4]\n      - [1, -1, 1]\n")), "robot.yaml",
              "variable_limits[0].table[0]", "lower limit above upper limit");
}

TEST_F(LoaderErrors, LimitTableNotANumber) {
  expectError(srsArmUrdf(), config(limitTable("      - [-1, -1, 1]\n      - [1, low, 1]\n")), "robot.yaml",
              "variable_limits[0].table[1]", "'low' is not a number");
}

TEST_F(LoaderErrors, LimitTableRowWrongSize) {
  expectError(srsArmUrdf(), config(limitTable("      - [-1, -1]\n      - [1, -1, 1]\n")), "robot.yaml",
              "variable_limits[0].table[0]", "expected [x, lower, upper]");
}

TEST_F(LoaderErrors, LimitTableMissing) {
  expectError(srsArmUrdf(), config("variable_limits:\n  - joint: joint_2\n    depends_on: joint_1\n"), "robot.yaml",
              "variable_limits[0].table", "expected a list of [x, lower, upper] rows");
}

TEST_F(LoaderErrors, LimitTableTooManyRows) {
  std::string rows;
  for (int i = 0; i <= kMaxLimitTablePoints; ++i) rows += "      - [" + std::to_string(i) + ", -1, 1]\n";
  expectError(srsArmUrdf(), config(limitTable(rows)), "robot.yaml", "variable_limits[0].table",
              "more rows than the capacity of " + std::to_string(kMaxLimitTablePoints));
}

TEST_F(LoaderErrors, LimitTableUnknownJoint) {
  expectError(srsArmUrdf(), config(limitTable(kGoodRows, "joint_9")), "robot.yaml", "variable_limits[0] (line 3)",
              "joint 'joint_9' is not a moving joint");
}

TEST_F(LoaderErrors, LimitTableUnknownDependsOn) {
  expectError(srsArmUrdf(), config(limitTable(kGoodRows, "joint_2", "tcp_mount")), "robot.yaml", "variable_limits[0]",
              "joint 'tcp_mount' is not a moving joint");
}

TEST_F(LoaderErrors, LimitTableMissingDependsOn) {
  expectError(srsArmUrdf(), config("variable_limits:\n  - joint: joint_2\n    table: [[0, -1, 1], [1, -1, 1]]\n"),
              "robot.yaml", "variable_limits[0].depends_on", "missing");
}

TEST_F(LoaderErrors, LimitTableOnItself) {
  expectError(srsArmUrdf(), config(limitTable(kGoodRows, "joint_2", "joint_2")), "robot.yaml", "variable_limits[0]",
              "cannot depend on itself");
}

TEST_F(LoaderErrors, TooManyLimitTables) {
  std::string yaml = "variable_limits:\n";
  for (int i = 0; i <= kMaxVariableLimits; ++i)
    yaml += "  - {joint: joint_" + std::to_string(i + 2) + ", depends_on: joint_1, table: [[0, -1, 1], [1, -1, 1]]}\n";
  expectError(srsArmUrdf(), config(yaml), "robot.yaml", "variable_limits[" + std::to_string(kMaxVariableLimits) + "]",
              "more variable limits than the capacity of " + std::to_string(kMaxVariableLimits));
}

// -------------------------------------------------------------------- arms

TEST_F(LoaderErrors, ArmNotSevenJoints) {
  for (int n : {6, 8}) {
    SCOPED_TRACE(n);
    expectError(srsArmUrdf(), config("arms:\n" + armEntry("arm", jointList("", n))), "robot.yaml",
                "arms[0].joints (line 4)", "exactly 7 joint names");
  }
}

TEST_F(LoaderErrors, ArmJointsMissing) {
  expectError(srsArmUrdf(), config("arms:\n  - name: arm\n    tcp: tcp\n"), "robot.yaml", "arms[0].joints",
              "exactly 7 joint names");
}

TEST_F(LoaderErrors, ArmNameMissing) {
  expectError(srsArmUrdf(), config("arms:\n  - joints: " + jointList() + "\n    tcp: tcp\n"), "robot.yaml",
              "arms[0].name", "missing");
}

TEST_F(LoaderErrors, ArmTcpMissing) {
  expectError(srsArmUrdf(), config("arms:\n  - name: arm\n    joints: " + jointList() + "\n"), "robot.yaml",
              "arms[0].tcp", "missing");
}

TEST_F(LoaderErrors, ArmJointUnknown) {
  const std::string joints = "[joint_1, joint_2, joint_3, elbow, joint_5, joint_6, joint_7]";
  expectError(srsArmUrdf(), config("arms:\n" + armEntry("arm", joints)), "robot.yaml", "arms[0].joints[3] (line 4)",
              "joint 'elbow' does not exist in the URDF");
}

TEST_F(LoaderErrors, ArmJointFixed) {
  const std::string joints = "[joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, tcp_mount]";
  expectError(srsArmUrdf(), config("arms:\n" + armEntry("arm", joints)), "robot.yaml", "arms[0].joints[6]",
              "joint 'tcp_mount' is fixed; arm joints must be revolute");
}

TEST_F(LoaderErrors, ArmJointPassive) {
  expectError(srsArmUrdf(), config("passive_joints:\n" + passive("joint_7", "{joint_1: 1}") + "arms:\n" + armEntry()),
              "robot.yaml", "arms[0].joints[6]", "joint 'joint_7' is passive; arm joints must be active");
}

TEST_F(LoaderErrors, ArmJointInTwoArms) {
  Urdf u;
  u.link("base");
  addSrsArm(u, "l_");
  addSrsArm(u, "r_");
  const std::string second = "[r_joint_1, r_joint_2, r_joint_3, l_joint_4, r_joint_5, r_joint_6, r_joint_7]";
  expectError(u, config("arms:\n" + armEntry("left", jointList("l_"), "l_tcp") + armEntry("right", second, "r_tcp")),
              "robot.yaml", "arms[1].joints[3]", "joint 'l_joint_4' already belongs to another arm");
}

TEST_F(LoaderErrors, ArmJointsOutOfOrder) {
  const std::string joints = "[joint_2, joint_1, joint_3, joint_4, joint_5, joint_6, joint_7]";
  expectError(srsArmUrdf(), config("arms:\n" + armEntry("arm", joints)), "robot.yaml", "arms[0].joints[1]",
              "joint 'joint_1' does not follow joint 'joint_2' directly");
}

// A moving joint between two arm joints breaks the chain; a fixed one does not.
TEST_F(LoaderErrors, ArmJointsNotConsecutive) {
  Urdf u = srsArmUrdf();
  u["joint_5"].parent = "forearm";
  u.joint("forearm_roll", "revolute", "link_4", "forearm");
  expectError(u, config(), "robot.yaml", "arms[0].joints[4]", "joint 'joint_5' does not follow joint 'joint_4'");
}

TEST_F(LoaderErrors, FixedJointBetweenArmJointsLoads) {
  Urdf u = srsArmUrdf();
  u["joint_5"].parent = "forearm";
  u["joint_5"].xyz = "0 0 0.19";
  u.joint("forearm_mount", "fixed", "link_4", "forearm").xyz = "0 0 0.2";
  const auto m = load(u, config());
  ASSERT_TRUE(m) << error_.what();
  EXPECT_NEAR(m->arms[0].geometry.wrist.z(), 1.1, 1e-12);
}

TEST_F(LoaderErrors, ArmTcpUnknown) {
  expectError(srsArmUrdf(), config("arms:\n" + armEntry("arm", jointList(), "tool")), "robot.yaml", "arms[0]",
              "link 'tool' does not exist in the URDF");
  EXPECT_TRUE(contains(error_.element, "tcp")) << error_.what();
}

TEST_F(LoaderErrors, ArmTcpNotRigidlyAttached) {
  Urdf u = armWithGripper();
  for (const char* tcp : {"link_6", "base", "finger_link_1"}) {  // before joint 7, off the chain, behind a joint
    SCOPED_TRACE(tcp);
    expectError(u, config("arms:\n" + armEntry("arm", jointList(), tcp)), "robot.yaml", "arms[0]",
                std::string("link '") + tcp + "' is not rigidly attached after the 7th joint");
    EXPECT_TRUE(contains(error_.element, "tcp")) << error_.what();
  }
}

TEST_F(LoaderErrors, ShoulderAxesDoNotMeet) {
  Urdf u = srsArmUrdf();
  u["joint_3"].xyz = "0.01 0 0";  // axis 3 misses the shoulder by 1 cm
  expectError(u, config(), "robot.yaml", "arms[0] 'arm' (line 3)",
              "not S-R-S: the axes of joint_1, joint_2, joint_3 (shoulder) do not meet in one point (miss");
}

TEST_F(LoaderErrors, ShoulderAxesAllParallel) {
  Urdf u = srsArmUrdf();
  u["joint_2"].axis = "0 0 1";
  expectError(u, config(), "robot.yaml", "arms[0] 'arm'", "(shoulder) do not meet in one point (they are parallel)");
}

// Axes 1 and 2 on the same line do "meet" the third, but give no shoulder.
TEST_F(LoaderErrors, ShoulderConsecutiveAxesParallel) {
  Urdf u = srsArmUrdf();
  u["joint_2"].axis = "0 0 1";
  u["joint_3"].axis = "0 1 0";
  expectError(u, config(), "robot.yaml", "arms[0] 'arm'",
              "not S-R-S: consecutive axes of joint_1 and joint_2 are parallel");
}

TEST_F(LoaderErrors, WristAxesDoNotMeet) {
  Urdf u = srsArmUrdf();
  u["joint_6"].xyz = "0 0.02 0";
  expectError(u, config(), "robot.yaml", "arms[0] 'arm'",
              "the axes of joint_5, joint_6, joint_7 (wrist) do not meet in one point");
}

TEST_F(LoaderErrors, ElbowAxisAlongUpperArm) {
  Urdf u = srsArmUrdf();
  u["joint_4"].axis = "0 0 1";  // along the upper arm: through S (and W)
  expectError(u, config(), "robot.yaml", "arms[0] 'arm'",
              "not S-R-S: the axis of joint_4 passes through the shoulder or wrist centre");
}

TEST_F(LoaderErrors, ElbowAxisThroughShoulderOnly) {
  Urdf u = srsArmUrdf();
  u["joint_4"].xyz = "0.1 0 0.4";
  u["joint_4"].axis = "-0.1 0 -0.4";  // elbow joint -> shoulder centre
  expectError(u, config(), "robot.yaml", "arms[0] 'arm'", "passes through the shoulder or wrist centre");
}

TEST_F(LoaderErrors, ElbowAxisThroughWristOnly) {
  Urdf u = srsArmUrdf();
  u["joint_4"].xyz = "0.1 0 0.4";
  u["joint_5"].xyz = "-0.1 0 0.39";  // wrist back on the base z axis
  u["joint_4"].axis = "-0.1 0 0.39";  // elbow joint -> wrist centre
  expectError(u, config(), "robot.yaml", "arms[0] 'arm'", "passes through the shoulder or wrist centre");
}

// An elbow offset above the tolerance but so small that joint 4 hardly moves
// the wrist relative to the shoulder.
TEST_F(LoaderErrors, ElbowDoesNotChangeReach) {
  Urdf u = srsArmUrdf();
  u["joint_4"].xyz = "1e-9 0 0.4";
  u["joint_4"].axis = "0 0 1";
  u["joint_5"].xyz = "0.3 0 0.39";
  expectError(u, config() + "srs_tolerance: 1e-10\n", "robot.yaml", "arms[0] 'arm'",
              "not S-R-S: the elbow joint does not change the shoulder-wrist distance");
}

TEST_F(LoaderErrors, DuplicateArmName) {
  Urdf u;
  u.link("base");
  addSrsArm(u, "l_");
  addSrsArm(u, "r_");
  expectError(u, config("arms:\n" + armEntry("arm", jointList("l_"), "l_tcp") + armEntry("arm", jointList("r_"), "r_tcp")),
              "robot.yaml", "arms[1] 'arm' (line 6)", "arm name used twice");
}

// --------------------------------------------------- valid unusual models

// The check is "axes meet in a point", not "axes are orthogonal": a skewed
// shoulder and wrist with rotated joint frames must load, and its geometry
// must reproduce the tree kinematics.
TEST_F(LoaderErrors, SkewedSrsArmLoads) {
  Urdf u = srsArmUrdf();
  u["joint_1"].xyz = "0.1 -0.2 0.05";
  u["joint_1"].rpy = "0.3 -0.2 0.1";
  u["joint_2"].axis = "0.3 1 0.2";           // 70-80 degrees from axis 1
  u["joint_3"].rpy = "0.2 0.1 -0.4";         // rotated frame, same point
  u["joint_3"].axis = "0.1 -0.2 1";
  u["joint_4"].axis = "1 0.6 0";             // elbow not orthogonal to the arm
  u["joint_5"].rpy = "0 0.25 0";
  u["joint_6"].axis = "0 1 -0.4";
  u["joint_7"].axis = "0.2 0.3 1";
  const auto m = load(u, config());
  ASSERT_TRUE(m) << error_.what();
  const Arm& arm = m->arms[0];
  EXPECT_GT(std::abs(arm.geometry.axis[0].dot(arm.geometry.axis[1])), 0.1);  // really skewed
  LinkFrames<double> f;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-2.5, 2.5);
  for (int n = 0; n < 100; ++n) {
    JointVector<double> q{};
    for (int j = 0; j < m->num_joints; ++j) q[j] = angle(rng);
    forwardKinematics(*m, q.data(), f.data());
    const Pose<double> poe = f[arm.base_link] * armForwardKinematics(arm.geometry, q.data());
    ASSERT_LT((poe.p - f[arm.tcp_link].p).norm(), 1e-12);
    ASSERT_LT(rotationDistance(poe.R, f[arm.tcp_link].R), 1e-12);
    // Shoulder centre stays on axes 1..3 in every configuration.
    const Eigen::Vector3d s = f[arm.base_link] * arm.geometry.shoulder;
    for (int k = 0; k < 3; ++k) {
      const Pose<double>& fk = f[arm.joint_link[k]];
      const Eigen::Vector3d w = fk.R * m->links[arm.joint_link[k]].axis, r = s - fk.p;
      ASSERT_LT((r - w * w.dot(r)).norm(), 1e-12);
    }
  }
}

// srs_tolerance is what decides: a 0.1 mm miss fails by default, loads at 1 mm.
TEST_F(LoaderErrors, SrsToleranceIsApplied) {
  Urdf u = srsArmUrdf();
  u["joint_3"].xyz = "1e-4 0 0";
  expectError(u, config(), "robot.yaml", "arms[0] 'arm'", "(shoulder) do not meet");
  EXPECT_TRUE(load(u, config() + "srs_tolerance: 1e-3\n")) << error_.what();
}

TEST_F(LoaderErrors, TwoArmsAndSidecarNameLoad) {
  Urdf u;
  u.link("base");
  addSrsArm(u, "l_");
  addSrsArm(u, "r_");
  u["r_joint_1"].rpy = "1.5 0 0";
  const auto m = load(u, "name: twins\n" + config("arms:\n" + armEntry("left", jointList("l_"), "l_tcp") +
                                                  armEntry("right", jointList("r_"), "r_tcp")));
  ASSERT_TRUE(m) << error_.what();
  EXPECT_EQ(m->name.view(), "twins");
  ASSERT_EQ(m->num_arms, 2);
  EXPECT_EQ(m->findArm("right"), 1);
  EXPECT_EQ(m->arms[1].tcp_link, m->findLink("r_tcp"));
  EXPECT_EQ(m->arms[1].joint[0], m->findJoint("r_joint_1"));
}

}  // namespace
}  // namespace hrik

namespace hrik {
namespace {

// A joint origin pitched within 0.26 deg of 90 deg is read exactly (urdfdom's
// getRPY snaps such pitches to 90 deg; the loader uses the quaternion).
TEST_F(LoaderErrors, PitchNearNinetyDegreesIsReadExactly) {
  Urdf u = srsArmUrdf();
  u["joint_1"].rpy = "0.3 1.567 0.2";
  const auto m = load(u, config());
  ASSERT_TRUE(m) << error_.what();
  const Link& l = m->links[m->joints[m->findJoint("joint_1")].link];
  const Pose<double> expected = poseFromXyzRpy(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, 1.567, 0.2));
  EXPECT_LT(rotationDistance(l.origin.R, expected.R), 1e-12);
}

TEST_F(LoaderErrors, ArmNameTooLong) {
  const auto m = load(srsArmUrdf(), config("arms:\n" + armEntry(std::string(80, 'a'))));
  ASSERT_FALSE(m);
  EXPECT_NE(error_.message.find("arm name longer"), std::string::npos) << error_.what();
}

}  // namespace
}  // namespace hrik
