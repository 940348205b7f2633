#pragma once
/// @file
/// The physics world's own configuration (the `physics`, `robot` and `sensing`
/// sections of a world file), read and checked once at load.

#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/plugin.h"
#include "physics/robot_model.h"

namespace formica {
struct WorldSpec;
}

namespace formica::physics {

/// Bounds of the physics world (with the ranges of each key in physics_spec.cc):
/// a time step in [kMinTimeStepS, kMaxTimeStepS] s, at most kMaxPhysicsSteps physics
/// steps per evaluation (a run cannot silently last for days); a tag's mass at least
/// kMinMassKg, as a link's (robot_model.h).
inline constexpr double kMinTimeStepS = 1e-4;
inline constexpr double kMaxTimeStepS = 0.1;
inline constexpr double kMaxPhysicsSteps = 1e8;

/// How a robot sees resources.
enum class Detector { kFootprint, kCamera };
/// Where a robot's pose estimate comes from.
enum class Localisation { kOdometry, kPerfect, kDeadReckoning };
/// How a robot at the nest resets its position estimate.
enum class NestFixMethod { kBeacon, kLightRange };
/// How a found tag is collected: taken by the gripper to the nest, or read where it lies.
enum class Collection { kGrip, kRead };
/// What a searching robot does once an avoidance turn has cleared its way.
enum class SearchAfterAvoid { kResume, kAdopt };
/// What the robots' wheels and casters meet: the floor's box (the reference), or a plane
/// at the box's top (a cheaper contact; tags keep the box).
enum class RobotFloor { kBox, kPlane };
/// How the driven wheels are simulated: each a rigid body on a motorised hinge (the
/// reference), or part of the chassis' one rigid body, each wheel's floor contact
/// driving the chassis at the wheel's surface speed and slipping beyond its friction
/// (physics.wheels: surface; docs/physics-world.md "Speed").
enum class WheelModel { kHinged, kSurface };
/// A named set of the simulation's defaults (physics.profile): the reference (hinged
/// wheels on the floor's box at 60 Hz) or the fast one (surface wheels on the plane at
/// 30 Hz; docs/physics-world.md "Speed"). Keys given beside it override its values.
enum class PhysicsProfile { kReference, kFast };

struct TagSpec {
  double size_m = 0.05;       ///< side of the square tag
  double thickness_m = 0.005;
  double mass_kg = 0.01;
  double friction = 0.6;
  double margin_m = 0.0005;   ///< Bullet collision margin (inside the box)
};

struct PhysicsSpec {
  // Simulation.
  PhysicsProfile profile = PhysicsProfile::kReference;
  double time_step_s = 1.0 / 60.0;
  int solver_iterations = 10;
  RobotFloor robot_floor = RobotFloor::kBox;
  WheelModel wheels = WheelModel::kHinged;
  double joint_erp = 0.8;    ///< error reduction of joints per step
  double contact_erp = 0.2;  ///< error reduction of contacts per step
  double gravity_m_s2 = 9.81;
  double nest_radius_m = 0.25;
  double fence_height_m = 0.15;
  double floor_friction = 1.0;
  TagSpec tag;

  // Robot.
  std::string model_file;  ///< the URDF, absolute or relative to the working directory
  std::string left_wheel_joint = "left_wheel_joint";
  std::string right_wheel_joint = "right_wheel_joint";
  std::string camera_link = "camera_link";
  std::string carry_link = "carry_point";
  double wheel_friction = 1.0;
  double body_friction = 0.02;  ///< chassis and caster: a passive caster slides
  double travel_speed_m_s = 0.417;
  double search_speed_m_s = 0.104;
  double turn_speed_rad_s = 2.0;
  double gripper_reach_m = 0.05;
  double control_rate_hz = 10.0;
  double approach_timeout_s = 8.0;
  double beacon_range_m = 1.0;   ///< within this of the nest a returning robot homes on the nest beacon
  double heading_gain = 3.0;     ///< rad/s of turn per rad of heading error while driving
  double turn_tolerance_rad = 0.05;  ///< a turn in place is done within this of the wanted heading
  double search_step_m = 0;      ///< one search step's length (0: the cell size)
  double motor_speed_sd = 0;     ///< sd of each robot's true over commanded speed (motors.h)
  double motor_imbalance_sd = 0; ///< sd of each robot's right-left imbalance
  double motor_sag_per_h = 0;    ///< share of the speed lost per hour (battery sag)
  double motor_turn_efficiency = 1;  ///< share of a commanded turn each tread achieves
  double motor_turn_sd = 0;      ///< relative sd of each side's efficiency per turn in place
  // Collection, the neighbour count and the drop point (docs/iant-world.md).
  Collection collection = Collection::kGrip;  ///< read: a read tag is counted once and stays on the floor
  int sweep_steps = 0;              ///< 0: the neighbour count is one continuous turn; else turns of sweep_step_rad
  double sweep_step_rad = 10.0 * 3.14159265358979323846 / 180.0;
  double drop_radius_m = 0;         ///< 0: a returning robot reports in the nest; else at this distance from its centre
  // Obstacle avoidance's behaviour (docs/iant-world.md, "Avoidance"); the defaults are today's.
  SearchAfterAvoid search_after_avoid = SearchAfterAvoid::kResume;  ///< adopt: the search goes on along the heading the turn left
  bool pass_over_old_tags = false;  ///< robot.old_tags: pass_over (a search does not decode tags read before)
  bool ignore_obstacles_past_goal = false;  ///< an obstacle farther than the goal (or the step's end) is not avoided

  // Sensing.
  Detector detector = Detector::kFootprint;
  Localisation localisation = Localisation::kOdometry;
  int camera_width = 160, camera_height = 120;
  double camera_hfov_rad = 62.0 * 3.14159265358979323846 / 180.0;
  double camera_rate_hz = 10.0;       ///< camera frames per second (camera detector; divides the control rate)
  double camera_decimate = 2.0;      ///< the tag detector's quad decimation
  double camera_noise_sigma = 0.0;   ///< Gaussian image noise, grey levels (0..255)
  bool camera_gating = true;         ///< skip frames in which no tag can be in view (changes no result)
  /// Decode a tag only when its black square lies wholly inside the image (frames with no
  /// such tag are skipped, the decoder reads only those tags' pixels); false: any decode
  /// counts, also of a tag the image's edge cuts (the reference).
  bool camera_whole_tags = false;
  // The camera's exposure (docs/iant-world.md, "The camera"); each 0 = off (today's image).
  double camera_exposure_s = 0.0;        ///< exposure time: motion blur along the floor's image motion
  double camera_shot_sigma = 0.0;        ///< shot noise, grey levels at white (sd grows as sqrt(grey / 255))
  double camera_defocus_px = 0.0;        ///< sd of the lens's Gaussian point spread, px (defocus)
  double camera_light_amplitude = 0.0;   ///< sd of the relative gain of the brightness field over the floor
  double camera_light_scale_m = 2.0;     ///< the brightness field's length scale
  long long camera_light_seed = 1;       ///< the brightness field's seed (one field per world)
  double footprint_miss_rate = 0.0;  ///< chance to miss a tag each time it enters the footprint
  double encoder_ticks_per_rev = 0;  ///< 0: exact angles; else angles are quantised
  double encoder_slip_sigma = 0.0;   ///< relative sd of each wheel's distance per update
  double compass_sigma_rad = 0.0;    ///< white noise per reading
  double compass_bias_sigma_rad = 0.0;  ///< sd of a per-robot constant bias
  double compass_deviation1_sd_rad = 0.0;  ///< sd of the one-cycle deviation's amplitude
  double compass_deviation2_sd_rad = 0.0;  ///< sd of the two-cycle deviation's amplitude
  double compass_resolution_rad = 0.0;     ///< reading resolution (0: exact)
  NestFixMethod nest_fix = NestFixMethod::kBeacon;
  double nest_fix_range_sigma_m = 0.0;     ///< ultrasonic range noise (light_range)
  double nest_fix_range_max_m = 3.0;       ///< ultrasonic range (light_range)
  double nest_fix_bearing_sigma_rad = 0.0; ///< nest light bearing noise (light_range)
  double range_max_m = 0.4;
  double range_sigma_m = 0.0;
  double range_fov_rad = 60.0 * 3.14159265358979323846 / 180.0;  ///< spread of the 3 rays
  double avoid_distance_m = 0.25;

  // Render: how the world looks (docs/model.md §7).
  bool textured_floor = false;
  std::string floor_texture;           ///< PNG path ("" = the built-in generated texture)
  std::string floor_texture_location;  ///< where the file named it (for errors)
  double floor_tile_m = 1.0;

  /// Vertical field of view, from the horizontal one and the image aspect.
  double camera_vfov_rad() const;
};

/// Reads the engine's sections of `root` (each optional; defaults above) and the
/// robot model. Throws ConfigErrors listing every problem.
PhysicsSpec ReadPhysicsSpec(const ConfigNode& root);

/// The keys of those sections, for `formica plugins` and docs.
std::vector<KeyDoc> PhysicsKeys();

/// Where the dotted key (e.g. "physics.time_step_s") is given in `root`; where the
/// nearest section above it is when it is not; the file when neither is.
std::string LocationOf(const ConfigNode& root, const std::string& dotted);

/// Checks the evaluation's length against the time base (whose rates ReadPhysicsSpec
/// checked): a whole number of control periods, at least one, and at most
/// kMaxPhysicsSteps physics steps. Throws a ConfigError at the length's key.
void CheckTimeBase(const WorldSpec& world, const PhysicsSpec& spec);

}  // namespace formica::physics
