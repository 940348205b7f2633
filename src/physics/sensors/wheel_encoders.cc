// The wheel encoders (see wheel_encoders.h).
#include "physics/sensors/wheel_encoders.h"

#include <cmath>
#include <numbers>

#include "physics/physics_world.h"
#include "physics/physics_keys.h"

namespace formica::physics {

WheelEncoders::WheelEncoders(const PhysicsSpec& spec, const RobotPlan& plan, const PhysicsWorld& world,
                             std::uint64_t behaviour_seed, int robots)
    : spec_(spec), plan_(plan), world_(world), angle_(static_cast<std::size_t>(robots), {0, 0}) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(robots); ++i) {
    rng_.emplace_back(DeriveSeed(behaviour_seed, StreamTag::kEncoder, i));
  }
}

double WheelEncoders::Read(int i) {
  // Quantised angles, with seeded slip noise on each wheel's distance.
  std::array<double, 2>& angle = angle_[static_cast<std::size_t>(i)];
  const WorldRobot& r = world_.robot(i);
  double d[2];
  for (int w = 0; w < 2; ++w) {
    double a0 = angle[static_cast<std::size_t>(w)], a1 = r.wheel_angle[w];
    if (spec_.encoder_ticks_per_rev > 0) {
      const double q = 2 * std::numbers::pi / spec_.encoder_ticks_per_rev;
      a0 = std::floor(a0 / q) * q;
      a1 = std::floor(a1 / q) * q;
    }
    d[w] = (a1 - a0) * plan_.wheel_radius_m;
    if (spec_.encoder_slip_sigma > 0) d[w] *= 1 + rng_[static_cast<std::size_t>(i)].Normal(0.0, spec_.encoder_slip_sigma);
    angle[static_cast<std::size_t>(w)] = r.wheel_angle[w];
  }
  return 0.5 * (d[0] + d[1]);
}

void WheelEncoders::Reset(int i) {
  const WorldRobot& r = world_.robot(i);
  angle_[static_cast<std::size_t>(i)] = {r.wheel_angle[0], r.wheel_angle[1]};
}

void DeclareEncoderKeys(PhysicsSchema& s) {
  s.Number("sensing.encoder.ticks_per_rev", &PhysicsSpec::encoder_ticks_per_rev, "", Interval::Closed(0, 1e9),
           "encoder resolution (0: exact)");
  s.Number("sensing.encoder.slip_sigma", &PhysicsSpec::encoder_slip_sigma, "", Interval::Closed(0, 1),
           "relative sd of each wheel's measured distance per update");
}

}  // namespace formica::physics
