// LoadRobotModel: the iAnt's figures, frames and paths, and every kind of broken
// URDF reported with its file, line and element.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/world_spec.h"
#include "physics/robot_model.h"
#include "tests/test_worlds.h"

namespace formica::physics {
namespace {

namespace fs = std::filesystem;

const fs::path kOut = fs::path(FORMICA_BINARY_DIR) / "test-output" / "urdf";
const std::string kIant = std::string(FORMICA_SOURCE_DIR) + "/models/iant/iant.urdf";

/// Writes `text` to `path`, creating its folder.
fs::path WriteFile(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// Every problem LoadRobotModel reports for `path` (none when it loads).
std::vector<ConfigError> Problems(const fs::path& path, const UrdfOptions& options = {}) {
  try {
    LoadRobotModel(path.string(), options);
  } catch (const ConfigErrors& es) {
    return es.errors();
  } catch (const ConfigError& e) {
    return {e};
  }
  return {};
}

std::string Describe(const std::vector<ConfigError>& errors) {
  std::string s;
  for (const ConfigError& e : errors) s += std::string("\n  ") + e.what();
  return s.empty() ? " (none)" : s;
}

/// The number of the first line of `text` holding `marker` (0 if none).
int MarkedLine(const std::string& text, const std::string& marker = "<!--HERE-->") {
  const auto at = text.find(marker);
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

/// Expects a problem at `file`:`line` (just `file` for line 0) on `field` whose message holds `words`.
void ExpectProblem(const std::vector<ConfigError>& errors, const fs::path& file, int line,
                   const std::string& field, const std::string& words) {
  const std::string location = file.string() + (line > 0 ? ":" + std::to_string(line) : "");
  bool found = false;
  for (const ConfigError& e : errors) {
    found = found || (e.location() == location && e.field() == field && e.message().find(words) != std::string::npos &&
                      std::string(e.what()).find(location + ": " + field) == 0);
  }
  EXPECT_TRUE(found) << "no '" << location << ": " << field << ": ..." << words << "...' among:" << Describe(errors);
}

// ---- building blocks of the test files ----

const std::string kInertial =
    R"(<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";

std::string Robot(const std::string& body) { return "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n" + body + "</robot>\n"; }

/// A link with mass, on one line; `inside` goes after its <inertial>.
std::string LinkXml(const std::string& name, const std::string& inside = "") {
  return "  <link name=\"" + name + "\">" + kInertial + inside + "</link>\n";
}

/// A link with mass and one <visual> (or <collision>, by `tag`) whose lines are `lines`.
std::string ShapeLink(const std::string& lines, const std::string& tag = "visual") {
  return "  <link name=\"base\">" + kInertial + "\n    <" + tag + ">\n      " + lines + "\n    </" + tag + ">\n  </link>\n";
}

/// A link whose <inertial> holds `mass` and `inertia`, each on its own line.
std::string InertialLink(const std::string& mass, const std::string& inertia) {
  return "  <link name=\"base\">\n    <inertial>\n      " + mass + "\n      " + inertia + "\n    </inertial>\n  </link>\n";
}

const std::string kMass = R"(<mass value="1"/>)";
const std::string kInertia = R"(<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>)";

/// A joint on one line; `inside` goes after its <child>.
std::string JointXml(const std::string& name, const std::string& type, const std::string& parent,
                     const std::string& child, const std::string& inside = "") {
  return "  <joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" +
         child + "\"/>" + inside + "</joint>\n";
}

/// A base and a wheel on a continuous joint whose body is `inside`, on its own line.
std::string Wheel(const std::string& inside, const std::string& type = "continuous") {
  return LinkXml("base") + LinkXml("wheel") + "  <joint name=\"j\" type=\"" + type +
         "\">\n    <parent link=\"base\"/><child link=\"wheel\"/>\n    " + inside + "\n  </joint>\n";
}

/// A chain of `links` links on fixed joints, listed leaf first (the worst order for a tree walk).
std::string Chain(int links) {
  const auto name = [](char kind, int i) {
    std::string n(1, kind);
    n += std::to_string(i);
    return n;
  };
  std::string body;
  for (int i = links - 1; i >= 0; --i) body += LinkXml(name('l', i));
  for (int i = links - 1; i >= 1; --i) {
    body += JointXml(name('j', i), "fixed", name('l', i - 1), name('l', i), "<origin xyz=\"0.001 0 0\"/>");
  }
  return Robot(body);
}

std::string DeepNesting(int levels) {
  std::string s;
  s.reserve(3 * static_cast<std::size_t>(levels));
  for (int i = 0; i < levels; ++i) s += "<a>";
  return s;
}

std::string TruncatedIant() {
  std::ifstream in(kIant);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  return s.substr(0, s.find("<origin", s.find("<link name=\"left_wheel\"")) + 20);  // cut inside an attribute
}

// ---- the model as loaded ----

// Tests the iAnt's figures: wheel joints, wheel and caster sizes, masses, the camera pose.
TEST(UrdfTest, IantLoadsWithItsFigures) {
  const RobotModel m = LoadRobotModel(kIant);
  EXPECT_EQ(m.file, kIant);
  EXPECT_EQ(m.name, "iant");
  EXPECT_EQ(m.root_link, "base_link");
  EXPECT_EQ(m.links.size(), 7u);
  EXPECT_EQ(m.joints.size(), 6u);
  int continuous = 0;
  for (const Joint& j : m.joints) {
    if (j.type != Joint::Type::kContinuous) continue;
    ++continuous;
    EXPECT_TRUE(j.axis.isApprox(Eigen::Vector3d(0, 1, 0))) << j.name << ": " << j.axis.transpose();
    EXPECT_TRUE(j.has_limit);
    EXPECT_DOUBLE_EQ(j.effort, 0.6);
    EXPECT_DOUBLE_EQ(j.velocity, 15.0);
  }
  EXPECT_EQ(continuous, 2);
  const Link* wheel = m.FindLink("left_wheel");
  ASSERT_NE(wheel, nullptr);
  ASSERT_EQ(wheel->collisions.size(), 1u);
  EXPECT_EQ(wheel->collisions[0].kind, Shape::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(wheel->collisions[0].radius, 0.04);
  EXPECT_DOUBLE_EQ(wheel->collisions[0].length, 0.025);
  // The cylinder's z axis is turned onto the wheel axis y... (rpy = pi/2 about x: z -> -y).
  EXPECT_TRUE((wheel->collisions[0].X_LS.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d(0, -1, 0)));
  const Link* base = m.FindLink("base_link");
  ASSERT_NE(base, nullptr);
  EXPECT_TRUE(base->has_inertial);
  EXPECT_DOUBLE_EQ(base->inertial.mass, 1.6);
  EXPECT_TRUE(base->inertial.p_LCom.isApprox(Eigen::Vector3d(-0.02, 0, 0.03)));
  EXPECT_NEAR(base->inertial.I_Com(2, 2), 0.012, 1e-12);
  ASSERT_EQ(base->visuals.size(), 1u);
  EXPECT_EQ(base->visuals[0].material, "chassis_blue");
  EXPECT_TRUE(base->visuals[0].rgba.isApprox(Eigen::Vector4d(0.15, 0.35, 0.75, 1)));
  // Drawn from a mesh (resolved next to the URDF); collides as the box.
  EXPECT_EQ(base->visuals[0].shape.kind, Shape::Kind::kMesh);
  EXPECT_EQ(base->visuals[0].shape.mesh_file, std::string(FORMICA_SOURCE_DIR) + "/models/iant/meshes/chassis.obj");
  ASSERT_EQ(base->collisions.size(), 1u);
  EXPECT_TRUE(base->collisions[0].box_size.isApprox(Eigen::Vector3d(0.24, 0.18, 0.06)));
  const Link* caster = m.FindLink("caster");
  ASSERT_NE(caster, nullptr);
  ASSERT_EQ(caster->collisions.size(), 1u);
  EXPECT_EQ(caster->collisions[0].kind, Shape::Kind::kSphere);
  EXPECT_DOUBLE_EQ(caster->collisions[0].radius, 0.02);
  EXPECT_FALSE(m.FindLink("carry_point")->has_inertial);
  const Eigen::Isometry3d X_BC = m.X_RootLink("camera_link");
  EXPECT_NEAR(X_BC.translation().x(), 0.24, 1e-12);
  EXPECT_NEAR(X_BC.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(X_BC.translation().z(), 0.16, 1e-12);
  EXPECT_TRUE((X_BC.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
}

// Tests FindLink, FindJoint, ParentJoint and X_RootLink at the edges.
TEST(UrdfTest, Lookups) {
  const RobotModel m = LoadRobotModel(kIant);
  EXPECT_EQ(m.FindLink("nope"), nullptr);
  EXPECT_EQ(m.FindJoint("nope"), nullptr);
  ASSERT_NE(m.FindJoint("caster_joint"), nullptr);
  EXPECT_EQ(m.FindJoint("caster_joint")->type, Joint::Type::kFixed);
  EXPECT_EQ(m.ParentJoint("base_link"), nullptr);
  ASSERT_NE(m.ParentJoint("right_wheel"), nullptr);
  EXPECT_EQ(m.ParentJoint("right_wheel")->name, "right_wheel_joint");
  EXPECT_TRUE(m.X_RootLink("base_link").isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_THROW(m.X_RootLink("nope"), std::out_of_range);
}

// Tests rpy (fixed-axis x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll)) against the rotation
// written out by hand, joint composition down a chain, inertia turned into the link's
// axes, and axis normalisation and default.
TEST(UrdfTest, RpyCompositionAndFrames) {
  const double r = 0.3, p = -0.5, y = 1.2;
  const std::string text = Robot(
      LinkXml("base") + LinkXml("a") + LinkXml("b") +
      "  <link name=\"c\"><inertial><origin xyz=\"0.1 0.2 0.3\" rpy=\"0 0 1.5707963267948966\"/><mass value=\"2\"/>"
      "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"2\" iyz=\"0\" izz=\"3\"/></inertial></link>\n" +
      JointXml("ja", "fixed", "base", "a", "<origin xyz=\"1 2 3\" rpy=\"0.3 -0.5 1.2\"/>") +
      JointXml("jb", "continuous", "base", "b", "<origin xyz=\"1 0 0\" rpy=\"0 0 1.5707963267948966\"/><axis xyz=\"0 0 2\"/>") +
      JointXml("jc", "revolute", "b", "c", "<origin xyz=\"1 0 0\"/><limit effort=\"1\" velocity=\"1\" lower=\"-1\" upper=\"1\"/>"));
  const RobotModel m = LoadRobotModel(WriteFile(kOut / "rpy.urdf", text).string());
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p), cy = std::cos(y), sy = std::sin(y);
  Eigen::Matrix3d R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  const Joint* ja = m.FindJoint("ja");
  ASSERT_NE(ja, nullptr);
  EXPECT_TRUE(ja->X_PC.linear().isApprox(R, 1e-12)) << ja->X_PC.linear() << "\n vs\n" << R;
  EXPECT_TRUE(ja->X_PC.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(m.FindJoint("jb")->axis.isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_TRUE(m.FindJoint("jc")->axis.isApprox(Eigen::Vector3d(1, 0, 0)));  // no <axis>: x
  EXPECT_DOUBLE_EQ(m.FindJoint("jc")->lower, -1);
  EXPECT_DOUBLE_EQ(m.FindJoint("jc")->upper, 1);
  // c is 1 m along b's x, which is base's y: c sits at (1, 1, 0) in base.
  EXPECT_TRUE(m.X_RootLink("c").translation().isApprox(Eigen::Vector3d(1, 1, 0), 1e-12));
  EXPECT_TRUE((m.X_RootLink("c").linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  const Inertial& in = m.FindLink("c")->inertial;
  EXPECT_DOUBLE_EQ(in.mass, 2);
  EXPECT_TRUE(in.p_LCom.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(in.I_Com.isApprox(Eigen::Vector3d(2, 1, 3).asDiagonal().toDenseMatrix(), 1e-12)) << in.I_Com;
}

// Tests that package://, relative and file:// meshes and a texture resolve to absolute paths.
TEST(UrdfTest, MeshAndTexturePathsResolve) {
  const fs::path dir = kOut / "paths";
  fs::remove_all(dir);
  const fs::path body = WriteFile(dir / "pkgs" / "mypkg" / "meshes" / "body.stl", "solid body\n");
  const fs::path wheel = WriteFile(dir / "robot" / "meshes" / "wheel.stl", "solid wheel\n");
  const fs::path tex = WriteFile(dir / "robot" / "textures" / "skin.png", "png");
  fs::create_directories(dir / "empty");
  const std::string text = Robot(
      "  <link name=\"base\">" + kInertial +
      "\n    <visual><geometry><mesh filename=\"package://mypkg/meshes/body.stl\" scale=\"0.001 0.001 0.001\"/>"
      "</geometry><material name=\"skin\"><texture filename=\"textures/skin.png\"/></material></visual>\n"
      "    <visual><geometry><mesh filename=\"file://" + fs::absolute(wheel).string() + "\"/></geometry>"
      "<material name=\"skin\"/></visual>\n"
      "    <collision><geometry><mesh filename=\"meshes/wheel.stl\"/></geometry></collision>\n  </link>\n");
  UrdfOptions options;
  options.package_paths = {(dir / "empty").string(), (dir / "pkgs").string()};
  const fs::path urdf = WriteFile(dir / "robot" / "r.urdf", text);
  const RobotModel m = LoadRobotModel(urdf.string(), options);
  const Link& l = m.links.at(0);
  ASSERT_EQ(l.visuals.size(), 2u);
  const auto norm = [](const fs::path& p) { return fs::absolute(p).lexically_normal().string(); };
  EXPECT_EQ(l.visuals[0].shape.kind, Shape::Kind::kMesh);
  EXPECT_EQ(l.visuals[0].shape.mesh_file, norm(body));
  EXPECT_TRUE(l.visuals[0].shape.mesh_scale.isApprox(Eigen::Vector3d::Constant(0.001)));
  EXPECT_EQ(l.visuals[0].texture_file, norm(tex));
  EXPECT_EQ(l.visuals[1].shape.mesh_file, norm(wheel));
  EXPECT_EQ(l.visuals[1].texture_file, norm(tex));  // the material defined by the first visual
  EXPECT_EQ(l.collisions.at(0).mesh_file, norm(wheel));
  // Without the package folder the same file fails, naming where it looked.
  ExpectProblem(Problems(urdf, UrdfOptions{{(dir / "empty").string()}}), urdf, 4,
                "link[base]/visual[0]/geometry/mesh", "not found (tried " + (dir / "empty").string());
}

// Tests that one file with several problems reports all of them, each at its line.
TEST(UrdfTest, ReportsEveryProblem) {
  const std::string text = Robot(
      InertialLink(R"(<mass value="0"/><!--A-->)", kInertia) +
      "  <link name=\"wheel\">" + kInertial + "<visual><geometry><sphere radius=\"0.1\"/></geometry>"
      "<material name=\"red\"/><!--B--></visual></link>\n" +
      "  <joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"wheel\"/>\n"
      "    <axis xyz=\"0 0 0\"/><!--C-->\n  </joint>\n" +
      JointXml("k", "fixed", "ghost", "base") + "<!--D-->\n");
  const fs::path file = WriteFile(kOut / "several.urdf", text);
  const std::vector<ConfigError> errors = Problems(file);
  EXPECT_EQ(errors.size(), 4u) << Describe(errors);
  ExpectProblem(errors, file, MarkedLine(text, "<!--A-->"), "link[base]/inertial/mass", "value=0 must be > 0");
  ExpectProblem(errors, file, MarkedLine(text, "<!--B-->"), "link[wheel]/visual[0]/material", "'red' is not defined");
  ExpectProblem(errors, file, MarkedLine(text, "<!--C-->"), "joint[j]/axis", "zero length");
  ExpectProblem(errors, file, MarkedLine(text, "<!--D-->") - 1, "joint[k]/parent", "link 'ghost' is not defined");
  try {
    LoadRobotModel(file.string());
  } catch (const ConfigErrors& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ":"), std::string::npos);
  }
}

// Tests that a file that cannot be opened is reported by name.
TEST(UrdfTest, UnreadableFile) {
  fs::create_directories(kOut);
  const fs::path missing = kOut / "no-such-file.urdf";
  ExpectProblem(Problems(missing), missing, 0, "", "cannot read the file");
  ExpectProblem(Problems(kOut), kOut, 0, "", "is a directory");
}

// Tests that a legal long chain loads, every link at its place: validation is linear
// in the links (100,000 took 3 minutes; issue 14, defect 17).
TEST(UrdfTest, ALongChainLoads) {
  const fs::path file = WriteFile(kOut / "chain500.urdf", Chain(500));
  const RobotModel m = LoadRobotModel(file.string());
  ASSERT_EQ(m.links.size(), 500u);
  EXPECT_EQ(m.root_link, "l0");
  const auto poses = m.LinkPoses();
  ASSERT_EQ(poses.size(), 500u);
  EXPECT_NEAR(poses.at("l499").translation().x(), 0.499, 1e-12);
  EXPECT_TRUE(poses.at("l499").isApprox(m.X_RootLink("l499")));
}

/// A copy of the iAnt at `dir`/iant/iant.urdf (meshes alongside) with its chassis
/// mesh named `mesh_uri`; returns the URDF's path.
fs::path IantCopy(const fs::path& dir, const std::string& mesh_uri, const std::string& mesh_text = "") {
  fs::remove_all(dir);
  const fs::path src = fs::path(kIant).parent_path();
  fs::create_directories(dir / "iant");
  fs::copy(src / "meshes", dir / "iant" / "meshes", fs::copy_options::recursive);
  if (!mesh_text.empty()) WriteFile(dir / "iant" / "meshes" / "chassis.obj", mesh_text);
  std::ifstream in(kIant);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string from = "meshes/chassis.obj";
  text.replace(text.find(from), from.size(), mesh_uri);
  return WriteFile(dir / "iant" / "iant.urdf", text);
}

/// The problem loading the physics world with robot.model = `urdf`, or a failure.
ConfigError WorldProblem(const fs::path& urdf) {
  try {
    LoadWorldFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-physics.yaml",
                  {ConfigOverride::Parse("robot.model=" + urdf.string())}, formica::testing::TestRegistry());
  } catch (const ConfigError& e) {
    return e.problems().front();  // the first of several, or the one
  }
  ADD_FAILURE() << "the world loaded";
  return ConfigError("", "", "");
}

// Tests that surface wheels (physics.wheels: surface) are refused for a robot with a
// moving joint besides its driven wheels: its one rigid body cannot carry it, and its
// wheels would not be driven (issue 16).
TEST(UrdfTest, SurfaceWheelsAreRefusedForARobotWithAnotherMovingJoint) {
  const fs::path dir = kOut / "caster-turns";
  const fs::path urdf = IantCopy(dir, "meshes/chassis.obj");
  std::ifstream in(urdf);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string from = "<joint name=\"caster_joint\" type=\"fixed\">";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "<joint name=\"caster_joint\" type=\"continuous\">");
  WriteFile(urdf, text);
  // Hinged wheels build it (the caster a hinged body of its own) ...
  EXPECT_NO_THROW(LoadWorldFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-physics.yaml",
                                {ConfigOverride::Parse("robot.model=" + urdf.string()), ConfigOverride::Parse("physics.wheels=hinged")},
                                formica::testing::TestRegistry()));
  // ... surface wheels do not.
  try {
    LoadWorldFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-physics.yaml",
                  {ConfigOverride::Parse("robot.model=" + urdf.string()), ConfigOverride::Parse("physics.wheels=surface")},
                  formica::testing::TestRegistry());
    ADD_FAILURE() << "the world loaded";
  } catch (const ConfigError& e) {
    const ConfigError& p = e.problems().front();
    EXPECT_EQ(p.field(), "physics.wheels") << e.what();
    EXPECT_NE(p.message().find("only moving joints are its two driven wheels"), std::string::npos) << e.what();
  }
}

// Tests that a run resolves package:// meshes as validate does: a world whose robot
// names its mesh by package loads, and a package mesh that is not there is refused
// at load with the URDF's line (issue 14, defect 15).
TEST(UrdfTest, PackageMeshesResolveInAWorldAsInValidate) {
  const fs::path urdf = IantCopy(kOut / "package-mesh", "package://iant/meshes/chassis.obj");
  EXPECT_NO_THROW(LoadRobotModel(urdf.string(), DefaultUrdfOptions(urdf.string())));
  EXPECT_NO_THROW(LoadWorldFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-physics.yaml",
                                {ConfigOverride::Parse("robot.model=" + urdf.string())},
                                formica::testing::TestRegistry()));
  const fs::path missing = IantCopy(kOut / "package-mesh-missing", "package://iant/meshes/none.obj");
  const ConfigError e = WorldProblem(missing);
  EXPECT_EQ(e.location(), missing.string() + ":23") << e.what();
  EXPECT_EQ(e.field(), "link[base_link]/visual[0]/geometry/mesh") << e.what();
  EXPECT_NE(e.message().find("not found"), std::string::npos) << e.what();
}

// Tests that a mesh that cannot be read is blamed on the URDF's <mesh> element, file and
// line, with the mesh file's own problem (issue 14, defect 19).
TEST(UrdfTest, AnUnreadableMeshNamesTheUrdfAndItsLine) {
  const fs::path urdf = IantCopy(kOut / "bad-mesh", "meshes/chassis.obj", "this is not a mesh\n");
  const ConfigError e = WorldProblem(urdf);
  EXPECT_EQ(e.location(), urdf.string() + ":23") << e.what();
  EXPECT_EQ(e.field(), "link[base_link]/visual[0]/geometry/mesh") << e.what();
  EXPECT_NE(e.message().find("chassis.obj"), std::string::npos) << e.what();
}

// Tests that what urdfdom says about a file it refuses goes into the error, not onto
// stderr (issue 14, defect 19).
TEST(UrdfTest, UrdfdomsMessagesGoIntoTheErrorNotStderr) {
  // A <safety_controller> without k_velocity: only urdfdom checks it.
  const fs::path file = WriteFile(kOut / "urdfdom-refuses.urdf",
                                  Robot(Wheel("<limit effort=\"1\" velocity=\"1\"/><safety_controller/>")));
  ::testing::internal::CaptureStderr();
  const std::vector<ConfigError> errors = Problems(file);
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "");
  ExpectProblem(errors, file, 0, "robot", "urdfdom could not read the file: ");
  ExpectProblem(errors, file, 0, "robot", "k_velocity");
}

// ---- broken files, one ctest entry each ----

struct BadCase {
  std::string name;
  std::string text;
  std::string field;  ///< the element the problem must name
  std::string words;  ///< a part of the message
  int line = -1;      ///< the line to report; -1: the line marked <!--HERE-->; 0: none
};

/// Names a case in test output (instead of gtest's byte dump).
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BrokenUrdf : public ::testing::TestWithParam<BadCase> {};

// Tests that LoadRobotModel refuses the file with a ConfigError naming file, line and element.
TEST_P(BrokenUrdf, IsRefusedWithFileLineAndElement) {
  const BadCase& c = GetParam();
  const fs::path file = WriteFile(kOut / "broken" / (c.name + ".urdf"), c.text);
  bool threw = false;
  try {
    LoadRobotModel(file.string());
  } catch (const ConfigErrors&) {
    threw = true;
  } catch (const ConfigError&) {
    threw = true;
  }
  ASSERT_TRUE(threw) << "loaded without complaint";
  const int line = c.line >= 0 ? c.line : MarkedLine(c.text);
  ASSERT_TRUE(c.line >= 0 || line > 0) << "the case has no <!--HERE--> marker";
  ExpectProblem(Problems(file), file, line, c.field, c.words);
}

const std::string kHere = "<!--HERE-->";

std::vector<BadCase> BadCases() {
  return {
      // The XML itself.
      {"DeepNesting100000", DeepNesting(100000), "xml", "nested more than 100 levels", 1},
      {"DeepInsideRobot", [] {
         std::string s = "<robot name=\"t\">\n";
         for (int i = 0; i < 40; ++i) s += "<a>\n";
         for (int i = 0; i < 40; ++i) s += "</a>";
         return s + "\n</robot>\n";
       }(), "a", "nested more than 32 levels", 33},
      {"EmptyFile", "", "xml", "empty", 0},
      {"NotXml", "this is not a URDF, just words\n", "xml", "malformed XML", 1},
      // The iAnt cut off inside an attribute: the problem is on its last line.
      {"Truncated", TruncatedIant(), "xml", "malformed XML", MarkedLine(TruncatedIant() + kHere)},
      {"TruncatedAfterElement", "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n" + LinkXml("base") + "  <link name=\"b\">" + kHere + "\n",
       "xml", "never closed"},
      {"RootNotRobot", "<?xml version=\"1.0\"?>\n<sdf version=\"1.6\">" + kHere + "\n</sdf>\n", "sdf", "not <robot>"},
      {"MissingRobotName", "<robot>" + kHere + "\n" + LinkXml("base") + "</robot>\n", "robot", "missing attribute 'name'"},
      // Mass and inertia.
      {"MassZero", Robot(InertialLink(R"(<mass value="0"/>)" + kHere, kInertia)), "link[base]/inertial/mass",
       "value=0 must be > 0"},
      {"MassNegative", Robot(InertialLink(R"(<mass value="-1.5"/>)" + kHere, kInertia)), "link[base]/inertial/mass",
       "value=-1.5 must be > 0"},
      {"MassNotANumber", Robot(InertialLink(R"(<mass value="abc"/>)" + kHere, kInertia)), "link[base]/inertial/mass",
       "value='abc': expected a finite number, got not a number"},
      {"MassInfinite", Robot(InertialLink(R"(<mass value="inf"/>)" + kHere, kInertia)), "link[base]/inertial/mass",
       "not finite"},
      {"InertialWithoutMass", Robot("  <link name=\"base\">\n    <inertial>" + kHere + "\n      " + kInertia +
                                    "\n    </inertial>\n  </link>\n"),
       "link[base]/inertial/mass", "missing <mass>"},
      {"NegativeIxx", Robot(InertialLink(kMass, R"(<inertia ixx="-0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>)" + kHere)),
       "link[base]/inertial/inertia", "ixx=-0.01 is negative"},
      {"TriangleInequality", Robot(InertialLink(kMass, R"(<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05"/>)" + kHere)),
       "link[base]/inertial/inertia", "triangle inequality"},
      {"InertiaNotPositive", Robot(InertialLink(kMass, R"(<inertia ixx="0.01" ixy="0.05" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>)" + kHere)),
       "link[base]/inertial/inertia", "not positive semi-definite"},
      {"MasslessMovingLink", Robot(LinkXml("base") + "  <link name=\"wheel\"/>" + kHere + "\n" +
                                   JointXml("j", "continuous", "base", "wheel")),
       "link[wheel]", "no <inertial>"},
      // Numbers and shapes.
      {"NanInXyz", Robot(LinkXml("base") + LinkXml("a") + JointXml("j", "fixed", "base", "a", "<origin xyz=\"0 nan 0\"/>")),
       "joint[j]/origin", "xyz='0 nan 0': expected 3 finite numbers, got not finite", 5},
      {"RpyNotANumber", Robot(ShapeLink(R"(<origin rpy="0 0 abc"/><geometry><sphere radius="0.1"/></geometry>)" + kHere)),
       "link[base]/visual[0]/origin", "rpy='0 0 abc'"},
      {"NegativeBoxSize", Robot(ShapeLink(R"(<geometry><box size="0.1 -0.2 0.1"/></geometry>)" + kHere)),
       "link[base]/visual[0]/geometry/box", "every extent must be > 0"},
      {"BoxWithTwoNumbers", Robot(ShapeLink(R"(<geometry><box size="0.1 0.2"/></geometry>)" + kHere, "collision")),
       "link[base]/collision[0]/geometry/box", "expected 3 finite numbers, got 2 numbers"},
      {"NegativeRadius", Robot(ShapeLink(R"(<geometry><sphere radius="-0.02"/></geometry>)" + kHere, "collision")),
       "link[base]/collision[0]/geometry/sphere", "radius=-0.02 must be > 0"},
      {"ZeroCylinderLength", Robot(ShapeLink(R"(<geometry><cylinder radius="0.04" length="0"/></geometry>)" + kHere)),
       "link[base]/visual[0]/geometry/cylinder", "length=0 must be > 0"},
      {"CylinderWithoutRadius", Robot(ShapeLink(R"(<geometry><cylinder length="0.1"/></geometry>)" + kHere)),
       "link[base]/visual[0]/geometry/cylinder", "missing attribute 'radius'"},
      {"UnknownShape", Robot(ShapeLink(R"(<geometry><cone radius="0.1"/></geometry>)" + kHere)),
       "link[base]/visual[0]/geometry/cone", "unknown shape <cone>"},
      {"MissingMesh", Robot(ShapeLink(R"(<geometry><mesh filename="meshes/none.stl"/></geometry>)" + kHere)),
       "link[base]/visual[0]/geometry/mesh", "file 'meshes/none.stl' not found"},
      {"PackageMeshWithoutPaths", Robot(ShapeLink(R"(<geometry><mesh filename="package://nopkg/a.stl"/></geometry>)" + kHere)),
       "link[base]/visual[0]/geometry/mesh", "no package paths"},
      // Materials.
      {"UndefinedMaterial", Robot(ShapeLink(R"(<geometry><sphere radius="0.1"/></geometry>)" "\n      <material name=\"red\"/>" + kHere)),
       "link[base]/visual[0]/material", "material 'red' is not defined"},
      {"RgbaOutOfRange", Robot("  <material name=\"red\">\n    <color rgba=\"1.5 0 0 1\"/>" + kHere + "\n  </material>\n" + LinkXml("base")),
       "material[red]/color", "values must lie in [0, 1]"},
      {"RgbaThreeNumbers", Robot(ShapeLink(R"(<geometry><sphere radius="0.1"/></geometry>)"
                                           "\n      <material name=\"red\"><color rgba=\"1 0 0\"/></material>" + kHere)),
       "link[base]/visual[0]/material/color", "expected 4 finite numbers, got 3 numbers"},
      {"MissingTexture", Robot("  <material name=\"skin\"><texture filename=\"tex/none.png\"/></material>" + kHere + "\n" + LinkXml("base")),
       "material[skin]/texture", "file 'tex/none.png' not found"},
      // Joints.
      {"UnknownParentLink", Robot(LinkXml("base") + LinkXml("a") + JointXml("j", "fixed", "nowhere", "a")),
       "joint[j]/parent", "link 'nowhere' is not defined", 5},
      {"TwoRoots", Robot(LinkXml("base") + LinkXml("other")), "link[other]", "a second root link", 4},
      {"Cycle", Robot(LinkXml("base") + LinkXml("a") + LinkXml("b") + JointXml("j1", "fixed", "a", "b") +
                      JointXml("j2", "fixed", "b", "a")),
       "joint[j2]", "cycle: a -> b -> a", 7},
      {"TwoParents", Robot(LinkXml("base") + LinkXml("a") + LinkXml("b") + JointXml("j1", "fixed", "base", "a") +
                           JointXml("j2", "fixed", "base", "b") + JointXml("j3", "fixed", "b", "a")),
       "joint[j3]/child", "link 'a' already has a parent: joint 'j1' at line 6", 8},
      {"DuplicateLinkName", Robot(LinkXml("base") + LinkXml("base")), "link[base]", "duplicate link name (first defined at line 3)", 4},
      {"DuplicateJointName", Robot(LinkXml("base") + LinkXml("a") + LinkXml("b") + JointXml("j", "fixed", "base", "a") +
                                   JointXml("j", "fixed", "base", "b")),
       "joint[j]", "duplicate joint name", 7},
      {"UnknownJointType", Robot(LinkXml("base") + LinkXml("a") + JointXml("j", "hinge", "base", "a")), "joint[j]",
       "unknown type 'hinge'", 5},
      {"ZeroAxis", Robot(Wheel("<axis xyz=\"0 0 0\"/>" + kHere)), "joint[j]/axis", "the axis has zero length"},
      {"NegativeEffort", Robot(Wheel("<limit effort=\"-1\" velocity=\"15\"/>" + kHere)), "joint[j]/limit",
       "effort=-1 is negative"},
      {"NegativeVelocity", Robot(Wheel("<limit effort=\"1\" velocity=\"-15\"/>" + kHere)), "joint[j]/limit",
       "velocity=-15 is negative"},
      {"LowerAboveUpper", Robot(Wheel("<limit effort=\"1\" velocity=\"1\" lower=\"1\" upper=\"-1\"/>" + kHere, "revolute")),
       "joint[j]/limit", "lower=1 is above upper=-1"},
      {"RevoluteWithoutLimit", Robot(Wheel("<axis xyz=\"0 1 0\"/>", "revolute")), "joint[j]/limit",
       "a revolute joint needs a <limit>", 5},
      {"LimitNotANumber", Robot(Wheel("<limit effort=\"1\" velocity=\"fast\"/>" + kHere)), "joint[j]/limit",
       "velocity='fast'"},
      // What the simulation cannot represent (issue 14, defect 25).
      {"MassHuge", Robot(InertialLink(R"(<mass value="1e30"/>)" + kHere, kInertia)), "link[base]/inertial/mass",
       "value=1e+30 must be in [0.0001, 10000] kg"},
      {"MassTiny", Robot(InertialLink(R"(<mass value="1e-300"/>)" + kHere, kInertia)), "link[base]/inertial/mass",
       "must be in [0.0001, 10000] kg"},
      {"CameraFarAway", Robot(LinkXml("base") + LinkXml("camera_link") +
                              JointXml("j", "fixed", "base", "camera_link", "<origin xyz=\"1e200 0 0\"/>")),
       "joint[j]/origin", "an offset must lie within 100 m", 5},
      {"ZeroIxx", Robot(InertialLink(kMass, R"(<inertia ixx="0" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>)" + kHere)),
       "link[base]/inertial/inertia", "ixx=0: a body needs a moment of inertia > 0"},
      {"InertiaHuge", Robot(InertialLink(kMass, R"(<inertia ixx="1e200" ixy="0" ixz="0" iyy="1e200" iyz="0" izz="1e200"/>)" + kHere)),
       "link[base]/inertial/inertia", "must be at most 10000 kg m^2"},
      {"BoxHuge", Robot(ShapeLink(R"(<geometry><box size="0.1 1e200 0.1"/></geometry>)" + kHere)),
       "link[base]/visual[0]/geometry/box", "every extent must be in [0.0001, 100] m"},
      {"RadiusTiny", Robot(ShapeLink(R"(<geometry><sphere radius="1e-300"/></geometry>)" + kHere, "collision")),
       "link[base]/collision[0]/geometry/sphere", "must be in [0.0001, 100] m"},
      {"EffortHuge", Robot(Wheel("<limit effort=\"1e30\" velocity=\"15\"/>" + kHere)), "joint[j]/limit",
       "effort=1e+30 must be at most 10000"},
      {"MeshScaleHuge", Robot(ShapeLink(R"(<geometry><mesh filename="r.urdf" scale="1e300 1 1"/></geometry>)" + kHere)),
       "link[base]/visual[0]/geometry/mesh", "at most 1e+06"},
      // Size caps (defect 17): refused before any of it is read.
      {"TooManyLinks", Chain(2000), "robot", "has 2000 <link> elements; at most 1000", 2},
  };
}

INSTANTIATE_TEST_SUITE_P(Urdf, BrokenUrdf, ::testing::ValuesIn(BadCases()),
                         [](const ::testing::TestParamInfo<BadCase>& c) { return c.param.name; });

}  // namespace
}  // namespace formica::physics
