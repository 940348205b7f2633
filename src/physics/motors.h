#pragma once
/// @file
/// The drive motors (docs/iant-world.md, "Motion and localisation"): where the
/// executive's wheel commands reach the world's hinge motors. Owns what the robot
/// commanded (from which a robot without encoders dead-reckons: the commanded forward
/// speed, taken as true, times the period) and the per-robot motor model
/// (`robot.motor.*`), drawn from the robot's motor stream:
/// - a speed factor: true speed = commanded x (1 + N(0, speed_sd)), drawn once;
/// - a left/right imbalance b ~ N(0, imbalance_sd), drawn once: the left side runs at
///   (1 - b/2), the right at (1 + b/2), so a commanded straight drive curves;
/// - battery sag: every speed falls linearly, by sag_per_h of itself per hour;
/// - tread slip in turns: the part of the command that turns the robot (half the
///   difference of the two sides) reaches each side at turn_efficiency x
///   (1 + N(0, turn_sd)), drawn afresh for each side at the start of every turn in
///   place (the sides turning opposite ways). A skid-steered tread must scrub
///   sideways to turn, so it achieves only part of its commanded turn and the part
///   varies with the floor under each turn; unequal sides shift the turn's centre,
///   so a turn in place also moves the robot a little, which no dead reckoning sees.
/// With every key at its default the commands pass unchanged (today's worlds).

#include <cstdint>
#include <vector>

#include "core/random.h"
#include "physics/physics_spec.h"
#include "physics/robot_builder.h"

namespace formica::physics {

class PhysicsWorld;

/// One robot's motor state.
struct MotorState {
  double speed_factor = 1;       ///< true over commanded speed (before sag)
  double imbalance = 0;          ///< b: right side runs (1 + b/2), left (1 - b/2)
  double turn_left = 1, turn_right = 1;  ///< the present turn's efficiency per side
  bool turning = false;          ///< the last command was a turn in place
  double turn_sign = 0;          ///< its direction
  double cmd_left = 0, cmd_right = 0;    ///< the last command, rad/s (URDF sign)
  double out_left = 0, out_right = 0;    ///< what reached the motors, rad/s
};

class Motors {
 public:
  /// Draws each robot's speed factor and imbalance (the first draws of its stream).
  Motors(const PhysicsSpec& spec, const RobotPlan& plan, PhysicsWorld& world, std::uint64_t behaviour_seed,
         int robots);
  /// Robot i's wheels are commanded these joint speeds (rad/s) at `time_s`; the motor
  /// model turns them into the motors' speeds. Consumes turn draws when a turn begins.
  void Command(int i, double left_rad_s, double right_rad_s, double time_s);
  /// The forward distance robot i's last command drives in one control period, if
  /// its wheels turned as commanded (the mean of the two sides), metres, signed.
  double CommandedDistance(int i) const;
  const MotorState& state(int i) const { return state_[static_cast<std::size_t>(i)]; }
  /// True if any part of the motor model is on.
  static bool On(const PhysicsSpec& spec);

 private:
  const PhysicsSpec& spec_;
  const RobotPlan& plan_;
  PhysicsWorld& world_;
  bool on_;
  std::vector<Rng> rng_;
  std::vector<MotorState> state_;
};

}  // namespace formica::physics
