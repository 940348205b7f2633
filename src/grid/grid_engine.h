#pragma once
/// @file
/// The grid world (docs/model.md §2–3): the study's cellular model, executed tick by tick.

#include <array>
#include <vector>

#include "core/engine.h"
#include "core/error_profile.h"
#include "grid/robot_bias.h"
#include "grid/grid_timing.h"
#include "grid/kenneth.h"

namespace formica::grid {

/// What a grid robot is doing (kCounting: after a find, before its return, for
/// grid.count_ticks ticks).
enum class Mode : std::uint8_t { kDeparting, kSearching, kReturning, kCounting };

/// The timing of a world read with its `grid:` section (the defaults for a world
/// made in code without one).
const GridTiming& TimingOf(const WorldSpec& world);

/// The state of one grid robot (exposed for tests).
struct GridRobot {
  Cell pos;
  Cell target;
  Mode mode = Mode::kDeparting;
  bool carrying = false;
  double theta = 0;     ///< search heading, rad, in [-pi, pi]; changed only by turns and off-grid redraws
  /// One search step along theta moves by (round(x + cos θ), round(y + sin θ)).
  /// Away from the headings where cos or sin is ±1/2 this is x + step_x, y + step_y
  /// exactly (set by SetHeading from theta alone); near them (`exact_step`) the
  /// formula is evaluated with the cached cos_theta, sin_theta.
  int step_x = 1, step_y = 0;
  bool exact_step = false;
  double cos_theta = 1;  ///< cos(theta); valid only when exact_step
  double sin_theta = 0;  ///< sin(theta); valid only when exact_step
  long last_moved = 0;  ///< tick of the last search move (never reset)
  long count_end = 0;   ///< kCounting: the tick of the return's first move
  Cell found;           ///< cell of the carried resource
  Cell intended;        ///< an informed trip's target before its travel error (for the travel profile)
  int neighbours = 0;   ///< detected neighbours of the carried resource
  TripKind trip = TripKind::kUninformed;
  TravelGiveUp give_up;  ///< the current trip's give-up rule
  /// The delivered find the trip's target was recorded for (FindPlaces), if any: for the
  /// return and recruit errors at the arrival.
  bool to_find = false;
  FindPlaces::Find find;
  /// Run: the search step at tick last_moved has moved, and its look-ahead (at a cell
  /// that held a resource when the step was run ahead) waits for that tick.
  bool look_pending = false;
};

/// One evaluation's state, stepped tick by tick. `GridEngine::Evaluate` runs one
/// to the end; tests drive it step by step and arrange robots and resources.
class GridSim {
 public:
  /// Makes the state at tick 0: layout drawn from the layout seed, every robot at
  /// the nest with a uniform heading, and each robot's first trip from the controller.
  GridSim(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds);
  /// As above with a given layout (tests) instead of a drawn one.
  GridSim(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
          const Layout& layout);

  /// Runs one tick: robots act in the order 0..n-1.
  void Step();
  /// Runs until the evaluation's last tick: bit-identical to calling Step() until
  /// then, but a robot's travel and return moves run through without the other robots.
  void Run();
  /// Runs until the evaluation's last tick as Step() does, recording every robot after
  /// each tick (and at tick 0) and the events into `trace` (core/trace.h): the result is
  /// Run()'s, bit for bit. Resources are numbered in the row-major order of their cells.
  void RunTraced(TraceLog& trace);
  /// The result so far (collected, metrics).
  EvaluationResult Result() const;

  long tick() const { return tick_; }
  long ticks() const { return ticks_; }
  int collected() const { return collected_; }
  const ArenaGeometry& arena() const { return arena_; }
  std::vector<GridRobot>& robots() { return robots_; }
  TeamController& team() { return *team_; }
  bool HasResource(Cell c) const { return res_[Index(c)] != 0; }
  void SetResource(Cell c, bool present) { res_[Index(c)] = present ? 1 : 0; }

  /// One Kenneth move of `pos` toward `target` (exposed for tests). `data` is the
  /// world's prepared GridEngine data, or nullptr to compute the weights.
  static void KennethMove(Cell& pos, Cell target, const ArenaGeometry& arena, Rng& rng,
                          const EngineData* data = nullptr);
  /// A cell with positional error σ (cells) applied per axis: round(clip(x + N(0, σ))).
  static Cell Perturb(Cell c, double sigma_cells, const ArenaGeometry& arena, Rng& rng);
  /// Perturbs `c` by the measured model `e` (errors.localisation or errors.travel) at
  /// the distance of c's centre from the nest's: Perturb with each axis' own sd, in cells.
  static Cell PerturbByDistance(Cell c, const DistanceError& e, const ArenaGeometry& arena, Rng& rng);
  /// Number of neighbours of `centre` (3x3 block, centre excluded) that hold a
  /// resource and are detected, each in-grid cell drawing its own U(0,1) >= the
  /// neighbour miss rate (errors.neighbour_miss_rate, else d_e).
  int CountNeighbours(Cell centre, int robot);
  /// The robot's own random streams (motion; sensor noise).
  Rng& motion_rng(int robot) { return motion_[static_cast<std::size_t>(robot)]; }
  Rng& noise_rng(int robot) { return noise_[static_cast<std::size_t>(robot)]; }

  /// Sets a robot's heading (and its cached step offsets).
  static void SetHeading(GridRobot& r, double theta);
  /// The cell one step from `from` along the robot's heading:
  /// (round(x + cos θ), round(y + sin θ)), rounding half away from zero.
  static Cell Ahead(const GridRobot& r, Cell from) {
    if (!r.exact_step) return Cell{from.x + r.step_x, from.y + r.step_y};
    return Cell{static_cast<int>(RoundHalfAway(from.x + r.cos_theta)),
                static_cast<int>(RoundHalfAway(from.y + r.sin_theta))};
  }

 private:
  std::size_t Index(Cell c) const {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(arena_.cells) + static_cast<std::size_t>(c.x);
  }
  // What the robot knows: the grid has no localisation or heading error of its own.
  Observation Observe(const GridRobot& r) const { return ObserveAt(r, tick_); }
  Observation ObserveAt(const GridRobot& r, long tick) const {
    Observation o;
    o.time_s = static_cast<double>(tick) * timing_.tick_s;
    o.p_WR_est = Vec2((r.pos.x + 0.5) * cell_m_ - half_m_, (r.pos.y + 0.5) * cell_m_ - half_m_);
    o.at_nest = r.pos == arena_.nest;
    o.heading_est_rad = r.theta;
    return o;
  }
  // Tracing (RunTraced): every robot now, and the team's waypoints.
  void TraceSamples();
  double Now(long tick) const { return static_cast<double>(tick) * timing_.tick_s; }
  int TagAt(Cell c) const { return tag_of_.empty() ? -1 : tag_of_[Index(c)]; }
  void SetTrip(int i, const Trip& trip);
  void Depart(int i);
  // An arrival at the trip's target: the search begins (the travel profile records an
  // informed trip's end).
  void Arrive(int i, const Observation& o);
  void Search(int i);
  // The part of a search step at tick s that is the robot's own: the controller's
  // decision, the turn, the move and the heading redraws. Returns true if the robot
  // moved (its look-ahead is due).
  bool SearchMove(int i, long s);
  // A search step's look-ahead from where the robot stands, at tick_: detection, pickup.
  void Look(int i);
  void Return(int i);
  // The nest logic of a return that reached the nest: deliver, record, next trip.
  void AtNest(int i);
  double ModeSeconds(Mode m) const {
    return static_cast<double>(mode_ticks_[static_cast<std::size_t>(m)]) * timing_.tick_s;
  }
  // Run's fast paths: robot i's travel (its Depart calls) from tick_ on until it
  // searches or the evaluation ends, and its return's moves until it reaches the
  // nest (the nest logic left to the caller) or the evaluation ends; each returns
  // the last tick it ran.
  long TravelAhead(int i);
  long ReturnAhead(int i);
  // Run's fast path for a private search (TeamController::PrivateSearch): robot i's
  // search steps from tick_ on, each run at once unless its look-ahead meets a cell that
  // holds a resource (another robot may take it first: resources are only ever taken, so
  // a cell empty now is empty then), whose step waits for its own tick (look_pending).
  // Sets `last` to the last tick it ran in the search and returns the tick to wake at.
  long SearchAhead(int i, long& last);

  const WorldSpec& world_;
  const GridTiming timing_;  // a copy: read in the hot loops
  const KennethTable* kenneth_;  // the world's prepared moves (nullptr: computed)
  ArenaGeometry arena_;
  double cell_m_, half_m_;  // cell length and half the arena side, metres
  double sigma_cells_;
  double miss_rate_;
  double neighbour_miss_rate_;  ///< errors.neighbour_miss_rate, else d_e
  long tick_ = 0;
  long ticks_;
  int collected_ = 0;
  std::vector<std::uint8_t> res_;
  std::vector<GridRobot> robots_;
  std::vector<Rng> motion_, noise_;
  std::vector<RobotBiasFrame> bias_;  ///< errors.robot_bias: each robot's (empty when off)
  std::unique_ptr<TeamController> team_;
  // Counters reported as metrics.
  long travel_steps_ = 0, search_steps_ = 0, return_steps_ = 0, pickups_ = 0, misses_ = 0,
       redraws_ = 0;
  std::array<long, 4> mode_ticks_{};  // robot-ticks begun in each Mode (where the robots' time goes)
  // The lab's terms (app/emergent.h): neighbours present and counted at each find, and
  // the localisation (recorded find minus find) and travel (an informed trip's end
  // minus its target before the error) profiles by distance from the nest, per robot
  // (each in its own events' order, which Run keeps; merged in robot order); and the return
  // and recruit errors (an informed trip's end against the true place of the delivered find
  // its target was recorded for: the robot's own, another's), with every delivery's place.
  long neighbours_true_ = 0, neighbours_counted_ = 0;
  std::vector<ErrorProfile> localisation_, travel_, return_, recruit_;
  FindPlaces finds_;
  Vec2 nest_W_;
  TraceLog* trace_ = nullptr;  // set by RunTraced only
  std::vector<int> tag_of_;    // RunTraced: each cell's resource number (-1: none)
};

/// The grid engine, id "grid".
class GridEngine final : public Engine {
 public:
  std::string id() const override { return "grid"; }
  std::string description() const override;
  std::vector<ConfigError> Validate(const WorldSpec& world) const override;
  std::vector<std::string> WorldSections() const override { return {"grid"}; }
  std::vector<KeyDoc> keys() const override;
  /// Reads the `grid:` section (the clock; the evaluation must be whole ticks of it) and
  /// builds the Kenneth move tables (lattices up to 256 cells a side).
  std::shared_ptr<const EngineData> Prepare(const WorldSpec& world,
                                            const ConfigNode& root) const override;
  EvaluationResult Evaluate(const WorldSpec& world, const Genome& genome,
                            const EvaluationSeeds& seeds) const override;
  bool Traces() const override { return true; }
  EvaluationResult EvaluateTraced(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
                                  TraceLog& trace) const override;
};


/// Number of ticks of a world's evaluation (its duration in ticks of grid.tick_s).
long TicksOf(const WorldSpec& world);

}  // namespace formica::grid
