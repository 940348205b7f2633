#pragma once
/// @file
/// The plug-in interfaces: controllers (decisions only), layouts (where the
/// resources lie) and engines (grid, physics), and the documentation of the
/// configuration keys each one accepts.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/params.h"
#include "core/random.h"
#include "core/settings.h"

namespace formica {

/// Documentation of one configuration key, listed by `formica plugins`.
struct KeyDoc {
  std::string name;         ///< key, dotted below the plug-in's section
  std::string type;         ///< "number", "integer", "string", "list", ...
  std::string unit;         ///< SI unit or "cells", "ticks", "probability", "" if none
  std::string fallback;     ///< default value as text ("required" if none)
  std::string description;  ///< one sentence
};

/// One named, per-evaluation number reported with a result.
struct Metric {
  std::string name;
  double value = 0.0;
};
using Metrics = std::vector<Metric>;

// ---------------------------------------------------------------------------
// Controllers
// ---------------------------------------------------------------------------

/// The kind of a trip out of the nest; it decides the travel give-up chance and
/// whether the search at the target is informed. Positional error is applied by
/// the world to the targets of pheromone and site-fidelity trips, never to
/// uninformed (edge) ones.
enum class TripKind : std::uint8_t { kUninformed, kPheromone, kSiteFidelity };

/// What a robot knows when a decision is due: only what a real robot could.
/// (What each engine puts in each field: docs/plugins.md, "Engine semantics for
/// controller authors".)
struct Observation {
  double time_s = 0.0;  ///< simulated time since the evaluation started
  Vec2 p_WR_est{0, 0};  ///< the robot's estimate of its own position in W, metres
  bool at_nest = false;
  /// The robot's estimate of its search heading in W, rad, CCW from +x, in [-pi, pi]:
  /// the direction its next search step goes before any turn. It is kept across
  /// trips (a travel does not change it) and changes only by the controller's turns
  /// and by the world's redraw of a step that would leave the arena (see
  /// TeamContext::search_edge_margin_m), which is how the controller learns of a
  /// redraw. Grid: the true heading (no error). Physics: the heading the executive
  /// holds the robot to with its compass estimate (frame of the pose estimate).
  double heading_est_rad = 0.0;
};

/// How a trip's travel may be given up. A controller whose give-up test is a fixed
/// chance per travel step says so here, and the world draws that chance itself from
/// the controller's stream, without a call per step (the same draws in the same order
/// as a GiveUpTravel that made them).
struct TravelGiveUp {
  enum class Rule : std::uint8_t {
    kAsk,     ///< the world calls GiveUpTravel before each travel step (any rule; the default)
    kNever,   ///< the travel is never given up: no call, no draw
    kChance,  ///< before each travel step the world draws stream->Bernoulli(chance); on true
              ///< the travel is given up as if GiveUpTravel had returned true, and the world
              ///< calls TravelGaveUp
  };
  Rule rule = Rule::kAsk;
  double chance = 0;      ///< kChance: probability per travel step
  Rng* stream = nullptr;  ///< kChance: the controller's stream for this robot (it outlives the trip)
};

/// An intent to travel: where, and why.
struct Trip {
  Trip() = default;
  Trip(TripKind k, Vec2 target, TravelGiveUp g = {}) : kind(k), target_W(target), give_up(g) {}
  TripKind kind = TripKind::kUninformed;
  Vec2 target_W{0, 0};  ///< target in W, metres
  TravelGiveUp give_up;  ///< how its travel may be given up (default: ask each step)
};

/// The decision for one search step.
struct SearchAction {
  bool give_up = false;  ///< stop searching and return to the nest (no move this step)
  bool turn = false;     ///< turn by turn_rad (CCW positive) before moving
  double turn_rad = 0.0;
  /// false: turn only (if `turn`), without stepping; nothing is detected and the heading
  /// is not redrawn. Grid: the robot stays in its cell and the step's time (4 ticks)
  /// passes. Physics: the robot turns in place and the next step is due once the turn
  /// is done (at least one control period); its camera sees what it sees while turning.
  bool move = true;
};

/// What the robot knows when it reaches the nest.
struct NestVisit {
  bool carrying = false;  ///< it brings a resource (just delivered)
  int neighbours = 0;     ///< detected neighbours of the resource when it was picked up
  Vec2 found_W_est{0, 0}; ///< recorded location of the found resource (with the world's error)
};

/// A point the team shares (the CPFA's pheromone waypoints), for traces.
struct TraceMark {
  Vec2 p_W{0, 0};
  double laid_s = 0;  ///< when it was laid (with p_W, its identity)
  double weight = 1;  ///< its weight as of the controller's last update
};

/// What a team controller is told when it is made for one evaluation.
struct TeamContext {
  int robots = 0;
  ArenaGeometry arena;
  /// Time between two search steps at the robot's nominal speed (grid: 4 ticks).
  double search_step_period_s = 4 * kTickSeconds;
  /// Seed of the controllers' own random streams (one per robot is derived from it).
  std::uint64_t seed = 0;
  /// A search step whose destination would lie closer than this to the arena's edge
  /// (measured from the estimated position) is not taken: its heading is redrawn
  /// uniformly until it is not. Grid: 0 (the destination cell must lie on the
  /// lattice). Physics: the robot's radius plus a clearance of 0.05 m.
  double search_edge_margin_m = 0.0;
  /// The controller's fixed settings from the world's `robots.settings:`, validated
  /// against ControllerPlugin::settings(), defaults filled in.
  Settings settings;
};

/// The decisions of one team for one evaluation. The world calls it whenever a
/// robot's next decision is due; robots are numbered 0..robots-1. It sees only
/// observations and emits intents: it never sees a grid cell or a physics body.
/// Team-wide state (e.g. pheromone waypoints) lives here and is new per evaluation.
class TeamController {
 public:
  virtual ~TeamController() = default;
  /// The first trip, at the start of the evaluation (the robot is at the nest).
  virtual Trip Begin(int robot, const Observation& obs) = 0;
  /// A travel step is due. Returns true to give up and begin an uninformed search
  /// where the robot stands, without moving this step.
  /// GiveUpTravel and Arrived must depend on and change only this robot's own
  /// state (team-wide counters aside): the grid runs one robot's whole travel at
  /// once, ahead of the other robots' calls for the same ticks (obs.time_s is
  /// each step's own time).
  virtual bool GiveUpTravel(int robot, const Observation& obs) = 0;
  /// A trip whose give-up rule is TravelGiveUp::Rule::kChance was given up by the
  /// world's draw (what GiveUpTravel does after its draw comes true). The same
  /// contract as GiveUpTravel's.
  virtual void TravelGaveUp(int robot, const Observation& obs) { (void)robot, (void)obs; }
  /// The robot reached its trip's target and begins searching there.
  virtual void Arrived(int robot, const Observation& obs) = 0;
  /// A search step is due: give up, or move one step (after an optional turn).
  virtual SearchAction SearchStep(int robot, const Observation& obs) = 0;
  /// True if SearchStep, like GiveUpTravel, depends on and changes only this robot's
  /// own state (team-wide counters aside) and nothing else reads that state before the
  /// robot's next other call. The grid then runs a robot's search steps ahead of the
  /// other robots' calls for the same ticks, up to each look at a cell that holds a
  /// resource (obs.time_s is each step's own time). False (the default): each step is
  /// called in the order of (tick, robot).
  virtual bool PrivateSearch() const { return false; }
  /// The robot picked up a resource; `neighbours` is the number it detected around it.
  virtual void PickedUp(int robot, const Observation& obs, int neighbours) = 0;
  /// The robot is at the nest (after delivering, or after giving up): the next trip.
  virtual Trip AtNest(int robot, const Observation& obs, const NestVisit& visit) = 0;
  /// Adds the controller's own per-evaluation metrics (e.g. pheromones laid).
  virtual void AppendMetrics(Metrics& metrics) const { (void)metrics; }
  /// For traces only (called between decisions, never in an untraced run; it must not
  /// change anything): the robot's declared state in a few words (the CPFA: "informed"
  /// or "uninformed"); empty if the controller declares none.
  virtual std::string TraceState(int robot) const {
    (void)robot;
    return {};
  }
  /// For traces only, as TraceState: the points the team shares now (the CPFA's
  /// pheromone waypoints); none by default.
  virtual std::vector<TraceMark> TraceMarks() const { return {}; }
};

/// The world's give-up test before one travel step of a trip with rule `g`: asks the
/// controller (kAsk), never gives up (kNever), or draws the declared chance (kChance).
/// `observe` makes the step's Observation; it is called only where one is needed.
template <typename Observe>
bool TravelGivesUp(TeamController& team, const TravelGiveUp& g, int robot, Observe&& observe) {
  switch (g.rule) {
    case TravelGiveUp::Rule::kNever: return false;
    case TravelGiveUp::Rule::kChance:
      if (!g.stream->Bernoulli(g.chance)) return false;
      team.TravelGaveUp(robot, observe());
      return true;
    case TravelGiveUp::Rule::kAsk: break;
  }
  return team.GiveUpTravel(robot, observe());
}

/// A registered controller: its id, its declared parameters, and a factory.
class ControllerPlugin {
 public:
  virtual ~ControllerPlugin() = default;
  virtual std::string id() const = 0;
  virtual std::string description() const = 0;
  /// The evolvable parameters, in genome order.
  virtual const std::vector<ParameterSpec>& parameters() const = 0;
  /// The fixed (non-evolvable) settings, read from the world file's
  /// `robots.settings:` and handed to MakeTeam in TeamContext::settings. None by default.
  virtual std::vector<SettingSpec> settings() const { return {}; }
  /// Makes the team's controllers for one evaluation. The genome has been validated.
  virtual std::unique_ptr<TeamController> MakeTeam(const Genome& genome,
                                                   const TeamContext& context) const = 0;
};

// ---------------------------------------------------------------------------
// Layouts
// ---------------------------------------------------------------------------

/// Where the resources lie at the start of one evaluation, as lattice cells.
struct Layout {
  std::vector<Cell> resources;
};

/// A configured layout generator (immutable; shared by all evaluations).
class LayoutGenerator {
 public:
  virtual ~LayoutGenerator() = default;
  /// Draws a fresh layout. Throws std::runtime_error if the arena cannot hold it.
  virtual Layout Generate(const ArenaGeometry& arena, Rng& rng) const = 0;
  /// Number of resources every layout has.
  virtual int resource_count() const = 0;
  /// Why `arena` cannot hold this layout ("" if it can): checked at load, so that
  /// Generate never fails on a world that loaded.
  virtual std::string Misfit(const ArenaGeometry& arena) const {
    (void)arena;
    return "";
  }
};

/// A registered layout type (e.g. "power_law").
class LayoutPlugin {
 public:
  virtual ~LayoutPlugin() = default;
  virtual std::string id() const = 0;
  virtual std::string description() const = 0;
  virtual std::vector<KeyDoc> keys() const = 0;
  /// Reads the `layout:` section (its `type` key already matched this plug-in).
  virtual std::shared_ptr<const LayoutGenerator> Configure(const ConfigNode& layout) const = 0;
};

}  // namespace formica
