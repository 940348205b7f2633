#include "physics/robot_model.h"

#include "core/data_dir.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "core/config.h"
#include "core/diagnostics.h"
#include "core/error.h"

namespace formica::physics {

namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

/// Elements nested deeper than this are refused; a URDF needs about six levels.
/// (tinyxml2 itself stops at 100, urdfdom's tinyxml has no limit at all.)
constexpr int kMaxDepth = 32;
/// Relative slack of the inertia checks, as a fraction of the trace.
constexpr double kInertiaTolerance = 1e-6;
/// Shortest joint axis that is not taken for zero.
constexpr double kMinAxisNorm = 1e-9;

/// Formats a number for a message.
std::string Fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Splits `text` on white space and reads each token as a number; nullopt if a
/// token is not one (std::from_chars: no trailing junk, unlike strtod or urdfdom).
std::optional<std::vector<double>> ParseNumbers(std::string_view text) {
  std::vector<double> out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    const char* first = text.data() + i;
    const char* last = text.data() + j;
    if (*first == '+' && last - first > 1 && first[1] != '-') ++first;  // from_chars refuses '+'
    double v = 0;
    const auto [end, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || end != last) return std::nullopt;
    out.push_back(v);
    i = j;
  }
  return out;
}

/// URDF's roll-pitch-yaw: fixed-axis rotations about x, then y, then z.
Eigen::Matrix3d Rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// A message for a tinyxml2 parse failure.
std::string XmlProblem(const tinyxml2::XMLDocument& doc) {
  using namespace tinyxml2;  // the error codes, in this function only
  std::string what;
  switch (doc.ErrorID()) {
    case XML_ERROR_EMPTY_DOCUMENT: return "the file is empty (no XML element)";
    case XML_ELEMENT_DEPTH_EXCEEDED:
      return "elements nested more than " + std::to_string(TINYXML2_MAX_ELEMENT_DEPTH) + " levels deep";
    case XML_ERROR_PARSING_TEXT: what = "text outside any element (is this an XML file?)"; break;
    case XML_ERROR_PARSING_ATTRIBUTE: what = "a malformed attribute"; break;
    case XML_ERROR_PARSING_ELEMENT: what = "a malformed element"; break;
    case XML_ERROR_MISMATCHED_ELEMENT: what = "an element closed by the wrong tag"; break;
    case XML_ERROR_PARSING: what = "an element that is never closed (is the file truncated?)"; break;
    default: what = "cannot parse"; break;
  }
  // ErrorStr() reads "Error=NAME ErrorID=.. Line number=N[: detail]"; keep the detail.
  const std::string s = doc.ErrorStr() ? doc.ErrorStr() : "";
  const auto colon = s.find(": ", s.find("Line number="));
  const std::string detail = colon == std::string::npos ? "" : ", " + s.substr(colon + 2);
  return "malformed XML: " + what + " [" + doc.ErrorName() + detail + "]";
}

/// The first element, in document order, more than `limit` levels deep (`e` is at `depth`), or nullptr.
const XMLElement* TooDeep(const XMLElement* e, int depth, int limit) {
  if (depth > limit) return e;
  for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (const XMLElement* d = TooDeep(c, depth + 1, limit)) return d;
  }
  return nullptr;
}

/// Collects urdfdom's console_bridge messages instead of printing them.
class Collect final : public console_bridge::OutputHandler {
 public:
  explicit Collect(std::string& out) : out_(out) {}
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    out_ += (out_.empty() ? "" : "; ") + text;
  }

 private:
  std::string& out_;
};

/// urdf::parseURDF with its console messages (errors only) appended to `said`. The
/// console handler is process-wide, so parses take turns.
urdf::ModelInterfaceSharedPtr ParseQuietly(const std::string& text, std::string& said) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  Collect collect(said);
  console_bridge::useOutputHandler(&collect);
  struct Restore {
    ~Restore() { console_bridge::restorePreviousOutputHandler(); }
  } restore;
  return urdf::parseURDF(text);
}

/// A colour and texture, from a top-level <material> or one inside a <visual>.
struct MaterialDef {
  int line = 0;
  bool defined = false;  ///< has a <color> or <texture> (even a broken one)
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1};
  std::string texture;
};

/// Reads one URDF document, keeping every problem it finds.
class Reader {
 public:
  Reader(std::string file, const UrdfOptions& options)
      : file_(std::move(file)), dir_(fs::path(file_).parent_path()), options_(options) {}

  /// Reads and checks `text` (the file's contents); throws on any problem.
  RobotModel Read(const std::string& text) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      Fail(doc.ErrorLineNum(), "xml", XmlProblem(doc));
      ThrowIfAny();
    }
    const XMLElement* robot = doc.RootElement();
    if (!robot) {
      Fail(0, "xml", "the file holds no XML element");
    } else if (std::string(robot->Name()) != "robot") {
      Fail(robot->GetLineNum(), robot->Name(), "the root element is <" + std::string(robot->Name()) +
                                                   ">, not <robot>: this is not a URDF file");
    } else if (const XMLElement* second = robot->NextSiblingElement()) {
      Fail(second->GetLineNum(), second->Name(), "a second top-level element after <robot>");
    } else if (const XMLElement* deep = TooDeep(robot, 1, kMaxDepth)) {
      Fail(deep->GetLineNum(), deep->Name(),
           "elements nested more than " + std::to_string(kMaxDepth) + " levels deep");
    }
    ThrowIfAny();
    for (const char* kind : {"link", "joint"}) {
      int n = 0;
      for (const XMLElement* e = robot->FirstChildElement(kind); e; e = e->NextSiblingElement(kind)) ++n;
      if (n > kMaxUrdfLinks) {
        Fail(robot, "robot", "has " + std::to_string(n) + " <" + kind + "> elements; at most " +
                                 std::to_string(kMaxUrdfLinks) + " are supported");
      }
    }
    ThrowIfAny();
    ReadRobot(robot);
    ThrowIfAny();
    CrossCheck(text);
    ThrowIfAny();
    return std::move(model_);
  }

 private:
  // Records a problem at `line` (0: the file as a whole).
  void Fail(int line, const std::string& field, const std::string& message) {
    errors_.Add(line > 0 ? file_ + ":" + std::to_string(line) : file_, field, message);
  }
  void Fail(const XMLElement* e, const std::string& field, const std::string& message) {
    Fail(e->GetLineNum(), field, message);
  }
  void ThrowIfAny() const { errors_.ThrowIfAny(); }

  // Reads attribute `attr` of `e` as exactly `n` finite numbers into `out`. Returns
  // false, leaving `out` alone, when it is absent (a problem only if `required`) or bad.
  bool ReadNumbers(const XMLElement* e, const char* attr, const std::string& field, std::size_t n,
                   double* out, bool required) {
    const char* text = e->Attribute(attr);
    if (!text) {
      if (required) Fail(e, field, std::string("missing attribute '") + attr + "'");
      return false;
    }
    const auto v = ParseNumbers(text);
    const bool finite = v && std::all_of(v->begin(), v->end(), [](double x) { return std::isfinite(x); });
    if (!v || v->size() != n || !finite) {
      const std::string want = n == 1 ? "a finite number" : std::to_string(n) + " finite numbers";
      std::string got = !v ? "not a number" : !finite ? "not finite" : std::to_string(v->size()) + " numbers";
      Fail(e, field, std::string(attr) + "='" + text + "': expected " + want + ", got " + got);
      return false;
    }
    std::copy(v->begin(), v->end(), out);
    return true;
  }

  // Reads a required number that must be > 0 and within [lo, hi] (sizes, radii, mass).
  double ReadPositive(const XMLElement* e, const char* attr, const std::string& field, double lo, double hi,
                      const char* unit) {
    double v = 0;
    if (ReadNumbers(e, attr, field, 1, &v, true)) {
      if (v <= 0) {
        Fail(e, field, std::string(attr) + "=" + Fmt(v) + " must be > 0");
      } else if (v < lo || v > hi) {
        Fail(e, field, std::string(attr) + "=" + Fmt(v) + " must be in [" + Fmt(lo) + ", " + Fmt(hi) + "] " + unit);
      }
    }
    return v;
  }
  double ReadLength(const XMLElement* e, const char* attr, const std::string& field) {
    return ReadPositive(e, attr, field, kMinLengthM, kMaxLengthM, "m");
  }

  // The pose of the <origin> child of `e`, identity when there is none.
  Eigen::Isometry3d ReadOrigin(const XMLElement* e, const std::string& field) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const XMLElement* o = e->FirstChildElement("origin");
    if (!o) return X;
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
    if (ReadNumbers(o, "xyz", field + "/origin", 3, xyz.data(), false) && xyz.cwiseAbs().maxCoeff() > kMaxLengthM) {
      Fail(o, field + "/origin", std::string("xyz='") + o->Attribute("xyz") + "': an offset must lie within " +
                                     Fmt(kMaxLengthM) + " m of its frame");
      xyz.setZero();
    }
    ReadNumbers(o, "rpy", field + "/origin", 3, rpy.data(), false);
    X.translation() = xyz;
    X.linear() = Rpy(rpy);
    return X;
  }

  // Resolves a mesh or texture URI to an absolute path of an existing file.
  std::string Resolve(const XMLElement* e, const std::string& field, const std::string& uri) {
    std::vector<fs::path> tried;
    const std::string package = "package://", file = "file://";
    if (uri.rfind(package, 0) == 0) {
      const std::string rest = uri.substr(package.size());
      const auto slash = rest.find('/');
      if (slash == 0 || slash == std::string::npos || slash + 1 == rest.size()) {
        Fail(e, field, "'" + uri + "' is not of the form package://name/path");
        return "";
      }
      for (const std::string& d : options_.package_paths) tried.push_back(fs::path(d) / rest);
    } else {
      const fs::path p = uri.rfind(file, 0) == 0 ? uri.substr(file.size()) : uri;
      tried.push_back(p.is_absolute() ? p : dir_ / p);
    }
    std::string list;
    for (const fs::path& p : tried) {
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) return fs::absolute(p, ec).lexically_normal().string();
      list += (list.empty() ? "" : ", ") + p.string();
    }
    Fail(e, field, "file '" + uri + "' not found" +
                       (tried.empty() ? " (no package paths to look in)" : " (tried " + list + ")"));
    return "";
  }

  // Reads the <color> and <texture> of a material element.
  MaterialDef ReadMaterialBody(const XMLElement* m, const std::string& field) {
    MaterialDef d;
    d.line = m->GetLineNum();
    if (const XMLElement* c = m->FirstChildElement("color")) {
      Eigen::Vector4d rgba;
      if (ReadNumbers(c, "rgba", field + "/color", 4, rgba.data(), true)) {
        if ((rgba.array() < 0).any() || (rgba.array() > 1).any()) {
          Fail(c, field + "/color", std::string("rgba='") + c->Attribute("rgba") + "': values must lie in [0, 1]");
        }
        d.rgba = rgba;
      }
      d.defined = true;
    }
    if (const XMLElement* t = m->FirstChildElement("texture")) {
      const char* name = t->Attribute("filename");
      if (!name || !*name) {
        Fail(t, field + "/texture", "missing attribute 'filename'");
      } else {
        d.texture = Resolve(t, field + "/texture", name);
      }
      d.defined = true;
    }
    return d;
  }

  // Reads the <origin> and <geometry> of a <visual> or <collision>.
  Shape ReadShape(const XMLElement* e, const std::string& field) {
    Shape s;
    s.X_LS = ReadOrigin(e, field);
    const XMLElement* g = e->FirstChildElement("geometry");
    if (!g) {
      Fail(e, field + "/geometry", "missing <geometry>");
      return s;
    }
    const XMLElement* k = g->FirstChildElement();
    if (!k) {
      Fail(g, field + "/geometry", "is empty: expected <box>, <cylinder>, <sphere> or <mesh>");
      return s;
    }
    if (k->NextSiblingElement()) Fail(k->NextSiblingElement(), field + "/geometry", "holds more than one shape");
    const std::string kind = k->Name();
    const std::string f = field + "/geometry/" + kind;
    s.line = k->GetLineNum();
    if (kind == "box") {
      s.kind = Shape::Kind::kBox;
      if (ReadNumbers(k, "size", f, 3, s.box_size.data(), true)) {
        if ((s.box_size.array() <= 0).any()) {
          Fail(k, f, std::string("size='") + k->Attribute("size") + "': every extent must be > 0");
        } else if ((s.box_size.array() < kMinLengthM).any() || (s.box_size.array() > kMaxLengthM).any()) {
          Fail(k, f, std::string("size='") + k->Attribute("size") + "': every extent must be in [" + Fmt(kMinLengthM) +
                         ", " + Fmt(kMaxLengthM) + "] m");
        }
      }
    } else if (kind == "cylinder") {
      s.kind = Shape::Kind::kCylinder;
      s.radius = ReadLength(k, "radius", f);
      s.length = ReadLength(k, "length", f);
    } else if (kind == "sphere") {
      s.kind = Shape::Kind::kSphere;
      s.radius = ReadLength(k, "radius", f);
    } else if (kind == "mesh") {
      s.kind = Shape::Kind::kMesh;
      const char* name = k->Attribute("filename");
      if (!name || !*name) {
        Fail(k, f, "missing attribute 'filename'");
      } else {
        s.mesh_file = Resolve(k, f, name);
      }
      if (ReadNumbers(k, "scale", f, 3, s.mesh_scale.data(), false)) {
        if ((s.mesh_scale.array() == 0).any()) {
          Fail(k, f, std::string("scale='") + k->Attribute("scale") + "': a zero scale flattens the mesh");
        } else if (s.mesh_scale.cwiseAbs().maxCoeff() > kMaxLengthM / kMinLengthM) {
          Fail(k, f, std::string("scale='") + k->Attribute("scale") + "': each factor must be at most " +
                         Fmt(kMaxLengthM / kMinLengthM) + " in size");
        }
      }
    } else {
      Fail(k, f, "unknown shape <" + kind + ">: expected <box>, <cylinder>, <sphere> or <mesh>");
    }
    return s;
  }

  // Reads an <inertial>: mass, centre of mass, and inertia turned into the link's axes.
  Inertial ReadInertial(const XMLElement* in, const std::string& field) {
    Inertial r;
    const Eigen::Isometry3d X = ReadOrigin(in, field);
    r.p_LCom = X.translation();
    if (const XMLElement* m = in->FirstChildElement("mass")) {
      r.mass = ReadPositive(m, "value", field + "/mass", kMinMassKg, kMaxMassKg, "kg");
    } else {
      Fail(in, field + "/mass", "missing <mass>: a link with <inertial> needs a mass");
    }
    const XMLElement* i = in->FirstChildElement("inertia");
    const std::string f = field + "/inertia";
    if (!i) {
      Fail(in, f, "missing <inertia>");
      return r;
    }
    static constexpr const char* kNames[] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
    double v[6] = {0, 0, 0, 0, 0, 0};
    bool ok = true;
    for (int k = 0; k < 6; ++k) ok = ReadNumbers(i, kNames[k], f, 1, &v[k], true) && ok;
    for (int k : {0, 3, 5}) {
      if (ok && v[k] < 0) {
        Fail(i, f, std::string(kNames[k]) + "=" + Fmt(v[k]) + " is negative");
        ok = false;
      } else if (ok && v[k] == 0) {
        Fail(i, f, std::string(kNames[k]) + "=0: a body needs a moment of inertia > 0 about each axis");
        ok = false;
      }
    }
    for (int k = 0; k < 6 && ok; ++k) {
      if (std::fabs(v[k]) > kMaxInertia) {
        Fail(i, f, std::string(kNames[k]) + "=" + Fmt(v[k]) + " must be at most " + Fmt(kMaxInertia) + " kg m^2 in size");
        ok = false;
      }
    }
    if (!ok) return r;
    Eigen::Matrix3d I;
    I << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();  // ascending
    const double tol = kInertiaTolerance * std::max(I.trace(), 1e-300);
    const std::string moments = "principal moments " + Fmt(p(0)) + ", " + Fmt(p(1)) + ", " + Fmt(p(2));
    if (p(0) < -tol) {
      Fail(i, f, "is not positive semi-definite (" + moments + ")");
    } else if (p(0) + p(1) < p(2) - tol) {
      Fail(i, f, moments + " break the triangle inequality: no moment may exceed the sum of the other two");
    }
    r.I_Com = X.linear() * I * X.linear().transpose();
    return r;
  }

  void ReadLink(const XMLElement* e) {
    Link link;
    link.line = e->GetLineNum();
    const char* name = e->Attribute("name");
    if (!name || !*name) {
      Fail(e, "link", "missing attribute 'name'");
      return;
    }
    link.name = name;
    const std::string field = "link[" + link.name + "]";
    if (const Link* first = Find(link.name)) {
      Fail(e, field, "duplicate link name (first defined at line " + std::to_string(first->line) + ")");
      return;
    }
    link_index_.emplace(link.name, model_.links.size());
    if (const XMLElement* in = e->FirstChildElement("inertial")) {
      link.has_inertial = true;  // even when broken, so that it is not also reported as massless
      link.inertial = ReadInertial(in, field + "/inertial");
    }
    int n = 0;
    for (const XMLElement* c = e->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      link.collisions.push_back(ReadShape(c, field + "/collision[" + std::to_string(n++) + "]"));
    }
    n = 0;
    for (const XMLElement* v = e->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual")) {
      const std::string f = field + "/visual[" + std::to_string(n++) + "]";
      Visual vis;
      vis.shape = ReadShape(v, f);
      if (const XMLElement* m = v->FirstChildElement("material")) ReadVisualMaterial(m, f + "/material", &vis);
      link.visuals.push_back(std::move(vis));
    }
    model_.links.push_back(std::move(link));
  }

  // A visual's material: its own <color>/<texture>, else the named top-level one.
  void ReadVisualMaterial(const XMLElement* m, const std::string& field, Visual* vis) {
    const char* name = m->Attribute("name");
    if (!name) {
      Fail(m, field, "missing attribute 'name'");
      return;
    }
    vis->material = name;
    MaterialDef d = ReadMaterialBody(m, field);
    if (!d.defined) {
      const auto it = materials_.find(vis->material);
      if (it == materials_.end()) {
        Fail(m, field, "material '" + vis->material + "' is not defined (no top-level <material name='" +
                           vis->material + "'> and no <color> or <texture> here)");
        return;
      }
      d = it->second;
    } else {
      materials_.emplace(vis->material, d);  // as urdfdom: later visuals may name it
    }
    vis->rgba = d.rgba;
    vis->texture_file = d.texture;
  }

  void ReadJoint(const XMLElement* e) {
    Joint j;
    j.line = e->GetLineNum();
    const char* name = e->Attribute("name");
    if (!name || !*name) {
      Fail(e, "joint", "missing attribute 'name'");
      return;
    }
    j.name = name;
    const std::string field = "joint[" + j.name + "]";
    if (const auto [it, fresh] = joint_line_.emplace(j.name, j.line); !fresh) {
      // Read on: its links are still checked and still have a parent.
      Fail(e, field, "duplicate joint name (first defined at line " + std::to_string(it->second) + ")");
    }
    static const std::map<std::string, Joint::Type> kTypes = {
        {"fixed", Joint::Type::kFixed},         {"continuous", Joint::Type::kContinuous},
        {"revolute", Joint::Type::kRevolute},   {"prismatic", Joint::Type::kPrismatic},
        {"floating", Joint::Type::kFloating},   {"planar", Joint::Type::kPlanar}};
    const char* type = e->Attribute("type");
    const auto t = type ? kTypes.find(type) : kTypes.end();
    if (t == kTypes.end()) {
      Fail(e, field, type ? "unknown type '" + std::string(type) +
                                "' (expected fixed, continuous, revolute, prismatic, floating or planar)"
                          : "missing attribute 'type'");
    } else {
      j.type = t->second;
    }
    j.X_PC = ReadOrigin(e, field);
    j.parent = ReadJointLink(e, "parent", field);
    j.child = ReadJointLink(e, "child", field);
    const XMLElement* child = e->FirstChildElement("child");
    if (!j.child.empty() && j.child == j.parent) {
      Fail(child, field + "/child", "link '" + j.child + "' cannot be its own parent");
    } else if (!j.child.empty()) {
      const auto [it, fresh] = parent_joint_.emplace(j.child, model_.joints.size());
      if (!fresh) {
        const Joint& first = model_.joints[it->second];
        Fail(child, field + "/child", "link '" + j.child + "' already has a parent: joint '" + first.name +
                                          "' at line " + std::to_string(first.line));
      }
    }
    const bool has_axis = j.type != Joint::Type::kFixed && j.type != Joint::Type::kFloating;
    if (const XMLElement* a = e->FirstChildElement("axis"); a && has_axis) {
      Eigen::Vector3d axis;
      if (ReadNumbers(a, "xyz", field + "/axis", 3, axis.data(), true)) {
        if (axis.norm() < kMinAxisNorm) {
          Fail(a, field + "/axis", std::string("xyz='") + a->Attribute("xyz") + "': the axis has zero length");
        } else {
          j.axis = axis.normalized();
        }
      }
    }
    const bool bounded = j.type == Joint::Type::kRevolute || j.type == Joint::Type::kPrismatic;
    if (const XMLElement* l = e->FirstChildElement("limit")) {
      const std::string f = field + "/limit";
      j.has_limit = true;
      for (const auto& [attr, value] : {std::pair{"effort", &j.effort}, std::pair{"velocity", &j.velocity}}) {
        if (ReadNumbers(l, attr, f, 1, value, true) && *value < 0) {
          Fail(l, f, std::string(attr) + "=" + Fmt(*value) + " is negative");
        } else if (*value > kMaxJointLimit) {
          Fail(l, f, std::string(attr) + "=" + Fmt(*value) + " must be at most " + Fmt(kMaxJointLimit));
        }
      }
      const bool lo = ReadNumbers(l, "lower", f, 1, &j.lower, false);
      const bool hi = ReadNumbers(l, "upper", f, 1, &j.upper, false);
      if (bounded && (lo || hi) && j.lower > j.upper) {
        Fail(l, f, "lower=" + Fmt(j.lower) + " is above upper=" + Fmt(j.upper));
      }
    } else if (bounded) {
      Fail(e, field + "/limit", std::string("a ") + type + " joint needs a <limit>");
    }
    if (const XMLElement* d = e->FirstChildElement("dynamics")) {
      const std::string f = field + "/dynamics";
      const bool damping = ReadNumbers(d, "damping", f, 1, &j.damping, false);
      const bool friction = ReadNumbers(d, "friction", f, 1, &j.friction, false);
      if (!d->Attribute("damping") && !d->Attribute("friction")) Fail(d, f, "has neither damping nor friction");
      if ((damping && j.damping < 0) || (friction && j.friction < 0)) {
        Fail(d, f, "damping and friction must be >= 0");
      } else if (j.damping > kMaxJointLimit || j.friction > kMaxJointLimit) {
        Fail(d, f, "damping and friction must be at most " + Fmt(kMaxJointLimit));
      }
    }
    model_.joints.push_back(std::move(j));
  }

  // The link named by a joint's <parent> or <child>; "" (and a problem) if missing or unknown.
  std::string ReadJointLink(const XMLElement* e, const char* which, const std::string& field) {
    const std::string f = field + "/" + which;
    const XMLElement* x = e->FirstChildElement(which);
    const char* link = x ? x->Attribute("link") : nullptr;
    if (!x || !link) {
      Fail(x ? x : e, f, x ? "missing attribute 'link'" : std::string("missing <") + which + ">");
      return "";
    }
    if (!Find(link)) {
      Fail(x, f, "link '" + std::string(link) + "' is not defined");
      return "";
    }
    return link;
  }

  // Checks that the joints make one tree, and that every moving link has mass.
  void CheckTree(const XMLElement* robot) {
    std::map<std::string, std::string> parent;  // link -> parent link
    for (const auto& [child, j] : parent_joint_) {
      if (!model_.joints[j].parent.empty()) parent[child] = model_.joints[j].parent;
    }
    std::set<std::string> done;
    for (const Link& link : model_.links) {
      std::vector<std::string> path;
      std::set<std::string> on_path;
      for (std::string cur = link.name; !done.count(cur);) {
        if (on_path.count(cur)) {
          const auto seen = std::find(path.begin(), path.end(), cur);  // once, for the message
          // path[k + 1] is the parent of path[k]; name the ring from parent to child.
          std::string ring = cur;
          for (auto k = path.size() - 1; k > static_cast<std::size_t>(seen - path.begin()); --k) {
            ring += " -> " + path[k];
          }
          const Joint& j = model_.joints[parent_joint_.at(cur)];
          Fail(j.line, "joint[" + j.name + "]", "the joints form a cycle: " + ring + " -> " + cur);
          break;
        }
        path.push_back(cur);
        on_path.insert(cur);
        const auto up = parent.find(cur);
        if (up == parent.end()) break;
        cur = up->second;
      }
      done.insert(path.begin(), path.end());
    }
    for (const Link& link : model_.links) {
      if (parent_joint_.count(link.name)) continue;
      if (model_.root_link.empty()) {
        model_.root_link = link.name;
        continue;
      }
      Fail(link.line, "link[" + link.name + "]",
           "a second root link: no joint has it as child (the first root is '" + model_.root_link + "', line " +
               std::to_string(Find(model_.root_link)->line) + ")");
    }
    if (model_.root_link.empty() && !model_.links.empty() && errors_.empty()) {
      Fail(robot, "robot", "no root link: every link is a joint's child");
    }
    for (const Joint& j : model_.joints) {
      const Link* child = Find(j.child);
      if (child && j.type != Joint::Type::kFixed && !child->has_inertial) {
        Fail(child->line, "link[" + child->name + "]",
             "is moved by joint '" + j.name + "' but has no <inertial>: a moving link needs mass");
      }
    }
  }

  void ReadRobot(const XMLElement* robot) {
    const char* name = robot->Attribute("name");
    if (!name || !*name) {
      Fail(robot, "robot", "missing attribute 'name'");
    } else {
      model_.name = name;
    }
    if (const char* v = robot->Attribute("version"); v && std::string(v) != "1.0") {
      Fail(robot, "robot", std::string("version='") + v + "': only URDF 1.0 is supported");
    }
    for (const XMLElement* m = robot->FirstChildElement("material"); m; m = m->NextSiblingElement("material")) {
      const char* mname = m->Attribute("name");
      if (!mname || !*mname) {
        Fail(m, "material", "missing attribute 'name'");
        continue;
      }
      const std::string f = "material[" + std::string(mname) + "]";
      const MaterialDef d = ReadMaterialBody(m, f);
      if (!d.defined) Fail(m, f, "has neither <color> nor <texture>");
      const auto [it, fresh] = materials_.emplace(mname, d);
      if (!fresh) Fail(m, f, "duplicate material name (first defined at line " + std::to_string(it->second.line) + ")");
    }
    for (const XMLElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) ReadLink(l);
    if (model_.links.empty() && errors_.empty()) Fail(robot, "robot", "has no <link>");
    for (const XMLElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) ReadJoint(j);
    CheckTree(robot);
  }

  // Hands the checked file to urdfdom as well: it must read the same tree. Its
  // console messages are kept for the error, never printed.
  void CrossCheck(const std::string& text) {
    urdf::ModelInterfaceSharedPtr parsed;
    std::string said;
    try {
      parsed = ParseQuietly(text, said);
    } catch (const std::exception& ex) {
      Fail(0, "robot", std::string("urdfdom could not read the file: ") + ex.what());
      return;
    }
    if (!parsed) {
      Fail(0, "robot", "urdfdom could not read the file" + (said.empty() ? std::string() : ": " + said));
    } else if (parsed->links_.size() != model_.links.size() || parsed->joints_.size() != model_.joints.size() ||
               !parsed->getRoot() || parsed->getRoot()->name != model_.root_link) {
      Fail(0, "robot", "urdfdom reads a different tree from this file (root '" +
                           (parsed->getRoot() ? parsed->getRoot()->name : std::string()) + "')");
    }
  }

  const Link* Find(const std::string& name) const {
    const auto it = link_index_.find(name);
    return it == link_index_.end() ? nullptr : &model_.links[it->second];
  }

  std::string file_;
  fs::path dir_;
  const UrdfOptions& options_;
  RobotModel model_;
  std::map<std::string, MaterialDef> materials_;
  std::map<std::string, std::size_t> parent_joint_;  // child link -> index of its joint
  std::map<std::string, std::size_t> link_index_;    // link name -> index in model_.links
  std::map<std::string, int> joint_line_;            // joint name -> line of its first definition
  Diagnostics errors_;
};

}  // namespace

const Link* RobotModel::FindLink(const std::string& link) const {
  for (const Link& l : links) {
    if (l.name == link) return &l;
  }
  return nullptr;
}

const Joint* RobotModel::FindJoint(const std::string& joint) const {
  for (const Joint& j : joints) {
    if (j.name == joint) return &j;
  }
  return nullptr;
}

const Joint* RobotModel::ParentJoint(const std::string& link) const {
  for (const Joint& j : joints) {
    if (j.child == link) return &j;
  }
  return nullptr;
}

Eigen::Isometry3d RobotModel::X_RootLink(const std::string& link) const {
  if (!FindLink(link)) throw std::out_of_range("robot '" + name + "' has no link '" + link + "'");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::string cur = link;
  for (std::size_t n = 0; n <= joints.size(); ++n) {
    const Joint* j = ParentJoint(cur);
    if (!j) return X;
    X = j->X_PC * X;
    cur = j->parent;
  }
  throw std::logic_error("the joints of robot '" + name + "' form a cycle");
}

std::map<std::string, Eigen::Isometry3d> RobotModel::LinkPoses() const {
  std::map<std::string, std::vector<const Joint*>> below;
  for (const Joint& j : joints) below[j.parent].push_back(&j);
  std::map<std::string, Eigen::Isometry3d> X;
  if (root_link.empty()) return X;
  std::vector<std::string> todo = {root_link};
  X[root_link] = Eigen::Isometry3d::Identity();
  while (!todo.empty()) {
    const std::string link = std::move(todo.back());
    todo.pop_back();
    const auto kids = below.find(link);
    if (kids == below.end()) continue;
    for (const Joint* j : kids->second) {
      if (!X.emplace(j->child, X.at(link) * j->X_PC).second) continue;  // (a cycle: not in a validated model)
      todo.push_back(j->child);
    }
  }
  return X;
}

UrdfOptions DefaultUrdfOptions(const std::string& path) {
  UrdfOptions options;
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  options.package_paths.push_back(dir.parent_path().string());
  for (const std::string& d : ModelSearchPath()) options.package_paths.push_back(d);
  return options;
}

RobotModel LoadRobotModel(const std::string& path, const UrdfOptions& options) {
  RobotModel model = Reader(path, options).Read(ReadInputFile(path));
  model.file = path;
  return model;
}

}  // namespace formica::physics
