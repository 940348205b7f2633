// The drive motors and their model (see motors.h).
#include "physics/motors.h"

#include <algorithm>
#include <cmath>

#include "physics/physics_world.h"
#include "physics/physics_keys.h"

namespace formica::physics {

namespace {
// Bounds on the drawn factors, so a wide sd cannot reverse a motor (the lower one is
// also robot.motor.turn_efficiency's).
constexpr double kMinFactor = 0.05;
constexpr double kMaxFactor = 2.0;
}  // namespace

bool Motors::On(const PhysicsSpec& s) {
  return s.motor_speed_sd > 0 || s.motor_imbalance_sd > 0 || s.motor_sag_per_h > 0 || s.motor_turn_efficiency < 1 ||
         s.motor_turn_sd > 0;
}

Motors::Motors(const PhysicsSpec& spec, const RobotPlan& plan, PhysicsWorld& world, std::uint64_t behaviour_seed,
               int robots)
    : spec_(spec), plan_(plan), world_(world), on_(On(spec)), state_(static_cast<std::size_t>(robots)) {
  for (std::size_t i = 0; i < state_.size(); ++i) {
    rng_.emplace_back(DeriveSeed(behaviour_seed, StreamTag::kMotor, i));
    if (!on_) continue;
    MotorState& m = state_[i];
    const double zs = rng_[i].Normal();
    const double zb = rng_[i].Normal();
    m.speed_factor = std::clamp(1 + spec_.motor_speed_sd * zs, kMinFactor, kMaxFactor);
    m.imbalance = std::clamp(spec_.motor_imbalance_sd * zb, -1.0, 1.0);
  }
}

void Motors::Command(int i, double left_rad_s, double right_rad_s, double time_s) {
  MotorState& m = state_[static_cast<std::size_t>(i)];
  m.cmd_left = left_rad_s;
  m.cmd_right = right_rad_s;
  if (!on_) {
    m.out_left = left_rad_s;
    m.out_right = right_rad_s;
    world_.SetWheelSpeeds(i, left_rad_s, right_rad_s);
    return;
  }
  const double mean = 0.5 * (left_rad_s + right_rad_s);
  const double half_diff = 0.5 * (right_rad_s - left_rad_s);
  // A turn in place: the sides run opposite ways. A new one (or one the other way)
  // draws each side's slip afresh.
  const bool turning = left_rad_s * right_rad_s < 0;
  const double sign = half_diff > 0 ? 1.0 : -1.0;
  if (turning && (!m.turning || sign != m.turn_sign)) {
    Rng& rng = rng_[static_cast<std::size_t>(i)];
    const double zl = rng.Normal();
    const double zr = rng.Normal();
    m.turn_left = std::clamp(spec_.motor_turn_efficiency * (1 + spec_.motor_turn_sd * zl), kMinFactor, 1.0);
    m.turn_right = std::clamp(spec_.motor_turn_efficiency * (1 + spec_.motor_turn_sd * zr), kMinFactor, 1.0);
  }
  m.turning = turning;
  m.turn_sign = turning ? sign : 0;
  // Slip on the turning part: the present turn's draws in place, the mean efficiency
  // in a driven curve.
  const double el = turning ? m.turn_left : spec_.motor_turn_efficiency;
  const double er = turning ? m.turn_right : spec_.motor_turn_efficiency;
  double l = mean - el * half_diff;
  double r = mean + er * half_diff;
  const double sag = std::max(0.0, 1 - spec_.motor_sag_per_h * time_s / 3600.0);
  const double k = m.speed_factor * sag;
  l *= k * (1 - 0.5 * m.imbalance);
  r *= k * (1 + 0.5 * m.imbalance);
  // A motor cannot pass its limit: keep the ratio, as the executive does.
  const double scale = std::max({1.0, std::fabs(l) / plan_.left_max_speed, std::fabs(r) / plan_.right_max_speed});
  m.out_left = l / scale;
  m.out_right = r / scale;
  world_.SetWheelSpeeds(i, m.out_left, m.out_right);
}

double Motors::CommandedDistance(int i) const {
  const MotorState& m = state_[static_cast<std::size_t>(i)];
  return 0.5 * (m.cmd_left + m.cmd_right) * plan_.wheel_radius_m / spec_.control_rate_hz;
}

void DeclareMotorKeys(PhysicsSchema& s) {
  s.Number("robot.motor.speed_sd", &PhysicsSpec::motor_speed_sd, "", Interval::Closed(0, 0.5),
           "sd of each robot's true over commanded speed, drawn once (relative)");
  s.Number("robot.motor.imbalance_sd", &PhysicsSpec::motor_imbalance_sd, "", Interval::Closed(0, 0.5),
           "sd of each robot's right-left speed difference over their mean, drawn once: a straight drive curves");
  s.Number("robot.motor.sag_per_h", &PhysicsSpec::motor_sag_per_h, "1/h", Interval::Closed(0, 0.9),
           "battery sag: share of the speed lost per hour, linear in time");
  s.Number("robot.motor.turn_efficiency", &PhysicsSpec::motor_turn_efficiency, "", Interval::Closed(0.05, 1),
           "tread slip: share of the commanded turn (half the sides' difference) each side achieves");
  s.Number("robot.motor.turn_sd", &PhysicsSpec::motor_turn_sd, "", Interval::Closed(0, 0.5),
           "relative sd of each side's turn efficiency, drawn afresh for every turn in place");
}

}  // namespace formica::physics
