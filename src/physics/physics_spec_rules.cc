// The physics keys' rules that join several keys (see physics_spec_rules.h).
#include "physics/physics_spec_rules.h"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "core/config.h"
#include "core/diagnostics.h"

namespace formica::physics {

namespace {
// The node of `section`.`key` ("camera.rate_hz": one level down), if the file gives it.
// (No node is assigned to another: a ConfigNode holds a YAML::Node, whose assignment
// writes into the tree it refers to.)
std::optional<ConfigNode> FindKey(const ConfigNode& root, const std::string& section, const std::string& key) {
  const auto n = root.Find(section);
  if (!n || !n->IsMap()) return std::nullopt;
  const auto dot = key.find('.');
  if (dot == std::string::npos) return n->Find(key);
  const auto sub = n->Find(key.substr(0, dot));
  if (!sub || !sub->IsMap()) return std::nullopt;
  return sub->Find(key.substr(dot + 1));
}

// See ReadPhysicsSpec: a ratio of rates that must be a whole number >= 1.
void CheckRates(const ConfigNode& root, const PhysicsSpec& s, Diagnostics& problems) {
  const auto whole = [](double r) { return std::fabs(r - std::round(r)) <= 1e-6 && std::round(r) >= 1; };
  const auto control = FindKey(root, "robot", "control_rate_hz");
  const auto step = FindKey(root, "physics", "time_step_s");
  const auto camera = FindKey(root, "sensing", "camera.rate_hz");
  const std::string control_text = "robot.control_rate_hz (" + FormatDouble(s.control_rate_hz) + " Hz" + (control ? "" : ", the default") + ")";
  const double steps = 1.0 / (s.control_rate_hz * s.time_step_s);
  if (!whole(steps)) {
    const ConfigNode& at = control ? *control : step ? *step : root;
    problems.Add(ConfigError(at.Location(), control ? "robot.control_rate_hz" : "physics.time_step_s",
                             "the control period of " + control_text + " must be a whole number of physics.time_step_s (" +
                                 FormatDouble(s.time_step_s) + " s" + (step ? "" : s.profile == PhysicsProfile::kFast ? ", physics.profile fast's" : ", the default") + ") steps (got " + FormatDouble(steps) + ")"));
  }
  if (s.detector == Detector::kCamera && !whole(s.control_rate_hz / s.camera_rate_hz)) {
    const ConfigNode& at = camera ? *camera : control ? *control : root;
    problems.Add(ConfigError(at.Location(), camera || !control ? "sensing.camera.rate_hz" : "robot.control_rate_hz",
                             "sensing.camera.rate_hz (" + FormatDouble(s.camera_rate_hz) + " Hz" + (camera ? "" : ", the default") +
                                 ") must divide " + control_text + " into whole periods"));
  }
}
// See ReadPhysicsSpec: the tag detector decimates the image to 1 + (side - 1) / decimate
// pixels and cannot work on fewer than 4 (apriltag reads past the image below 3: a crash).
void CheckCameraSize(const ConfigNode& root, const PhysicsSpec& s, Diagnostics& problems) {
  if (s.detector != Detector::kCamera) return;
  const int least = static_cast<int>(std::ceil(4 * s.camera_decimate));
  for (auto [key, v] : {std::pair{"width", s.camera_width}, std::pair{"height", s.camera_height}}) {
    if (v >= least) continue;
    const auto at = FindKey(root, "sensing", std::string("camera.") + key);
    const auto decimate = FindKey(root, "sensing", "camera.decimate");
    problems.Add(ConfigError((at ? *at : decimate ? *decimate : root).Location(),
                             at || !decimate ? std::string("sensing.camera.") + key : "sensing.camera.decimate",
                             "a " + std::to_string(v) + " px " + key + " is too small for the tag detector at decimate " +
                                 FormatDouble(s.camera_decimate) + ": it needs at least " + std::to_string(least) +
                                 " px (4 x the decimation)"));
  }
}

// See ReadPhysicsSpec: sensor settings that each pass their range but cannot work.
void CheckSensors(const ConfigNode& root, const PhysicsSpec& s, Diagnostics& problems) {
  if (s.encoder_ticks_per_rev > 0 && s.encoder_ticks_per_rev < 1) {
    const auto at = FindKey(root, "sensing", "encoder.ticks_per_rev");
    problems.Add(ConfigError((at ? *at : root).Location(), "sensing.encoder.ticks_per_rev",
                             "an encoder counts whole ticks: 0 (exact) or at least 1 per revolution (got " +
                                 FormatDouble(s.encoder_ticks_per_rev) + ")"));
  }
  if (s.avoid_distance_m >= s.range_max_m) {
    // Blamed on the key an override set, else the avoidance distance if the file gives it.
    const auto avoid = FindKey(root, "sensing", "range.avoid_distance_m");
    const auto max = FindKey(root, "sensing", "range.max_m");
    const auto set = [](const std::optional<ConfigNode>& n) { return n && n->Location().rfind("--set", 0) == 0; };
    const bool blame_max = set(max) || (!set(avoid) && !avoid && max);
    problems.Add(ConfigError((blame_max ? *max : avoid ? *avoid : root).Location(),
                             blame_max ? "sensing.range.max_m" : "sensing.range.avoid_distance_m",
                             "sensing.range.avoid_distance_m (" + FormatDouble(s.avoid_distance_m) + " m) must be below sensing.range.max_m (" +
                                 FormatDouble(s.range_max_m) + " m): a ray with no echo reads max_m, so every robot would turn from an obstacle that is not there"));
  }
}

}  // namespace

void CheckJointRules(const ConfigNode& root, const PhysicsSpec& s, Diagnostics& problems) {
  if (problems.empty()) CheckRates(root, s, problems);
  if (problems.empty()) CheckCameraSize(root, s, problems);
  if (problems.empty()) CheckSensors(root, s, problems);
}

}  // namespace formica::physics
