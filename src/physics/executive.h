#pragma once
/// @file
/// The executive (docs/model.md §6): turns the CPFA's intents (trips, search steps, give-ups,
/// pickups, nest visits) into wheel commands, once per control period, from the robot's
/// pose estimate and sensors: travel with a heading controller, search steps, the
/// approach to a seen tag and its pickup (robot.collection: grip) or its reading where
/// it lies (read), the neighbour count (a turn in place, or a sweep of stops), the
/// return home by the nest's beacon (into the nest, or to the drop point), and
/// avoidance on the range readings. Owns each robot's mode and task state and the
/// motion and injected-error streams; asks the team controller for decisions and
/// records the emergent errors it measures (and the lab's error profiles).

#include <cstdint>
#include <vector>

#include "core/error_profile.h"
#include "core/plugin.h"
#include "core/random.h"
#include "core/world_spec.h"
#include "physics/mode.h"
#include "physics/physics_spec.h"
#include "physics/robot_builder.h"

namespace formica::physics {

class Localiser;
class Motors;
struct Sighting;
class PhysicsWorld;
class RangeSensor;
class TagSensing;
struct PhysicsMetrics;

/// A trip's travel (kDeparting, kReturning).
struct TravelState {
  TripKind kind = TripKind::kUninformed;
  TravelGiveUp give_up;      ///< the trip's give-up rule
  Vec2 target_W{0, 0};       ///< travel target, estimated frame
  double travelled = 0;      ///< metres since the last travel step decision
  /// The delivered find the trip's target was recorded for (FindPlaces), if any: for the
  /// return and recruit errors at the arrival.
  bool to_find = false;
  FindPlaces::Find find;
};

/// The search (kSearchTurn, kSearchMove).
struct SearchState {
  double heading = 0;         ///< rad, estimated frame (Observation::heading_est_rad)
  double step_travelled = 0;  ///< metres of the current search step
  bool step_moves = true;     ///< the current search step moves (false: a turn alone)
  bool avoided = false;       ///< the last search period was an avoidance turn
};

/// The approach to a seen tag (kApproaching).
struct ApproachState {
  int tag = -1;               ///< tag being approached
  Vec2 tag_est{0, 0};
  double elapsed_s = 0;
};

/// The find being carried (or read) home, and the last one delivered.
struct FindState {
  Vec2 found_est{0, 0};
  Vec2 found_true{0, 0};       ///< where the carried tag truly was taken (calibration)
  Vec2 last_find_true{0, 0};   ///< the last delivered find's true place
  bool has_find = false;
  bool holding_read = false;   ///< a read find not yet reported (robot.collection: read): it returns "carrying" it
  int read_tag = -1;           ///< the tag last read (left out of its own neighbour count)
};

/// The neighbour count around a find (kCounting): one turn, or the sweep (robot.sweep.steps > 0).
struct CountState {
  double turned = 0;              ///< rad turned so far
  std::vector<int> counted;       ///< tags the detector reported while turning
  std::vector<int> counted_true;  ///< tags that passed through the view while turning (by geometry)
  int neighbours = 0;
  double sweep_start_yaw = 0;     ///< estimated heading where the sweep began, rad
  int sweep_stops = 0;            ///< stops reached in the current (or last) sweep
  bool sweep_stopped = false;     ///< stopped at a stop, waiting for the detector's frame
};

/// One robot's task state: its mode, and the state of each mode's task.
struct ExecutiveState {
  PhysicsMode mode = PhysicsMode::kDeparting;
  bool began = false;        ///< the first trip has been asked for
  double avoid_hold_s = 0;   ///< time left driving straight after an avoidance turn (travel or search)
  TravelState travel;
  SearchState search;
  ApproachState approach;
  FindState find;
  CountState count;
  // Scripted wheel speeds (kScripted, tests), rad/s.
  double script_left = 0, script_right = 0;
};

class Executive {
 public:
  /// `period` is the evaluation's control period count (read for the time and the
  /// detector's frames). Draws each robot's first search heading.
  Executive(const WorldSpec& world, const PhysicsSpec& spec, const RobotPlan& plan, PhysicsWorld& physics,
            Motors& motors, Localiser& localiser, RangeSensor& range, TagSensing& sensing, TeamController& team,
            PhysicsMetrics& metrics, const long& period, std::uint64_t behaviour_seed);

  /// Robot i's decisions and wheel commands for this control period.
  void Control(int i);
  /// Adds the distance robot i believes it drove (metres, signed: its encoders', or under
  /// dead reckoning its commanded speed times the period) to its travel and search-step
  /// distances.
  void AddTravelled(int i, double wheel_distance_m);
  /// Puts robot i under direct wheel commands (rad/s) for tests.
  void Script(int i, double left_rad_s, double right_rad_s);
  /// Sends robot i to a point (estimated frame) as a trip of the given kind.
  void SendTo(int i, Vec2 target_W, TripKind kind);
  const ExecutiveState& state(int i) const { return robots_[static_cast<std::size_t>(i)]; }
  PhysicsMode mode(int i) const { return state(i).mode; }
  /// How close to the arena's edge a search step's destination may come, m: the
  /// robot's footprint radius plus a fixed clearance (TeamContext::search_edge_margin_m).
  static double EdgeMarginM(const RobotPlan& plan);
  /// One search step's length, m (robot.search_step_m; the cell size by default).
  static double SearchStepM(const WorldSpec& world, const PhysicsSpec& spec);

 private:
  double time_s() const;
  Vec2 TruePlace(int i) const;  // where robot i's root truly is (traces)
  double ArenaHalfInner() const;
  Observation Observe(int i) const;
  void Drive(int i, double v, double omega);
  void SteerTo(int i, Vec2 goal_W, double speed);
  /// Turns robot i away from an obstacle nearer than the avoidance distance (and, with
  /// robot.obstacles_past_goal: ignore, no farther than `goal_m`, the estimated distance
  /// to what it drives to); false when the way is clear.
  bool Avoid(int i, double goal_m);
  void StartTrip(int i, const Trip& trip);
  void BeginSearchStep(int i);
  void Deliver(int i);
  void Travel(int i, Vec2 goal_W, double speed);
  void Search(int i);
  void Approach(int i);
  bool Read(int i, const std::vector<Sighting>& seen);
  void BeginCount(int i);
  void Look(int i);
  void Count(int i);
  void Sweep(int i);
  void EndCount(int i);
  Vec2 BeaconToNest(int i, const Eigen::Isometry3d& X_WR) const;
  void ReturnToDrop(int i);

  const WorldSpec& world_;
  const PhysicsSpec& spec_;
  const RobotPlan& plan_;
  PhysicsWorld& physics_;
  Motors& motors_;
  Localiser& localiser_;
  RangeSensor& range_;
  TagSensing& sensing_;
  TeamController& team_;
  PhysicsMetrics& metrics_;
  const long& period_;
  double cell_m_;
  double step_m_;       // one search step's length
  double step_done_m_;  // the distance at which a search step is done
  Vec2 nest_W_;
  FindPlaces finds_;  ///< every delivered find, by its recorded place
  std::vector<ExecutiveState> robots_;
  std::vector<Rng> motion_, noise_;
};

}  // namespace formica::physics
