// The DDSA controller (see ddsa.h) and the plug-in's entry point.
#include "ddsa.h"

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include "core/plugin_api.h"
#include "core/registry.h"

namespace ddsa {

using formica::Genome;
using formica::Observation;
using formica::SearchAction;
using formica::TeamContext;
using formica::Trip;
using formica::TripKind;
using formica::Vec2;

namespace {

constexpr double kPi = std::numbers::pi;

// A turn larger than this is made alone (SearchAction::move = false) when the
// `turn_in_place` setting is on, rad: the corners (pi/2) and the connectors (pi/4).
constexpr double kTurnAloneRad = kPi / 8;
// Search steps aimed at one path point before it is given up as unreachable (a
// physics robot pushed about by avoidance); never reached in the grid.
constexpr int kMaxStepsPerPoint = 12;

double WrapAngle(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

// ---------------------------------------------------------------------------
// Geometry
// ---------------------------------------------------------------------------

std::vector<Cell> RingOffsets(int radius) {
  if (radius < 1) throw std::invalid_argument("ddsa: ring radius must be >= 1, got " + std::to_string(radius));
  const int r = radius;
  std::vector<Cell> out;
  out.reserve(static_cast<std::size_t>(8 * r));
  for (int y = -r + 1; y <= r; ++y) out.push_back({r, y});    // east side, northwards
  for (int x = r - 1; x >= -r; --x) out.push_back({x, r});    // north side, westwards
  for (int y = r - 1; y >= -r; --y) out.push_back({-r, y});   // west side, southwards
  for (int x = -r + 1; x <= r; ++x) out.push_back({x, -r});   // south side, eastwards, to the corner
  return out;
}

bool Inside(const ArenaGeometry& arena, Cell c, double edge_m) {
  if (!arena.InGrid(c)) return false;
  if (edge_m <= 0) return true;
  const Vec2 p = arena.CellToWorld(c);
  const double lim = 0.5 * arena.size_m - edge_m;
  return std::fabs(p.x()) <= lim && std::fabs(p.y()) <= lim;
}

int LastRadius(const ArenaGeometry& arena) {
  const Cell n = arena.nest;
  return std::max({n.x, arena.cells - 1 - n.x, n.y, arena.cells - 1 - n.y});
}

int SpacingCells(double value) {
  const double r = std::round(value);
  return r < 1 ? 1 : (r > 1e6 ? 1000000 : static_cast<int>(r));
}

std::vector<PathPoint> SpiralPath(const ArenaGeometry& arena, const SpiralSpec& spec) {
  if (spec.robots < 1 || spec.robot < 0 || spec.robot >= spec.robots || spec.spacing_cells < 1) {
    throw std::invalid_argument("ddsa: bad spiral spec (robots " + std::to_string(spec.robots) + ", robot " +
                                std::to_string(spec.robot) + ", spacing " + std::to_string(spec.spacing_cells) +
                                ")");
  }
  const Cell nest = arena.nest;
  const int ysign = spec.clockwise ? -1 : 1;
  auto at = [&](int dx, int dy) { return Cell{nest.x + dx, nest.y + ysign * dy}; };
  auto inside = [&](Cell c) { return Inside(arena, c, spec.edge_m); };

  // The unclipped walk, cell by cell; each cell is kept if inside, and a kept cell
  // whose predecessor on the walk was not kept (or the first) becomes a jump.
  std::vector<PathPoint> path;
  bool prev_inside = false;
  Cell prev{0, 0};
  auto visit = [&](Cell c, PointKind kind, int ring) {
    const bool in = inside(c);
    if (in) {
      PathPoint p{c, kind, ring, !prev_inside || path.empty(), c};
      // A jump's approach: the cell before it on the walk where that is inside (only
      // the first point's), else the inside neighbour nearest the nest (the first in
      // scan order on a tie).
      if (p.jump && prev_inside) {
        p.approach = prev;
      } else if (p.jump) {
        long best = -1;
        for (int sy = -1; sy <= 1; ++sy) {
          for (int sx = -1; sx <= 1; ++sx) {
            const Cell q{c.x + sx, c.y + sy};
            if ((sx == 0 && sy == 0) || !inside(q)) continue;
            const long d = static_cast<long>(q.x - nest.x) * (q.x - nest.x) +
                           static_cast<long>(q.y - nest.y) * (q.y - nest.y);
            if (best < 0 || d < best) best = d, p.approach = q;
          }
        }
      }
      path.push_back(p);
    }
    prev_inside = in;
    prev = c;
  };

  const long step = static_cast<long>(spec.robots) * spec.spacing_cells;
  const int last = LastRadius(arena);
  int previous_radius = 0;
  for (long radius = static_cast<long>(spec.robot + 1) * spec.spacing_cells; radius <= last; radius += step) {
    const int r = static_cast<int>(radius);
    if (previous_radius == 0) {
      // Before the first ring: only the cell the first trip goes to (on the diagonal).
      prev = at(r - 1, -(r - 1));
      prev_inside = inside(prev);
    } else {
      // The connector: diagonally out from the last ring's corner to the cell
      // west of this ring's first cell.
      for (int k = previous_radius + 1; k <= r - 1; ++k) visit(at(k, -k), PointKind::kConnector, r);
    }
    for (const Cell& o : RingOffsets(r)) visit(at(o.x, o.y), PointKind::kRing, r);
    previous_radius = r;
  }
  return path;
}

// ---------------------------------------------------------------------------
// The controller
// ---------------------------------------------------------------------------

namespace {

// What a robot does next time it is at the nest.
enum class Pending : std::uint8_t { kNone, kResume, kJump, kDone };

struct RobotState {
  std::vector<PathPoint> path;
  std::size_t next = 0;       // the path point it walks to (or stands on, just reached)
  std::size_t entered = 0;    // the jump point whose approach trip was made last
  std::size_t resume = 0;     // the point to travel back to after a find
  Pending pending = Pending::kNone;
  bool idle = false;          // done: turns alone in place, forever
  int steps_on_point = 0;     // search steps aimed at `next`
};

class DdsaTeam final : public formica::TeamController {
 public:
  DdsaTeam(int spacing, const TeamContext& ctx)
      : arena_(ctx.arena),
        cell_m_(ctx.arena.cell_m()),
        turn_in_place_(ctx.settings.Boolean("turn_in_place")),
        return_when_done_(ctx.settings.Boolean("return_when_done")) {
    SpiralSpec spec;
    spec.robots = ctx.robots;
    spec.spacing_cells = spacing;
    spec.clockwise = ctx.settings.Boolean("clockwise");
    spec.edge_m = ctx.search_edge_margin_m + ctx.settings.Number("edge_clearance_m");
    robots_.resize(static_cast<std::size_t>(ctx.robots));
    for (int i = 0; i < ctx.robots; ++i) {
      spec.robot = i;
      robots_[static_cast<std::size_t>(i)].path = SpiralPath(arena_, spec);
    }
  }

  Trip Begin(int robot, const Observation& obs) override {
    RobotState& r = state(robot);
    if (r.path.empty()) {
      // No ring of this robot has a cell in the arena: done before it starts.
      r.idle = true;
      return {TripKind::kUninformed, return_when_done_ ? Nest() : obs.p_WR_est};
    }
    r.next = 0;
    r.entered = 0;
    ++jumps_;
    return {TripKind::kUninformed, World(r.path[0].approach)};
  }

  bool GiveUpTravel(int, const Observation&) override { return false; }

  void Arrived(int robot, const Observation&) override { state(robot).steps_on_point = 0; }

  SearchAction SearchStep(int robot, const Observation& obs) override {
    RobotState& r = state(robot);
    SearchAction a;
    if (r.idle) {
      a.move = false;  // done: stay (a turn alone of nothing)
      return a;
    }
    // Past the points reached (at most one per step, more after a push).
    while (r.next < r.path.size() && Reached(r, obs.p_WR_est)) {
      ++r.next;
      r.steps_on_point = 0;
    }
    if (r.next < r.path.size() && ++r.steps_on_point > kMaxStepsPerPoint) {
      ++skipped_;
      ++r.next;
      r.steps_on_point = 1;
    }
    if (r.next >= r.path.size()) {
      // The spiral has left the arena.
      if (!return_when_done_) {
        r.idle = true;
        a.move = false;
        return a;
      }
      r.pending = Pending::kDone;
      a.give_up = true;
      return a;
    }
    if (r.path[r.next].jump && r.entered != r.next) {
      // The next inside point is not a step away: home, then a trip to it.
      r.pending = Pending::kJump;
      a.give_up = true;
      return a;
    }
    // Face the next point, then step (or turn alone first on a sharp turn).
    const Vec2 to = World(r.path[r.next].cell) - obs.p_WR_est;
    const double turn = WrapAngle(std::atan2(to.y(), to.x()) - obs.heading_est_rad);
    a.turn = turn != 0.0;
    a.turn_rad = turn;
    a.move = !(turn_in_place_ && std::fabs(turn) > kTurnAloneRad);
    return a;
  }

  void PickedUp(int robot, const Observation&, int) override {
    RobotState& r = state(robot);
    if (r.idle) return;  // a done robot's camera may still see one (physics): it carries it home
    // Back to the point it was stepping to (grid: the cell it stands on).
    r.resume = r.next < r.path.size() ? r.next : r.path.size() - 1;
    r.pending = Pending::kResume;
  }

  Trip AtNest(int robot, const Observation& obs, const formica::NestVisit&) override {
    RobotState& r = state(robot);
    const Pending p = r.pending;
    r.pending = Pending::kNone;
    r.steps_on_point = 0;
    if (r.idle) return {TripKind::kUninformed, return_when_done_ ? Nest() : obs.p_WR_est};
    switch (p) {
      case Pending::kDone:
        r.idle = true;
        ++done_;
        return {TripKind::kUninformed, Nest()};
      case Pending::kJump:
        ++jumps_;
        r.entered = r.next;
        return {TripKind::kUninformed, World(r.path[r.next].approach)};
      case Pending::kResume:
      case Pending::kNone:
      default:
        // Back to where it left off, as a return to its own find (the world's
        // positional error applies to it as to the CPFA's site fidelity).
        ++resumes_;
        if (p == Pending::kNone) r.resume = std::min(r.next, r.path.size() - 1);
        r.next = r.resume;
        r.entered = r.resume;
        return {TripKind::kSiteFidelity, World(r.path[r.resume].cell)};
    }
  }

  void AppendMetrics(formica::Metrics& metrics) const override {
    double reached = 0;
    double idle = 0;
    for (const RobotState& r : robots_) {
      reached += static_cast<double>(r.next);
      idle += r.idle ? 1 : 0;
    }
    metrics.push_back({"ddsa_path_points_reached", reached});
    metrics.push_back({"ddsa_resumes", static_cast<double>(resumes_)});
    metrics.push_back({"ddsa_jumps", static_cast<double>(jumps_)});
    metrics.push_back({"ddsa_points_skipped", static_cast<double>(skipped_)});
    metrics.push_back({"ddsa_robots_done", idle});
  }

 private:
  RobotState& state(int robot) { return robots_.at(static_cast<std::size_t>(robot)); }
  Vec2 World(Cell c) const { return arena_.CellToWorld(c); }
  Vec2 Nest() const { return arena_.CellToWorld(arena_.nest); }

  // Whether the robot is at its next point: within half a cell, or past it along
  // the way it came (within a cell).
  bool Reached(const RobotState& r, const Vec2& p) const {
    const PathPoint& q = r.path[r.next];
    const Vec2 d = p - World(q.cell);
    if (d.norm() < 0.5 * cell_m_) return true;
    if (r.next == 0 || q.jump) return false;
    const Vec2 dir = World(q.cell) - World(r.path[r.next - 1].cell);
    return d.dot(dir) > 0 && d.norm() < cell_m_;
  }

  ArenaGeometry arena_;
  double cell_m_;
  bool turn_in_place_;
  bool return_when_done_;
  std::vector<RobotState> robots_;
  long resumes_ = 0, jumps_ = 0, skipped_ = 0, done_ = 0;
};

}  // namespace

std::string DdsaPlugin::description() const {
  return "distributed deterministic spiral search (Fricke et al. 2016): each robot walks its own "
         "interleaved square spiral out from the nest, carries each find home and resumes where it left off";
}

const std::vector<formica::ParameterSpec>& DdsaPlugin::parameters() const {
  static const std::vector<formica::ParameterSpec> specs{
      {"ring_spacing", "s", "search steps (cells), rounded, >= 1",
       "distance between two consecutive rings of the team's interleaved spirals",
       formica::InitialDistribution::Uniform(0.5, 3.5)},
  };
  return specs;
}

std::vector<formica::SettingSpec> DdsaPlugin::settings() const {
  return {
      {"clockwise", "boolean", "", "false", "walk the rings clockwise instead of counter-clockwise"},
      {"turn_in_place", "boolean", "", "false",
       "make each turn of more than pi/8 rad (corners, connectors) alone, without a step, before stepping on"},
      {"return_when_done", "boolean", "", "true",
       "once the spiral has left the arena: go home and stay at the nest (true) or stop where it is (false)"},
      {"edge_clearance_m", "number", "m", "0",
       "extra distance from the arena's edge, beyond the world's search-step margin, inside which path cells "
       "are skipped",
       0.0},
  };
}

std::unique_ptr<formica::TeamController> DdsaPlugin::MakeTeam(const Genome& genome,
                                                              const TeamContext& context) const {
  if (genome.values.size() != 1) {
    throw std::invalid_argument("ddsa: the genome must have 1 value, got " + std::to_string(genome.values.size()));
  }
  return std::make_unique<DdsaTeam>(SpacingCells(genome.values[0]), context);
}

void RegisterDdsa(formica::Registry& registry) { registry.Add(std::make_unique<DdsaPlugin>()); }

}  // namespace ddsa

FORMICA_PLUGIN("ddsa", ddsa::RegisterDdsa)
