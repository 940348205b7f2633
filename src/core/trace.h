#pragma once
/// @file
/// A trace of one evaluation (docs/traces.md): every robot's true and estimated pose,
/// mode and trip at every control period (the grid: every tick), the events that
/// change what the team knows (finds, pickups, deliveries, neighbour counts, nest
/// fixes, collisions, pheromone waypoints) and the world (arena, nest, every tag and
/// when it was collected). An engine fills one only when asked (Engine::EvaluateTraced);
/// recording reads the evaluation and never draws or decides anything, so a traced
/// evaluation's result is the untraced one's, bit for bit. Written by app/trace_writer.h.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/plugin.h"

namespace formica {

/// One robot at one moment (positions in the world frame W, metres; headings rad).
struct TraceSample {
  double t_s = 0;
  int robot = 0;
  Vec2 p_W{0, 0};
  double yaw = 0;
  Vec2 p_W_est{0, 0};  ///< the robot's own estimate (the grid: its cell's centre, as the truth)
  double yaw_est = 0;
  const char* mode = "";  ///< the engine's mode name (a static string)
  bool carrying = false;  ///< holds a resource, or (read collection) a read not yet reported
  TripKind trip = TripKind::kUninformed;
  Vec2 target_W{0, 0};  ///< the current trip's target, as the robot drives to it
  std::string state;    ///< the controller's declared state (TeamController::TraceState)
};

/// What happened (see docs/traces.md for what each kind's columns hold).
enum class TraceEventKind : std::uint8_t {
  kPickup,          ///< a resource found and taken (or read): p the true place, p_est where the robot put it
  kMiss,            ///< the detector missed a resource it looked at (grid look-ahead; value: the miss rate's draw)
  kDelivery,        ///< a find reported at the nest: p the true find, p_est the recorded one (with error)
  kNeighbours,      ///< a neighbour count: value the count, other the neighbours truly there
  kArrival,         ///< an informed trip reached its target: p where the robot is, p_est the target
  kTravelGiveUp,    ///< a trip given up on the way
  kSearchGiveUp,    ///< a search given up (home)
  kNestFix,         ///< the estimate reset at the nest: p the true pose, p_est the estimate before the fix
  kRobotCollision,  ///< a robot-robot contact onset: other the other robot
  kFenceCollision,  ///< a robot-fence contact onset
  kWaypointLaid,    ///< a team waypoint appeared (the CPFA's pheromone): p its place, value its weight
  kWaypointGone,    ///< a waypoint decayed away: p its place
  kApproachFailed,  ///< a seen tag was not reached
};

/// The trace's name of an event kind ("pickup", "delivery", ...).
const char* TraceEventName(TraceEventKind kind);

struct TraceEvent {
  double t_s = 0;
  int robot = -1;  ///< -1: the team (waypoints)
  TraceEventKind kind = TraceEventKind::kPickup;
  Vec2 p_W{NAN, NAN};
  Vec2 p_W_est{NAN, NAN};
  int tag = -1;      ///< the resource, where one is concerned
  double value = NAN;
  int other = -1;
};

/// A resource of the layout: where it lies and when it was collected (NaN: never).
struct TraceTag {
  Vec2 p_W{0, 0};
  double collected_s = NAN;
  int robot = -1;  ///< who collected it
};

/// The world of a trace.
struct TraceWorld {
  std::string engine;
  double arena_m = 0;
  int cells = 0;
  Vec2 nest_W{0, 0};
  double nest_radius_m = 0;  ///< the physics nest's radius; the grid: half a cell
  int robots = 0;
  double duration_s = 0;
  double sample_period_s = 0;  ///< the time between two samples of a robot
};

/// One evaluation's trace, filled as it runs.
class TraceLog {
 public:
  TraceWorld world;
  std::vector<TraceTag> tags;
  std::vector<TraceSample> samples;
  std::vector<TraceEvent> events;

  void Event(const TraceEvent& e) { events.push_back(e); }
  void Event(double t_s, int robot, TraceEventKind kind, Vec2 p_W = Vec2(NAN, NAN), Vec2 p_W_est = Vec2(NAN, NAN),
             int tag = -1, double value = NAN, int other = -1) {
    events.push_back(TraceEvent{t_s, robot, kind, p_W, p_W_est, tag, value, other});
  }
  /// Resource `tag` collected by `robot` at t_s (the first time only).
  void Collected(int tag, double t_s, int robot);
  /// The team's waypoints now (TeamController::TraceMarks): records those laid since
  /// the last call (at their own time) and those gone (now).
  void Marks(double t_s, const std::vector<TraceMark>& marks);

 private:
  std::vector<TraceMark> marks_;
};

}  // namespace formica
