#pragma once
/// @file
/// The localisers' one interface (docs/model.md §6): each robot's pose estimate, owned here and
/// updated once per control period from what the robot's sensors read and what it
/// commanded. Implementations: perfect (the estimate is the true pose: the first step of
/// decomposing the reality gap), odometry (wheel encoders and compass) and dead
/// reckoning (commanded speed x drive time and compass), both reset by the nest fix
/// (nest_fix.h). The controller and the executive see only the estimate.

#include <memory>
#include <vector>

#include "core/geometry.h"
#include "physics/physics_spec.h"

namespace formica::physics {

class Compass;
class NestFix;
class PhysicsWorld;

/// A robot's estimate of its pose on the floor (the estimated frame).
struct PoseEstimate {
  Vec2 p_W{0, 0};
  double yaw = 0;   ///< rad
  double dyaw = 0;  ///< change of the heading estimate at the last update, rad
};

/// What a robot knows of its own motion over one control period.
struct PeriodMotion {
  double wheel_distance_m = 0;      ///< its wheel encoders' distance (mean of the wheels, signed; 0 unread)
  double commanded_distance_m = 0;  ///< its commanded forward speed times the period (the drive time at
                                    ///< the speed it assumes), signed
};

class Localiser {
 public:
  explicit Localiser(int robots) : est_(static_cast<std::size_t>(robots)) {}
  virtual ~Localiser() = default;
  Localiser(const Localiser&) = delete;
  Localiser& operator=(const Localiser&) = delete;

  const PoseEstimate& estimate(int i) const { return est_[static_cast<std::size_t>(i)]; }
  /// Robot i's estimate is set to a known pose (its start; a test's Place).
  void Reset(int i, Vec2 p_W, double yaw);
  /// Updates robot i's estimate at the end of a control period from its motion.
  virtual void Update(int i, const PeriodMotion& motion) = 0;
  /// Robot i is in the nest: the nest fix may reset its estimate.
  virtual void AtNest(int i) { (void)i; }

 protected:
  PoseEstimate& est(int i) { return est_[static_cast<std::size_t>(i)]; }

 private:
  std::vector<PoseEstimate> est_;
};

/// The true pose (localisation: perfect).
std::unique_ptr<Localiser> MakePerfectLocaliser(const PhysicsWorld& world, int robots);
/// Dead reckoning on the wheel encoders' distance along the compass heading (midpoint
/// rule); the nest fix resets the position (localisation: odometry).
std::unique_ptr<Localiser> MakeOdometryLocaliser(Compass& compass, NestFix& nest_fix, int robots);
/// Dead reckoning by time, as the iAnt (no encoders): the commanded forward speed times
/// the period along the compass heading (midpoint rule); the nest fix resets the
/// position (localisation: dead_reckoning).
std::unique_ptr<Localiser> MakeDeadReckoningLocaliser(Compass& compass, NestFix& nest_fix, int robots);
/// The localiser `spec.localisation` names.
std::unique_ptr<Localiser> MakeLocaliser(const PhysicsSpec& spec, const PhysicsWorld& world, Compass& compass,
                                         NestFix& nest_fix, int robots);

}  // namespace formica::physics
