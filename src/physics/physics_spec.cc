#include "physics/physics_spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <numbers>
#include <utility>

#include "core/data_dir.h"
#include "core/diagnostics.h"
#include "core/world_spec.h"
#include "physics/physics_spec_rules.h"

namespace formica::physics {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// One numeric key: where it lives, its range, and how it maps to the spec.
struct NumberKey {
  const char* section;
  const char* key;
  const char* unit;
  double lo, hi;       // accepted closed range [lo, hi] unless open_lo
  bool open_lo;        // lo itself is refused (e.g. > 0)
  double scale;        // file value * scale = spec value (degrees -> radians)
  double PhysicsSpec::*field;
  const char* description;
};

const std::vector<NumberKey>& NumberKeys() {
  static const std::vector<NumberKey> keys = {
      {"physics", "time_step_s", "s", kMinTimeStepS, kMaxTimeStepS, false, 1, &PhysicsSpec::time_step_s, "fixed physics time step"},
      {"physics", "joint_erp", "", 0, 1, true, 1, &PhysicsSpec::joint_erp, "share of a joint's error corrected per step"},
      {"physics", "contact_erp", "", 0, 1, true, 1, &PhysicsSpec::contact_erp, "share of a contact's penetration corrected per step"},
      {"physics", "gravity_m_s2", "m/s^2", 0, 100, true, 1, &PhysicsSpec::gravity_m_s2, "gravity"},
      {"physics", "nest_radius_m", "m", 0, 100, true, 1, &PhysicsSpec::nest_radius_m, "radius of the nest disc at the nest cell's centre"},
      {"physics", "fence_height_m", "m", 0.01, 10, false, 1, &PhysicsSpec::fence_height_m, "height of the arena fence"},
      {"physics", "floor_friction", "", 0, 10, false, 1, &PhysicsSpec::floor_friction, "Coulomb friction of the floor"},
      {"physics", "tag.size_m", "m", 0.01, 1, false, 1, nullptr, "side of a square tag"},
      {"physics", "tag.thickness_m", "m", 0.001, 0.1, false, 1, nullptr, "thickness of a tag"},
      {"physics", "tag.mass_kg", "kg", kMinMassKg, 10, false, 1, nullptr, "mass of a tag"},
      {"physics", "tag.friction", "", 0, 10, false, 1, nullptr, "Coulomb friction of a tag"},
      {"physics", "tag.margin_m", "m", 0, 0.01, true, 1, nullptr, "Bullet collision margin of a tag (inside the box)"},
      {"robot", "wheel_friction", "", 0, 10, true, 1, &PhysicsSpec::wheel_friction, "Coulomb friction of the wheels"},
      {"robot", "body_friction", "", 0, 10, false, 1, &PhysicsSpec::body_friction, "friction of the chassis and its passive caster"},
      {"robot", "travel_speed_m_s", "m/s", 1e-3, 10, false, 1, &PhysicsSpec::travel_speed_m_s, "speed on trips out and back"},
      {"robot", "search_speed_m_s", "m/s", 1e-3, 10, false, 1, &PhysicsSpec::search_speed_m_s, "speed of search steps"},
      {"robot", "turn_speed_rad_s", "rad/s", 1e-3, 50, false, 1, &PhysicsSpec::turn_speed_rad_s, "rate of turns in place"},
      {"robot", "gripper_reach_m", "m", 0, 1, true, 1, &PhysicsSpec::gripper_reach_m, "greatest distance from the carry point to a tag it can take"},
      {"robot", "drop_radius_m", "m", 0, kMaxArenaM, false, 1, &PhysicsSpec::drop_radius_m, "a returning robot reports at the point this far from the nest centre on its line to the nest (0: on entering the nest); needs robot.collection: read"},
      {"robot", "sweep.step_deg", "deg", 0, 90, true, kDeg, &PhysicsSpec::sweep_step_rad, "turn between two stops of the neighbour count's sweep (robot.sweep.steps > 0); each turn goes the same way (CCW)"},
      {"robot", "control_rate_hz", "Hz", 0.1, 1000, false, 1, &PhysicsSpec::control_rate_hz, "rate of the controller and the sensors"},
      {"robot", "approach_timeout_s", "s", 0, kMaxDurationS, true, 1, &PhysicsSpec::approach_timeout_s, "time allowed to reach a seen tag"},
      {"robot", "beacon_range_m", "m", 0, kMaxArenaM, false, 1, &PhysicsSpec::beacon_range_m, "range of the nest beacon a returning robot homes on"},
      {"robot", "heading_gain", "1/s", 0, 100, true, 1, &PhysicsSpec::heading_gain, "turn rate per radian of heading error while driving"},
      {"robot", "turn_tolerance_deg", "deg", 0.01, 180, false, kDeg, &PhysicsSpec::turn_tolerance_rad, "a turn in place ends when the heading estimate is within this of the wanted heading"},
      {"robot", "search_step_m", "m", 0.005, 10, false, 1, &PhysicsSpec::search_step_m, "length of one search step (default: the cell size)"},
      {"robot", "motor.speed_sd", "", 0, 0.5, false, 1, &PhysicsSpec::motor_speed_sd, "sd of each robot's true over commanded speed, drawn once (relative)"},
      {"robot", "motor.imbalance_sd", "", 0, 0.5, false, 1, &PhysicsSpec::motor_imbalance_sd, "sd of each robot's right-left speed difference over their mean, drawn once: a straight drive curves"},
      {"robot", "motor.sag_per_h", "1/h", 0, 0.9, false, 1, &PhysicsSpec::motor_sag_per_h, "battery sag: share of the speed lost per hour, linear in time"},
      {"robot", "motor.turn_efficiency", "", 0.05, 1, false, 1, &PhysicsSpec::motor_turn_efficiency, "tread slip: share of the commanded turn (half the sides' difference) each side achieves"},
      {"robot", "motor.turn_sd", "", 0, 0.5, false, 1, &PhysicsSpec::motor_turn_sd, "relative sd of each side's turn efficiency, drawn afresh for every turn in place"},
      {"sensing", "camera.hfov_deg", "deg", 1, 170, false, kDeg, &PhysicsSpec::camera_hfov_rad, "horizontal field of view of the down camera"},
      {"sensing", "camera.rate_hz", "Hz", 0.1, 1000, false, 1, &PhysicsSpec::camera_rate_hz, "camera frames per second (camera detector); must divide robot.control_rate_hz"},
      {"sensing", "camera.decimate", "", 1, 8, false, 1, &PhysicsSpec::camera_decimate, "the tag detector's quad decimation (1 finds smaller tags, 2 is faster)"},
      {"sensing", "camera.noise_sigma", "grey levels", 0, 255, false, 1, &PhysicsSpec::camera_noise_sigma, "sd of Gaussian noise added to each pixel of each frame"},
      {"sensing", "camera.exposure_s", "s", 0, 0.5, false, 1, &PhysicsSpec::camera_exposure_s, "exposure time, ending at the frame's instant: the frame is blurred along the floor's image motion from the robot's true velocity (0: no blur)"},
      {"sensing", "camera.defocus_px", "px", 0, 20, false, 1, &PhysicsSpec::camera_defocus_px, "defocus: the lens's Gaussian point spread (its sd) where tags lie in the image (0: sharp)"},
      {"sensing", "camera.shot_sigma", "grey levels", 0, 255, false, 1, &PhysicsSpec::camera_shot_sigma, "shot noise: sd at white (255), growing as the square root of the grey level, with camera.noise_sigma added in quadrature"},
      {"sensing", "camera.light_amplitude", "", 0, 1, false, 1, &PhysicsSpec::camera_light_amplitude, "sd of the relative gain of a smooth seeded brightness field over the floor (light falloff, exposure and gain; 0: uniform)"},
      {"sensing", "camera.light_scale_m", "m", 0.01, 1000, false, 1, &PhysicsSpec::camera_light_scale_m, "length scale of the brightness field"},
      {"sensing", "footprint.miss_rate", "probability", 0, 1, false, 1, &PhysicsSpec::footprint_miss_rate, "chance to miss a tag each time it enters the footprint, in [0, 1)"},
      {"sensing", "encoder.ticks_per_rev", "", 0, 1e9, false, 1, &PhysicsSpec::encoder_ticks_per_rev, "encoder resolution (0: exact)"},
      {"sensing", "encoder.slip_sigma", "", 0, 1, false, 1, &PhysicsSpec::encoder_slip_sigma, "relative sd of each wheel's measured distance per update"},
      {"sensing", "compass.sigma_deg", "deg", 0, 180, false, kDeg, &PhysicsSpec::compass_sigma_rad, "compass white noise per reading"},
      {"sensing", "compass.bias_sigma_deg", "deg", 0, 180, false, kDeg, &PhysicsSpec::compass_bias_sigma_rad, "sd of each robot's constant compass bias"},
      {"sensing", "compass.deviation1_sd_deg", "deg", 0, 45, false, kDeg, &PhysicsSpec::compass_deviation1_sd_rad, "sd of each robot's one-cycle deviation amplitude a1 (a1 sin(h + phi1), phase uniform)"},
      {"sensing", "compass.deviation2_sd_deg", "deg", 0, 45, false, kDeg, &PhysicsSpec::compass_deviation2_sd_rad, "sd of each robot's two-cycle deviation amplitude a2 (a2 sin(2h + phi2), phase uniform)"},
      {"sensing", "compass.resolution_deg", "deg", 0, 10, false, kDeg, &PhysicsSpec::compass_resolution_rad, "the reading's resolution (0: exact)"},
      {"sensing", "nest_fix.range_sigma_m", "m", 0, 1, false, 1, &PhysicsSpec::nest_fix_range_sigma_m, "light_range: sd of the ultrasonic range to the nest"},
      {"sensing", "nest_fix.range_max_m", "m", 0, 10, true, 1, &PhysicsSpec::nest_fix_range_max_m, "light_range: the ultrasound's range; beyond it the estimate is kept"},
      {"sensing", "nest_fix.bearing_sigma_deg", "deg", 0, 45, false, kDeg, &PhysicsSpec::nest_fix_bearing_sigma_rad, "light_range: sd of the nest light's bearing off the robot's axis"},
      {"sensing", "range.max_m", "m", 0, 10, true, 1, &PhysicsSpec::range_max_m, "range of the obstacle sensor's rays"},
      {"sensing", "range.sigma_m", "m", 0, 1, false, 1, &PhysicsSpec::range_sigma_m, "sd of each range reading"},
      {"sensing", "range.fov_deg", "deg", 0, 180, false, kDeg, &PhysicsSpec::range_fov_rad, "angle between the outer rays (3 rays)"},
      {"sensing", "range.avoid_distance_m", "m", 0, 10, true, 1, &PhysicsSpec::avoid_distance_m, "a robot turns away from an obstacle nearer than this"},
      {"render", "floor_tile_m", "m", 0.01, 1000, false, 1, &PhysicsSpec::floor_tile_m, "floor length one copy of the floor texture covers"},
  };
  return keys;
}

double* TagField(PhysicsSpec& s, const std::string& key) {
  if (key == "tag.size_m") return &s.tag.size_m;
  if (key == "tag.thickness_m") return &s.tag.thickness_m;
  if (key == "tag.mass_kg") return &s.tag.mass_kg;
  if (key == "tag.friction") return &s.tag.friction;
  if (key == "tag.margin_m") return &s.tag.margin_m;
  return nullptr;
}

std::string Fmt(double v) { return FormatDouble(v); }

}  // namespace

double PhysicsSpec::camera_vfov_rad() const {
  return 2 * std::atan(std::tan(0.5 * camera_hfov_rad) * camera_height / camera_width);
}

std::vector<KeyDoc> PhysicsKeys() {
  std::vector<KeyDoc> docs;
  const PhysicsSpec d;
  for (const NumberKey& k : NumberKeys()) {
    PhysicsSpec tmp;
    const double* f = k.field ? &(tmp.*(k.field)) : TagField(tmp, k.key);
    docs.push_back({std::string(k.section) + "." + k.key, "number", k.unit, Fmt(*f / k.scale), k.description});
  }
  for (KeyDoc& k : docs) {
    if (k.name == "robot.search_step_m") k.fallback = "the cell size";
  }
  docs.push_back({"physics.profile", "string", "", "reference", "the simulation's defaults: reference (physics.wheels: hinged, physics.robot_floor: box, physics.time_step_s: 1/60) or fast (surface, plane, 1/30: 4-5x faster, paired fidelity in docs/physics-world.md); keys given beside it override it"});
  docs.push_back({"physics.solver_iterations", "integer", "", "10", "sequential-impulse solver iterations"});
  docs.push_back({"physics.wheels", "string", "", "hinged", "hinged: each driven wheel a rigid body on a motorised hinge (the reference); surface: the wheels are part of the chassis' rigid body and each wheel's floor contact drives it at the wheel's surface speed, slipping beyond its friction"});
  docs.push_back({"physics.robot_floor", "string", "", "box", "what the robots' wheels and casters meet: box (the floor's box, the reference) or plane (a plane at the box's top, a cheaper contact; tags keep the box)"});
  docs.push_back({"robot.model", "string", "", "required", "the robot's URDF, relative to the world file"});
  docs.push_back({"robot.left_wheel_joint", "string", "", d.left_wheel_joint, "the left driven wheel's continuous joint"});
  docs.push_back({"robot.right_wheel_joint", "string", "", d.right_wheel_joint, "the right driven wheel's continuous joint"});
  docs.push_back({"robot.camera_link", "string", "", d.camera_link, "the down camera's link (+x is the optical axis)"});
  docs.push_back({"robot.carry_link", "string", "", d.carry_link, "where a carried tag is held"});
  docs.push_back({"robot.collection", "string", "", "grip", "grip: the gripper takes a found tag to the nest, where it counts; read: a tag the detector reports is read where it lies, counted at its first read by anyone, and stays on the floor"});
  docs.push_back({"robot.old_tags", "string", "", "decode", "with robot.collection: read, what a searching robot's detector does with tags read before: decode (as the lab's robots did; the server answers 'old', the search goes on, and they count in the search's detection figures) or pass_over (not decoded, nor counted: the controller is told the same, so every result is identical but the search's detection figures, which then count unread tags only, and the frame and decode counts; for a GA, the same fitness for less work)"});
  docs.push_back({"robot.search_after_avoid", "string", "", "resume", "resume: once an avoidance turn has cleared the way, a searching robot steers back to its search heading; adopt: it searches on along the heading the turn left it with"});
  docs.push_back({"robot.obstacles_past_goal", "string", "", "avoid", "avoid: any obstacle nearer than sensing.range.avoid_distance_m is turned from; ignore: not one farther than the travel goal or the search step's end (by the estimate)"});
  docs.push_back({"robot.sweep.steps", "integer", "", "0", "the neighbour count's sweep: this many turns of robot.sweep.step_deg, the detector looking at each stop (0: one continuous turn)"});
  docs.push_back({"sensing.detector", "string", "", "footprint", "footprint: a tag whose centre lies in the camera's ground footprint is seen; camera: the rendered image goes through the tag detector and only a decoded tag is seen"});
  docs.push_back({"sensing.camera.gating", "boolean", "", "true", "skip rendering and detection of frames in which no tag can be in view, or no tag not already sensed in its pass (results are identical but for the frame and decode counts)"});
  docs.push_back({"sensing.camera.whole_tags", "boolean", "", "false", "decode a tag only when its black square lies wholly inside the image: frames with no such tag are skipped and the decoder reads only those tags' pixels (false: a decode of a tag the image's edge cuts counts too, the reference)"});
  docs.push_back({"sensing.localisation", "string", "", "odometry", "odometry (wheels + compass, reset at the nest), dead_reckoning (commanded speed x drive time along the compass, no encoders) or perfect"});
  docs.push_back({"sensing.nest_fix.method", "string", "", "beacon", "how the estimate is reset at the nest: beacon (the true position) or light_range (the nest light's bearing by the compass and an ultrasonic range)"});
  docs.push_back({"sensing.camera.width", "integer", "px", "160", "down camera image width"});
  docs.push_back({"sensing.camera.height", "integer", "px", "120", "down camera image height"});
  docs.push_back({"sensing.camera.light_seed", "integer", "", "1", "seed of the brightness field (one field per world)"});
  docs.push_back({"render.floor", "string", "", "plain", "plain (one colour) or textured (much costlier to render and to detect on)"});
  docs.push_back({"render.floor_texture", "string", "", "built-in", "PNG tiled over a textured floor, relative to the world file (default: a generated concrete-like texture)"});
  return docs;
}

namespace {
// Reads a key whose value names one of `choices` into `out`; any other value fails with
// "unknown WHAT 'v' (known: ...)", listing the names in the order given.
template <typename T>
void ReadChoice(const ConfigNode& n, const char* what, std::initializer_list<std::pair<const char*, T>> choices, T& out) {
  const std::string v = n.AsString();
  std::string known;
  for (const auto& [name, value] : choices) {
    if (v == name) {
      out = value;
      return;
    }
    known += (known.empty() ? "" : ", ") + std::string(name);
  }
  n.Fail("unknown " + std::string(what) + " '" + v + "' (known: " + known + ")");
}

// The robot's collection keys (robot.collection, robot.sweep.steps; robot.sweep.step_deg and
// robot.drop_radius_m are read with the numbers), that a drop point comes with reading, and
// the avoidance's two choices (robot.search_after_avoid, robot.obstacles_past_goal), and
// what a search does with tags read before (robot.old_tags, which needs reading).
void ReadCollection(const ConfigNode& robot, PhysicsSpec& s, Diagnostics& problems) {
  bool known = true;
  problems.Try([&] {
    if (auto n = robot.Find("collection")) {
      known = false;
      ReadChoice(*n, "collection", {std::pair{"grip", Collection::kGrip}, std::pair{"read", Collection::kRead}},
                 s.collection);
      known = true;
    }
  });
  problems.Try([&] {
    if (auto n = robot.Find("old_tags")) {
      ReadChoice(*n, "old_tags", {std::pair{"decode", false}, std::pair{"pass_over", true}}, s.pass_over_old_tags);
      if (known && s.pass_over_old_tags && s.collection != Collection::kRead) {
        n->Fail("passing over tags read before needs robot.collection: read (a gripped tag leaves the floor)");
      }
    }
  });
  problems.Try([&] {
    if (auto n = robot.Find("search_after_avoid")) {
      ReadChoice(*n, "search_after_avoid",
                 {std::pair{"resume", SearchAfterAvoid::kResume}, std::pair{"adopt", SearchAfterAvoid::kAdopt}},
                 s.search_after_avoid);
    }
  });
  problems.Try([&] {
    if (auto n = robot.Find("obstacles_past_goal")) {
      ReadChoice(*n, "obstacles_past_goal", {std::pair{"avoid", false}, std::pair{"ignore", true}},
                 s.ignore_obstacles_past_goal);
    }
  });
  problems.Try([&] {
    auto sweep = robot.Find("sweep");
    if (!sweep) return;
    sweep->RequireMap();
    if (auto n = sweep->Find("steps")) {
      const long long v = n->AsInt();
      if (v < 0 || v > 3600) n->Fail("must be in [0, 3600] (got " + std::to_string(v) + ")");
      s.sweep_steps = static_cast<int>(v);
    }
  });
  problems.Try([&] {
    auto n = robot.Find("drop_radius_m");
    if (n && known && s.drop_radius_m > 0 && s.collection == Collection::kGrip) {
      n->Fail("a drop point needs robot.collection: read (a gripped tag is let go in the nest; got " +
              Fmt(s.drop_radius_m) + " m)");
    }
  });
}

}  // namespace

PhysicsSpec ReadPhysicsSpec(const ConfigNode& root) {
  PhysicsSpec s;
  Diagnostics problems;
  auto attempt = [&](const std::function<void()>& f) { problems.Try(f); };

  // The grid's measured error model has no meaning here: a physics world's errors emerge.
  if (auto er = root.Find("errors"); er && er->IsMap()) {
    for (const char* key : {"localisation", "travel", "neighbour_miss_rate"}) {
      attempt([&] {
        if (auto n = er->Find(key)) {
          n->Fail(std::string("errors.") + key + " is the grid's measured error model; the physics engine's "
                  "errors emerge from its sensors (docs/iant-world.md)");
        }
      });
    }
  }

  // The sections and their sub-mappings accept only the keys listed.
  auto keys_of = [](const std::string& section, const std::string& sub) {
    std::vector<std::string> out;
    for (const NumberKey& k : NumberKeys()) {
      if (section != k.section) continue;
      const std::string key = k.key;
      const auto dot = key.find('.');
      if (sub.empty()) {
        const std::string head = dot == std::string::npos ? key : key.substr(0, dot);
        if (std::find(out.begin(), out.end(), head) == out.end()) out.push_back(head);
      } else if (dot != std::string::npos && key.substr(0, dot) == sub) {
        out.push_back(key.substr(dot + 1));
      }
    }
    return out;
  };
  std::optional<ConfigNode> sections[4] = {root.Find("physics"), root.Find("robot"), root.Find("sensing"),
                                           root.Find("render")};
  const char* names[4] = {"physics", "robot", "sensing", "render"};
  for (int i = 0; i < 4; ++i) {
    if (!sections[i]) continue;
    attempt([&] {
      sections[i]->RequireMap();
      std::vector<std::string> allowed = keys_of(names[i], "");
      if (i == 0) {
        allowed.push_back("profile");
        allowed.push_back("solver_iterations");
        allowed.push_back("robot_floor");
        allowed.push_back("wheels");
      }
      if (i == 1) {
        for (const char* k : {"model", "left_wheel_joint", "right_wheel_joint", "camera_link", "carry_link"}) {
          allowed.push_back(k);
        }
        allowed.push_back("collection");  // (and `sweep`, from robot.sweep.step_deg)
        allowed.push_back("old_tags");
        allowed.push_back("search_after_avoid");
        allowed.push_back("obstacles_past_goal");
      }
      if (i == 2) {
        allowed.push_back("detector");
        allowed.push_back("localisation");
      }
      if (i == 3) {
        allowed.push_back("floor");
        allowed.push_back("floor_texture");
      }
      sections[i]->ExpectKeys(allowed);
      for (const std::string& key : sections[i]->Keys()) {
        const ConfigNode sub = sections[i]->Child(key);
        if (!sub.IsMap()) {
          // A sub-section written as a scalar, a list or nothing would leave all its
          // defaults in place without a word: refused.
          if (!keys_of(names[i], key).empty()) attempt([&] { sub.RequireMap(); });
          continue;
        }
        attempt([&] {
          std::vector<std::string> sub_allowed = keys_of(names[i], key);
          if (i == 1 && key == "sweep") sub_allowed.push_back("steps");
          if (i == 2 && key == "camera") {
            sub_allowed.push_back("width");
            sub_allowed.push_back("height");
            sub_allowed.push_back("gating");
            sub_allowed.push_back("whole_tags");
            sub_allowed.push_back("light_seed");
          }
          if (i == 2 && key == "nest_fix") sub_allowed.push_back("method");
          sub.ExpectKeys(sub_allowed);
        });
      }
    });
  }

  // The profile first: the keys below override its defaults.
  if (sections[0] && sections[0]->IsMap()) {
    attempt([&] {
      if (auto n = sections[0]->Find("profile")) {
        ReadChoice(*n, "profile", {std::pair{"reference", PhysicsProfile::kReference}, std::pair{"fast", PhysicsProfile::kFast}},
                   s.profile);
      }
    });
  }
  if (s.profile == PhysicsProfile::kFast) {
    s.wheels = WheelModel::kSurface;
    s.robot_floor = RobotFloor::kPlane;
    s.time_step_s = 1.0 / 30.0;
  }

  // Numbers, each range-checked.
  for (const NumberKey& k : NumberKeys()) {
    const std::string section = k.section;
    const int i = section == "physics" ? 0 : section == "robot" ? 1 : section == "sensing" ? 2 : 3;
    if (!sections[i] || !sections[i]->IsMap()) continue;
    attempt([&] {
      const std::string key = k.key;
      const auto dot = key.find('.');
      std::optional<ConfigNode> n;
      if (dot == std::string::npos) {
        n = sections[i]->Find(key);
      } else if (auto sub = sections[i]->Find(key.substr(0, dot)); sub && sub->IsMap()) {
        n = sub->Find(key.substr(dot + 1));
      }
      if (!n) return;
      const double v = n->AsDouble();
      const bool below = k.open_lo ? v <= k.lo : v < k.lo;
      bool above = v > k.hi;
      if (std::string(k.key) == "footprint.miss_rate") above = v >= 1;
      if (below || above) {
        n->Fail(std::string("must be ") + (k.open_lo ? "> " : ">= ") + Fmt(k.lo) +
                (std::isinf(k.hi) ? std::string() : std::string(" and ") + (std::string(k.key) == "footprint.miss_rate" ? "< " : "<= ") + Fmt(k.hi)) +
                " (got " + Fmt(v) + ")");
      }
      double* f = k.field ? &(s.*(k.field)) : TagField(s, key);
      *f = v * k.scale;
    });
  }

  if (sections[0] && sections[0]->IsMap()) {
    attempt([&] {
      if (auto n = sections[0]->Find("solver_iterations")) {
        const long long v = n->AsInt();
        if (v < 1 || v > 1000) n->Fail("must be in [1, 1000] (got " + std::to_string(v) + ")");
        s.solver_iterations = static_cast<int>(v);
      }
    });
    attempt([&] {
      if (auto n = sections[0]->Find("wheels")) {
        ReadChoice(*n, "wheels", {std::pair{"hinged", WheelModel::kHinged}, std::pair{"surface", WheelModel::kSurface}},
                   s.wheels);
      }
    });
    attempt([&] {
      if (auto n = sections[0]->Find("robot_floor")) {
        ReadChoice(*n, "robot_floor", {std::pair{"box", RobotFloor::kBox}, std::pair{"plane", RobotFloor::kPlane}},
                   s.robot_floor);
      }
    });
    attempt([&] {
      if (s.tag.margin_m >= 0.5 * s.tag.thickness_m) {
        sections[0]->Fail("physics.tag.margin_m (" + Fmt(s.tag.margin_m) +
                          ") must be below half the tag's thickness (" + Fmt(0.5 * s.tag.thickness_m) + ")");
      }
    });
  }

  // Robot: the model file (relative to the world file) and the names in it.
  if (!sections[1]) {
    problems.Add(root.Error("robot: missing required section (robot.model names the URDF)"));
  } else if (sections[1]->IsMap()) {
    attempt([&] {
      const ConfigNode m = sections[1]->Child("model");
      const std::string text = m.AsString();
      const std::string package = "package://";
      if (text.rfind(package, 0) == 0) {
        // package://NAME/PATH: NAME/PATH in the model search path (core/data_dir.h).
        const std::vector<std::string> path = ModelSearchPath();
        std::string tried;
        for (const std::string& d : path) {
          const std::filesystem::path p = std::filesystem::path(d) / text.substr(package.size());
          if (std::filesystem::is_regular_file(p)) {
            s.model_file = p.lexically_normal().string();
            break;
          }
          tried += (tried.empty() ? "" : ", ") + p.string();
        }
        if (s.model_file.empty()) {
          m.Fail("robot model '" + text + "' is in no folder of the model search path (FORMICA_MODEL_PATH, then the "
                 "shipped models)" + (tried.empty() ? std::string(": the path is empty") : ": tried " + tried));
        }
      } else {
        std::filesystem::path p = text;
        if (p.is_relative()) p = std::filesystem::path(root.file()).parent_path() / p;
        s.model_file = p.lexically_normal().string();
        if (!std::filesystem::is_regular_file(s.model_file)) {
          m.Fail("robot model '" + s.model_file + "' does not exist");
        }
      }
    });
    for (auto [key, field] : {std::pair{"left_wheel_joint", &s.left_wheel_joint},
                              std::pair{"right_wheel_joint", &s.right_wheel_joint},
                              std::pair{"camera_link", &s.camera_link},
                              std::pair{"carry_link", &s.carry_link}}) {
      attempt([&, key = key, field = field] { *field = sections[1]->GetString(key, *field); });
    }
    ReadCollection(*sections[1], s, problems);
  }

  if (sections[2] && sections[2]->IsMap()) {
    attempt([&] {
      if (auto n = sections[2]->Find("detector")) {
        ReadChoice(*n, "detector", {std::pair{"footprint", Detector::kFootprint}, std::pair{"camera", Detector::kCamera}},
                   s.detector);
      }
    });
    attempt([&] {
      if (auto n = sections[2]->Find("localisation")) {
        ReadChoice(*n, "localisation",
                   {std::pair{"odometry", Localisation::kOdometry},
                    std::pair{"dead_reckoning", Localisation::kDeadReckoning},
                    std::pair{"perfect", Localisation::kPerfect}},
                   s.localisation);
      }
    });
    attempt([&] {
      auto fix = sections[2]->Find("nest_fix");
      if (!fix || !fix->IsMap()) return;
      if (auto n = fix->Find("method")) {
        ReadChoice(*n, "nest fix method",
                   {std::pair{"beacon", NestFixMethod::kBeacon}, std::pair{"light_range", NestFixMethod::kLightRange}},
                   s.nest_fix);
      }
    });
    attempt([&] {
      auto cam = sections[2]->Find("camera");
      if (!cam || !cam->IsMap()) return;
      attempt([&] {
        if (auto n = cam->Find("gating")) s.camera_gating = n->AsBool();
      });
      attempt([&] {
        if (auto n = cam->Find("whole_tags")) {
          s.camera_whole_tags = n->AsBool();
          // Only the camera detector has an image whose edge can cut a tag.
          if (s.camera_whole_tags && s.detector != Detector::kCamera) n->Fail("applies only with sensing.detector: camera");
        }
      });
      attempt([&] {
        if (auto n = cam->Find("light_seed")) {
          const long long v = n->AsInt();
          if (v < 0) n->Fail("must be >= 0 (got " + std::to_string(v) + ")");
          s.camera_light_seed = v;
        }
      });
      for (auto [key, field] : {std::pair{"width", &s.camera_width}, std::pair{"height", &s.camera_height}}) {
        attempt([&, key = key, field = field] {
          if (auto n = cam->Find(key)) {
            const long long v = n->AsInt();
            if (v < 2 || v > 8192) n->Fail("must be in [2, 8192] (got " + std::to_string(v) + ")");
            *field = static_cast<int>(v);
          }
        });
      }
    });
  }

  if (sections[3] && sections[3]->IsMap()) {
    attempt([&] {
      if (auto n = sections[3]->Find("floor")) {
        ReadChoice(*n, "floor", {std::pair{"plain", false}, std::pair{"textured", true}}, s.textured_floor);
      }
    });
    attempt([&] {
      if (auto n = sections[3]->Find("floor_texture")) {
        std::filesystem::path p = n->AsString();
        if (p.is_relative()) p = std::filesystem::path(root.file()).parent_path() / p;
        s.floor_texture = p.lexically_normal().string();
        s.floor_texture_location = n->Location();
        if (!std::filesystem::is_regular_file(s.floor_texture)) {
          n->Fail("floor texture '" + s.floor_texture + "' does not exist");
        }
        s.textured_floor = true;
      }
    });
  }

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
