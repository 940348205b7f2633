#include "grid/grid_engine.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace formica::grid {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// The grid's prepared data: its clock, and the Kenneth moves of its lattice.
struct GridData final : EngineData {
  GridTiming timing;
  KennethTable kenneth;
};
}  // namespace

const GridTiming& TimingOf(const WorldSpec& world) {
  static const GridTiming kStudy;
  const auto* data = dynamic_cast<const GridData*>(world.engine_data.get());
  return data ? data->timing : kStudy;
}

namespace {
const KennethTable* KennethOf(const WorldSpec& world) {
  const auto* data = dynamic_cast<const GridData*>(world.engine_data.get());
  return data ? &data->kenneth : nullptr;
}
}  // namespace

long TicksOf(const WorldSpec& world) { return std::lround(world.duration_s / TimingOf(world).tick_s); }

namespace {
// The layouts of this thread's last evaluations, by layout seed: teams that share one
// (a GA generation's teams on its layouts) see the same resources, so each is drawn
// once. A layout generator is immutable, so a layout depends on the generator, the
// arena and the seed alone; an entry holds its generator, whose address therefore
// cannot be reused while it is cached (plug-ins are never unloaded).
const Layout& CachedLayout(const WorldSpec& world, std::uint64_t seed) {
  struct Entry {
    std::shared_ptr<const LayoutGenerator> generator;
    ArenaGeometry arena;
    std::uint64_t seed = 0;
    Layout layout;
  };
  constexpr std::size_t kEntries = 16;  // a generation of the study's GA uses 8
  thread_local std::array<Entry, kEntries> cache;
  thread_local std::size_t next = 0;
  const ArenaGeometry& a = world.arena;
  for (const Entry& e : cache) {
    if (e.generator && e.generator == world.layout && e.seed == seed && e.arena.cells == a.cells && e.arena.size_m == a.size_m &&
        e.arena.nest == a.nest) {
      return e.layout;
    }
  }
  Rng layout_rng(seed);
  Layout drawn = DrawLayout(world, layout_rng);
  Entry& e = cache[next];
  next = (next + 1) % kEntries;
  e = Entry{world.layout, a, seed, std::move(drawn)};
  return e.layout;
}
}  // namespace

GridSim::GridSim(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds)
    : GridSim(world, genome, seeds, CachedLayout(world, seeds.layout)) {}

GridSim::GridSim(const WorldSpec& world, const Genome& genome, const EvaluationSeeds& seeds,
                 const Layout& layout)
    : world_(world),
      timing_(TimingOf(world)),
      kenneth_(KennethOf(world)),
      arena_(world.arena),
      cell_m_(world.arena.cell_m()),
      half_m_(0.5 * world.arena.size_m),
      sigma_cells_(world.errors.positional_sigma_cells),
      miss_rate_(world.errors.detection_miss_rate),
      neighbour_miss_rate_(world.errors.NeighbourMissRate()),
      ticks_(TicksOf(world)),
      res_(static_cast<std::size_t>(arena_.cells) * static_cast<std::size_t>(arena_.cells), 0) {
  for (const Cell& c : layout.resources) res_[Index(c)] = 1;

  // Streams: one motion and one sensor-noise stream per robot, and the controllers' own.
  const std::size_t n = static_cast<std::size_t>(world.robots);
  robots_.resize(n);
  motion_.reserve(n);
  noise_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    motion_.emplace_back(DeriveSeed(seeds.behaviour, StreamTag::kMotion, i));
    noise_.emplace_back(DeriveSeed(seeds.behaviour, StreamTag::kSensorNoise, i));
  }
  TeamContext ctx;
  ctx.robots = world.robots;
  ctx.arena = arena_;
  ctx.search_step_period_s = static_cast<double>(timing_.search_step_ticks) * timing_.tick_s;
  ctx.seed = DeriveSeed(seeds.behaviour, StreamTag::kController);
  ctx.search_edge_margin_m = 0.0;  // a step's destination cell must lie on the lattice
  ctx.settings = world.settings;
  team_ = world.controller->MakeTeam(genome, ctx);
  if (!team_) throw std::runtime_error("controller '" + world.controller_id + "' made no team (MakeTeam returned null)");
  nest_W_ = arena_.CellToWorld(arena_.nest);
  const int bins = ProfileBins(arena_.size_m, nest_W_);
  ErrorProfile empty;
  empty.bins.resize(static_cast<std::size_t>(bins));
  localisation_.assign(n, empty);
  travel_.assign(n, empty);
  return_.assign(n, empty);
  recruit_.assign(n, empty);

  // Drawn before anything else of the noise streams, and only when on (off: no draw).
  if (world.errors.robot_bias.on()) {
    for (std::size_t i = 0; i < n; ++i) bias_.push_back(RobotBiasFrame::Draw(world.errors.robot_bias, noise_[i]));
  }

  // Tick 0: everyone at the nest with a uniform heading, on the first trip.
  for (std::size_t i = 0; i < n; ++i) {
    GridRobot& r = robots_[i];
    r.pos = arena_.nest;
    SetHeading(r, motion_[i].Uniform(0.0, kTwoPi));
    r.mode = Mode::kDeparting;
    SetTrip(static_cast<int>(i), team_->Begin(static_cast<int>(i), Observe(r)));
  }
}

namespace {
// GridSim::SetHeading, inlined into the search step.
[[gnu::always_inline]] inline void SetHeadingInline(GridRobot& r, double theta) {
  // Kept in [-pi, pi]: the same direction, and cos/sin stay on libm's fast path.
  // Within one turn either way (a turn of at most pi from [-pi, pi], a uniform
  // redraw) remainder's one subtraction is made directly: exact (Sterbenz), so the
  // same bits.
  constexpr double kPi = std::numbers::pi;
  if (theta > kPi) {
    theta = theta <= kTwoPi ? theta - kTwoPi : std::remainder(theta, kTwoPi);
  } else if (theta < -kPi) {
    theta = theta >= -kTwoPi ? theta + kTwoPi : std::remainder(theta, kTwoPi);
  }
  r.theta = theta;
  // round(cos θ) is 1 for |θ| <= π/3, -1 for |θ| >= 2π/3, else 0; round(sin θ) is
  // sign(θ) for π/6 <= |θ| <= 5π/6, else 0. Integer cells plus these offsets equal
  // the rounded sums exactly unless cos or sin is within rounding of ±1/2, so
  // within 1e-9 rad of those headings the formula is evaluated as written.
  constexpr double kNear = 1e-9;
  const double a = std::fabs(theta);
  // Comparisons combined without branches: a heading is random, its branches would
  // be mispredicted.
  const bool near = (std::fabs(a - kPi / 3) < kNear) | (std::fabs(a - 2 * kPi / 3) < kNear) |
                    (std::fabs(a - kPi / 6) < kNear) | (std::fabs(a - 5 * kPi / 6) < kNear);
  r.exact_step = near;
  if (near) {
    r.cos_theta = std::cos(theta);
    r.sin_theta = std::sin(theta);
    return;
  }
  r.step_x = static_cast<int>(a < kPi / 3) - static_cast<int>(a > 2 * kPi / 3);
  r.step_y = (static_cast<int>(a > kPi / 6) & static_cast<int>(a < 5 * kPi / 6)) *
             (2 * static_cast<int>(theta > 0) - 1);
}
}  // namespace

void GridSim::SetHeading(GridRobot& r, double theta) { SetHeadingInline(r, theta); }


namespace {
// round(clip(c + sd * N(0, 1), 0, cells - 1)) per axis, x then y, a draw for each axis.
Cell PerturbAxes(Cell c, double sd_x, double sd_y, const ArenaGeometry& arena, Rng& rng) {
  const double hi = arena.cells - 1;
  auto one = [&](int v, double sd) {
    const double x = std::clamp(v + rng.Normal(0.0, sd), 0.0, hi);
    return static_cast<int>(RoundHalfAway(x));
  };
  const int x = one(c.x, sd_x);
  const int y = one(c.y, sd_y);
  return Cell{x, y};
}
}  // namespace

Cell GridSim::Perturb(Cell c, double sigma, const ArenaGeometry& arena, Rng& rng) {
  return sigma <= 0 ? c : PerturbAxes(c, sigma, sigma, arena, rng);
}

Cell GridSim::PerturbByDistance(Cell c, const DistanceError& e, const ArenaGeometry& arena, Rng& rng) {
  const double d = (arena.CellToWorld(c) - arena.CellToWorld(arena.nest)).norm();
  const double sx = e.Sd(0, d) / arena.cell_m(), sy = e.Sd(1, d) / arena.cell_m();
  return sx <= 0 && sy <= 0 ? c : PerturbAxes(c, sx, sy, arena, rng);
}

void GridSim::SetTrip(int i, const Trip& trip) {
  GridRobot& r = robots_[static_cast<std::size_t>(i)];
  if (!std::isfinite(trip.target_W.x()) || !std::isfinite(trip.target_W.y())) {
    throw std::runtime_error("controller '" + world_.controller_id + "' sent robot " + std::to_string(i) +
                             " to a point that is not finite (" + std::to_string(trip.target_W.x()) + ", " +
                             std::to_string(trip.target_W.y()) + ")");
  }
  r.trip = trip.kind;
  r.give_up = trip.give_up;
  r.target = arena_.WorldToCell(trip.target_W);
  r.intended = r.target;
  // A robot's own bias on the way out: it drives to where its biased offset is the target.
  if (trip.kind != TripKind::kUninformed && !bias_.empty()) {
    r.target = arena_.WorldToCell(bias_[static_cast<std::size_t>(i)].Reached(nest_W_, trip.target_W));
  }
  const FindPlaces::Find* find = trip.kind != TripKind::kUninformed ? finds_.At(trip.target_W) : nullptr;
  r.to_find = find != nullptr;
  if (find) r.find = *find;
  // Positional error on the way out: pheromone and site-fidelity targets only.
  if (trip.kind != TripKind::kUninformed) {
    r.target = world_.errors.travel.on ? PerturbByDistance(r.target, world_.errors.travel, arena_, noise_rng(i))
                                       : Perturb(r.target, sigma_cells_, arena_, noise_rng(i));
  }
}

void GridSim::KennethMove(Cell& pos, Cell target, const ArenaGeometry& arena, Rng& rng,
                          const EngineData* data) {
  const auto* grid = dynamic_cast<const GridData*>(data);
  grid::KennethMove(pos, target, arena, rng, grid ? &grid->kenneth : nullptr);
}

int GridSim::CountNeighbours(Cell centre, int robot) {
  int c = 0;
  Rng& rng = noise_rng(robot);
  for (int sy = -1; sy <= 1; ++sy) {
    for (int sx = -1; sx <= 1; ++sx) {
      if (sx == 0 && sy == 0) continue;  // the centre's resource was just taken
      const Cell n{centre.x + sx, centre.y + sy};
      if (!arena_.InGrid(n)) continue;
      const bool detected = rng.Uniform() >= neighbour_miss_rate_;
      const int present = res_[Index(n)];
      neighbours_true_ += present;
      if (detected && present) ++c;
    }
  }
  neighbours_counted_ += c;
  return c;
}

void GridSim::Depart(int i) {
  GridRobot& r = robots_[static_cast<std::size_t>(i)];
  // Give-up test first: an uninformed search here, without moving.
  if (TravelGivesUp(*team_, r.give_up, i, [&] { return Observe(r); })) {
    r.mode = Mode::kSearching;
    if (trace_) trace_->Event(Now(tick_), i, TraceEventKind::kTravelGiveUp, arena_.CellToWorld(r.pos));
    return;
  }
  grid::KennethMove(r.pos, r.target, arena_, motion_rng(i), kenneth_);
  ++travel_steps_;
  if (r.pos == r.target) Arrive(i, Observe(r));
}

void GridSim::Arrive(int i, const Observation& o) {
  GridRobot& r = robots_[static_cast<std::size_t>(i)];
  r.mode = Mode::kSearching;
  if (r.trip != TripKind::kUninformed) {
    // The lab's travel profile: where the trip ended against its target, by the target's distance.
    const Vec2 aim = arena_.CellToWorld(r.intended);
    travel_[static_cast<std::size_t>(i)].Add((aim - nest_W_).norm(), arena_.CellToWorld(r.target) - aim);
    if (trace_) trace_->Event(o.time_s, i, TraceEventKind::kArrival, arena_.CellToWorld(r.target), aim);
  }
  if (r.to_find) {
    const Vec2 at = r.find.true_W;
    (r.find.robot == i ? return_ : recruit_)[static_cast<std::size_t>(i)].Add((at - nest_W_).norm(), arena_.CellToWorld(r.pos) - at);
  }
  team_->Arrived(i, o);
}

void GridSim::Search(int i) {
  if (SearchMove(i, tick_)) Look(i);
}

bool GridSim::SearchMove(int i, long s) {
  GridRobot& r = robots_[static_cast<std::size_t>(i)];
  const SearchAction a = team_->SearchStep(i, ObserveAt(r, s));
  if (a.give_up) {
    r.mode = Mode::kReturning;
    if (trace_) trace_->Event(Now(s), i, TraceEventKind::kSearchGiveUp, arena_.CellToWorld(r.pos));
    return false;
  }
  if (a.turn) SetHeadingInline(r, r.theta + a.turn_rad);
  // Its next step is due grid.search_step_ticks on, moved or not.
  r.last_moved = s;
  if (!a.move) {
    // A turn alone: the robot stays in its cell and detects nothing (detection is on
    // moving).
    return false;
  }
  // Move one cell along the heading; off the grid, redraw the heading until not.
  Cell next = Ahead(r, r.pos);
  while (!arena_.InGrid(next)) {
    SetHeading(r, motion_rng(i).Uniform(0.0, kTwoPi));
    ++redraws_;
    next = Ahead(r, r.pos);
  }
  r.pos = next;
  ++search_steps_;
  return true;
}

void GridSim::Look(int i) {
  GridRobot& r = robots_[static_cast<std::size_t>(i)];
  // Look ahead: only the next cell along the heading is checked.
  const Cell look = Ahead(r, r.pos);
  if (!arena_.InGrid(look) || !res_[Index(look)]) return;
  if (noise_rng(i).Uniform() >= miss_rate_) {
    res_[Index(look)] = 0;
    ++pickups_;
    r.carrying = true;
    r.found = look;
    const long present = neighbours_true_;
    r.neighbours = CountNeighbours(look, i);
    if (trace_) {
      const Vec2 p = arena_.CellToWorld(look);
      trace_->Event(Now(tick_), i, TraceEventKind::kPickup, p, p, TagAt(look));
      trace_->Event(Now(tick_), i, TraceEventKind::kNeighbours, p, p, TagAt(look), r.neighbours,
                    static_cast<int>(neighbours_true_ - present));
    }
    // Home from the next tick on, or after counting for grid.count_ticks ticks.
    r.mode = timing_.count_ticks > 0 ? Mode::kCounting : Mode::kReturning;
    r.count_end = tick_ + 1 + timing_.count_ticks;
    team_->PickedUp(i, Observe(r), r.neighbours);
  } else {
    ++misses_;
    if (trace_) {
      const Vec2 p = arena_.CellToWorld(look);
      trace_->Event(Now(tick_), i, TraceEventKind::kMiss, p, p, TagAt(look));
    }
  }
}

void GridSim::Return(int i) {
  GridRobot& r = robots_[static_cast<std::size_t>(i)];
  grid::KennethMove(r.pos, arena_.nest, arena_, motion_rng(i), kenneth_);
  ++return_steps_;
  if (r.pos == arena_.nest) AtNest(i);
}

void GridSim::AtNest(int i) {
  GridRobot& r = robots_[static_cast<std::size_t>(i)];
  // At the nest: deliver, record the find with positional error, decide the next trip.
  NestVisit visit;
  visit.carrying = r.carrying;
  if (r.carrying) {
    ++collected_;
    visit.neighbours = r.neighbours;
    // The robot's own bias first (errors.robot_bias), then the independent error.
    const Cell biased = bias_.empty() ? r.found
                                      : arena_.WorldToCell(bias_[static_cast<std::size_t>(i)].Recorded(nest_W_, arena_.CellToWorld(r.found)));
    const Cell recorded = world_.errors.localisation.on
                              ? PerturbByDistance(biased, world_.errors.localisation, arena_, noise_rng(i))
                              : Perturb(biased, sigma_cells_, arena_, noise_rng(i));
    visit.found_W_est = arena_.CellToWorld(recorded);
    // The lab's localisation profile: the recorded find against the find, by its distance.
    const Vec2 found_W = arena_.CellToWorld(r.found);
    localisation_[static_cast<std::size_t>(i)].Add((found_W - nest_W_).norm(), visit.found_W_est - found_W);
    finds_.Record(visit.found_W_est, found_W, i);
    r.carrying = false;
    if (trace_) {
      trace_->Event(Now(tick_), i, TraceEventKind::kDelivery, found_W, visit.found_W_est, TagAt(r.found));
      trace_->Collected(TagAt(r.found), Now(tick_), i);
    }
  }
  SetTrip(i, team_->AtNest(i, Observe(r), visit));
  r.mode = Mode::kDeparting;
}

long GridSim::TravelAhead(int i) {
  GridRobot& r = robots_[static_cast<std::size_t>(i)];
  Rng& motion = motion_rng(i);
  // A declared chance is drawn here, without a controller call per step.
  const TravelGiveUp g = r.give_up;
  for (long s = tick_;; ++s) {
    // Depart(i) at tick s.
    if (TravelGivesUp(*team_, g, i, [&] { return ObserveAt(r, s); })) {
      r.mode = Mode::kSearching;
      return s;
    }
    grid::KennethMove(r.pos, r.target, arena_, motion, kenneth_);
    ++travel_steps_;
    if (r.pos == r.target) {
      Arrive(i, ObserveAt(r, s));
      return s;
    }
    if (s + 1 >= ticks_) return s;
  }
}

long GridSim::ReturnAhead(int i) {
  GridRobot& r = robots_[static_cast<std::size_t>(i)];
  Rng& motion = motion_rng(i);
  for (long s = tick_;; ++s) {
    // Return(i) at tick s, up to the nest logic.
    grid::KennethMove(r.pos, arena_.nest, arena_, motion, kenneth_);
    ++return_steps_;
    if (r.pos == arena_.nest || s + 1 >= ticks_) return s;
  }
}

long GridSim::SearchAhead(int i, long& last) {
  GridRobot& r = robots_[static_cast<std::size_t>(i)];
  const long step = timing_.search_step_ticks;
  last = tick_;
  if (r.look_pending) {
    // Woken at the look's own tick (last_moved): the cell is checked now, in order.
    r.look_pending = false;
    Look(i);
    if (r.mode != Mode::kSearching) return r.mode == Mode::kCounting ? r.count_end : tick_ + 1;
  }
  for (;;) {
    const long s = std::max(tick_, r.last_moved + step);
    if (s >= ticks_) return ticks_;  // the evaluation ends before the step
    last = s;
    if (!SearchMove(i, s)) {
      if (r.mode != Mode::kSearching) return s + 1;  // gave up: home from the next tick
      continue;                                      // a turn alone
    }
    const Cell look = Ahead(r, r.pos);
    if (!arena_.InGrid(look) || !res_[Index(look)]) continue;  // nothing there now, nor then
    if (s > tick_) {
      r.look_pending = true;  // another robot may take it first: check at its own tick
      return s;
    }
    Look(i);
    if (r.mode != Mode::kSearching) return r.mode == Mode::kCounting ? r.count_end : tick_ + 1;
  }
}

void GridSim::Step() {
  const int n = static_cast<int>(robots_.size());
  for (int i = 0; i < n; ++i) {
    GridRobot& r = robots_[static_cast<std::size_t>(i)];
    // A count that ends now: this tick's move is the return's first.
    if (r.mode == Mode::kCounting && tick_ >= r.count_end) r.mode = Mode::kReturning;
    ++mode_ticks_[static_cast<std::size_t>(r.mode)];
    switch (r.mode) {
      case Mode::kDeparting: Depart(i); break;
      case Mode::kSearching:
        // A searching robot acts only once every grid.search_step_ticks ticks.
        if (tick_ - r.last_moved >= timing_.search_step_ticks) Search(i);
        break;
      case Mode::kReturning: Return(i); break;
      case Mode::kCounting: break;
    }
  }
  ++tick_;
}

void GridSim::Run() {
  // The same ticks as Step() until the end, but each robot is woken only when it
  // next acts on shared state or is due: a travel or a return (which touch only
  // the robot's own position, its motion stream and its controller's travel
  // calls) is run through at once, the return stopping short of the nest logic,
  // which runs at its own tick in robot order; a search waits its four ticks
  // unvisited. Robots act in the order of (tick, robot), as Step() has them, so
  // every stream sees the same draws in the same order and every shared change
  // (resources, the controller's nest logic) comes in the same order: the result
  // is bit-identical to stepping.
  const std::size_t n = robots_.size();
  if (n == 0) {
    tick_ = std::max(tick_, ticks_);
    return;
  }
  // Each robot's next event as one key, (tick << bits) | robot, so the smallest
  // key is the next (tick, robot) to act.
  int bits = 0;
  while ((std::size_t{1} << bits) < n) ++bits;
  const std::uint64_t mask = (std::uint64_t{1} << bits) - 1;
  std::vector<std::uint64_t> key(n);
  std::vector<long> since(n, tick_);  // the first tick not yet counted in its mode_ticks_
  std::vector<char> nest_due(n, 0);   // its return reached the nest at its key's tick
  const long start = tick_;
  const bool private_search = team_->PrivateSearch();
  for (std::size_t k = 0; k < n; ++k) {
    // A count under way (Step() ran before) is woken at its end, as at a find.
    const long first = robots_[k].mode == Mode::kCounting ? std::max(start, robots_[k].count_end) : start;
    key[k] = (static_cast<std::uint64_t>(first) << bits) | k;
  }
  for (;;) {
    std::uint64_t first = key[0];
    for (std::size_t k = 1; k < n; ++k) first = std::min(first, key[k]);
    const long tick = static_cast<long>(first >> bits);
    if (tick >= ticks_) break;
    const std::size_t k = static_cast<std::size_t>(first & mask);
    const int i = static_cast<int>(k);
    tick_ = tick;
    GridRobot& r = robots_[k];
    if (r.mode == Mode::kCounting) {
      // Woken at the count's end (count_end): the return begins with this tick's move.
      mode_ticks_[static_cast<std::size_t>(Mode::kCounting)] += tick - since[k];
      since[k] = tick;
      r.mode = Mode::kReturning;
    }
    const Mode before = r.mode;
    long last = tick;  // the last tick this action ran
    long wake = tick + 1;
    switch (before) {
      case Mode::kDeparting:
        last = TravelAhead(i);
        wake = last + 1;
        break;
      case Mode::kSearching:
        if (private_search) {
          wake = SearchAhead(i, last);
          break;
        }
        if (tick - r.last_moved >= timing_.search_step_ticks) Search(i);
        if (r.mode == Mode::kSearching) wake = std::max(tick + 1, r.last_moved + timing_.search_step_ticks);
        if (r.mode == Mode::kCounting) wake = r.count_end;
        break;
      case Mode::kReturning:
        if (!nest_due[k]) last = ReturnAhead(i);
        if (!(r.pos == arena_.nest)) {
          wake = ticks_;  // the evaluation ends on the way
        } else if (last == tick) {
          nest_due[k] = 0;
          AtNest(i);
        } else {
          nest_due[k] = 1;  // the nest logic at its own tick
          wake = last;
          last = tick;
        }
        break;
      case Mode::kCounting: break;  // not reached: switched to kReturning at its wake above
    }
    if (r.mode != before) {
      mode_ticks_[static_cast<std::size_t>(before)] += last + 1 - since[k];
      since[k] = last + 1;
    }
    key[k] = (static_cast<std::uint64_t>(wake) << bits) | k;
  }
  tick_ = std::max(start, ticks_);
  for (std::size_t k = 0; k < n; ++k) {
    mode_ticks_[static_cast<std::size_t>(robots_[k].mode)] += tick_ - since[k];
  }
}

EvaluationResult GridSim::Result() const {
  EvaluationResult res;
  res.collected = collected_;
  Metrics metrics = {
      {"pickups", static_cast<double>(pickups_)},
      {"detection_misses", static_cast<double>(misses_)},
      {"travel_steps", static_cast<double>(travel_steps_)},
      {"search_steps", static_cast<double>(search_steps_)},
      {"return_steps", static_cast<double>(return_steps_)},
      {"heading_redraws", static_cast<double>(redraws_)},
      // Robot-seconds spent in each mode (a searching robot's waits between steps included).
      {"robot_s_travelling", ModeSeconds(Mode::kDeparting)},
      {"robot_s_searching", ModeSeconds(Mode::kSearching)},
      {"robot_s_returning", ModeSeconds(Mode::kReturning)},
  };
  team_->AppendMetrics(metrics);
  // After the controller's, so that every earlier metric keeps its place: the counting
  // time (grid.count_ticks) and the lab's terms (app/emergent.h pools them).
  metrics.push_back({"robot_s_counting", ModeSeconds(Mode::kCounting)});
  metrics.push_back({"neighbours_true", static_cast<double>(neighbours_true_)});
  metrics.push_back({"neighbours_counted", static_cast<double>(neighbours_counted_)});
  for (const auto& [name, per_robot] : {std::pair{"localisation_error", &localisation_}, std::pair{"travel_error", &travel_},
                                        std::pair{"return_error", &return_}, std::pair{"recruit_error", &recruit_}}) {
    ErrorProfile all;
    all.bins.resize(static_cast<std::size_t>(ProfileBins(arena_.size_m, nest_W_)));
    for (const ErrorProfile& p : *per_robot) all.Merge(p);
    all.Append(name, metrics);
  }
  res.metrics = metrics;
  return res;
}

std::string GridEngine::description() const {
  return "the 2013 study's cellular model: one-cell nest, Kenneth travel moves, a search step "
         "every 4 ticks, look-ahead detection, injected positional and detection error (the clock "
         "set by the grid section)";
}

std::vector<ConfigError> GridEngine::Validate(const WorldSpec& /*world*/) const {
  return {};  // the evaluation's length is checked against the clock in Prepare (it reads grid:)
}

std::vector<KeyDoc> GridEngine::keys() const { return GridTimingKeys(); }

std::shared_ptr<const EngineData> GridEngine::Prepare(const WorldSpec& world, const ConfigNode& root) const {
  auto data = std::make_shared<GridData>();
  data->timing = ReadGridTiming(world, root);
  data->kenneth = KennethTable::For(world.arena.cells);
  return data;
}

EvaluationResult GridEngine::Evaluate(const WorldSpec& world, const Genome& genome,
                                      const EvaluationSeeds& seeds) const {
  GridSim sim(world, genome, seeds);
  sim.Run();
  return sim.Result();
}

}  // namespace formica::grid
