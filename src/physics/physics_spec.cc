#include "physics/physics_spec.h"

#include <algorithm>
#include <cmath>

#include "core/diagnostics.h"
#include "core/world_spec.h"
#include "physics/physics_keys.h"
#include "physics/physics_spec_rules.h"

namespace formica::physics {

namespace {

std::string Fmt(double v) { return FormatDouble(v); }

// Whether the read refused the key (a rule joining it with others then has no value to judge).
bool Refused(const Diagnostics& problems, const std::string& key) {
  return std::any_of(problems.errors().begin(), problems.errors().end(),
                     [&](const ConfigError& e) { return e.field() == key; });
}

// The rules between keys that each read well on their own, blamed on the key that breaks them.
void CheckKeyPairs(const ConfigNode& root, const PhysicsSpec& s, Diagnostics& problems) {
  const auto at = [&](const std::string& key) { return PhysicsSchema::At(root, key); };
  const bool collection_known = !Refused(problems, "robot.collection");
  problems.Try([&] {
    if (auto n = at("robot.old_tags"); n && collection_known && s.pass_over_old_tags && s.collection != Collection::kRead) {
      n->Fail("passing over tags read before needs robot.collection: read (a gripped tag leaves the floor)");
    }
  });
  problems.Try([&] {
    if (auto n = at("robot.drop_radius_m");
        n && collection_known && s.drop_radius_m > 0 && s.collection == Collection::kGrip) {
      n->Fail("a drop point needs robot.collection: read (a gripped tag is let go in the nest; got " +
              Fmt(s.drop_radius_m) + " m)");
    }
  });
  problems.Try([&] {
    // Only the camera detector has an image whose edge can cut a tag.
    if (auto n = at("sensing.camera.whole_tags"); n && s.camera_whole_tags && s.detector != Detector::kCamera &&
                                                  !Refused(problems, "sensing.detector")) {
      n->Fail("applies only with sensing.detector: camera");
    }
  });
  problems.Try([&] {
    if (auto physics = at("physics"); physics && physics->IsMap() && s.tag.margin_m >= 0.5 * s.tag.thickness_m) {
      physics->Fail("physics.tag.margin_m (" + Fmt(s.tag.margin_m) + ") must be below half the tag's thickness (" +
                    Fmt(0.5 * s.tag.thickness_m) + ")");
    }
  });
}

}  // namespace

const PhysicsSchema& PhysicsKeySchema() {
  static const PhysicsSchema schema = [] {
    PhysicsSchema s;
    DeclareSimulationKeys(s);  // physics.profile first: the keys after it override its defaults
    DeclareRobotModelKeys(s);
    DeclareExecutiveKeys(s);
    DeclareMotorKeys(s);
    DeclareDetectorKeys(s);
    DeclareLocaliserKeys(s);
    DeclareCameraKeys(s);
    DeclareFootprintKeys(s);
    DeclareEncoderKeys(s);
    DeclareCompassKeys(s);
    DeclareNestFixKeys(s);
    DeclareRangeKeys(s);
    DeclareRenderKeys(s);
    return s;
  }();
  return schema;
}

void ApplyProfile(PhysicsSpec& s) {
  if (s.profile != PhysicsProfile::kFast) return;
  s.wheels = WheelModel::kSurface;
  s.robot_floor = RobotFloor::kPlane;
  s.time_step_s = 1.0 / 30.0;
}

double PhysicsSpec::camera_vfov_rad() const {
  return 2 * std::atan(std::tan(0.5 * camera_hfov_rad) * camera_height / camera_width);
}

std::vector<KeyDoc> PhysicsKeys() { return PhysicsKeySchema().Docs(); }

PhysicsSpec ReadPhysicsSpec(const ConfigNode& root) {
  PhysicsSpec s;
  Diagnostics problems;
  if (!root.Find("robot")) problems.Add(root.Error("robot: missing required section (robot.model names the URDF)"));
  PhysicsKeySchema().Read(root, s, problems);
  CheckKeyPairs(root, s, problems);
  // Rates that must divide (once each rate is valid): the control period into time
  // steps, and (camera detector) the control rate into camera frames. Each is blamed
  // on a key the file gives, the one of the pair it sets, so a default never points at
  // a section the file does not have.
  if (problems.empty()) CheckJointRules(root, s, problems);
  problems.ThrowIfAny();
  return s;
}

}  // namespace formica::physics

namespace formica::physics {

std::string LocationOf(const ConfigNode& root, const std::string& dotted) {
  // Recursive: a ConfigNode is never assigned (assigning a YAML::Node writes into its tree).
  if (!root.IsMap()) return root.Location();
  const std::size_t dot = dotted.find('.');
  const auto next = root.Find(dotted.substr(0, dot));
  if (!next) return root.path().empty() ? root.file() : root.Location();
  return dot == std::string::npos ? next->Location() : LocationOf(*next, dotted.substr(dot + 1));
}

void CheckTimeBase(const WorldSpec& world, const PhysicsSpec& s) {
  Diagnostics problems;
  const double steps = 1.0 / (s.control_rate_hz * s.time_step_s);
  // (That the control period is a whole number of steps, and the camera's of control
  // periods, ReadPhysicsSpec has checked, blaming the key the file sets.)
  const double periods = world.duration_s * s.control_rate_hz;
  if (std::fabs(periods - std::round(periods)) > 1e-6) {
    problems.Add(world.duration_location, world.duration_key,
                 "must be a whole number of control periods of " + Fmt(1.0 / s.control_rate_hz) + " s (got " +
                     Fmt(periods) + ")");
  } else if (std::round(periods) < 1) {
    problems.Add(world.duration_location, world.duration_key,
                 "must last at least one control period of " + Fmt(1.0 / s.control_rate_hz) + " s (got " +
                     Fmt(world.duration_s) + " s)");
  } else if (std::round(periods) * std::round(steps) > kMaxPhysicsSteps) {
    problems.Add(world.duration_location, world.duration_key,
                          Fmt(world.duration_s) + " s is " + Fmt(std::round(periods) * std::round(steps)) +
                     " physics steps of " + Fmt(s.time_step_s) + " s; at most " + Fmt(kMaxPhysicsSteps) +
                     " steps per evaluation");
  }
  problems.ThrowIfAny();
}

}  // namespace formica::physics
