// The grid's traces (core/trace.h): GridSim::RunTraced steps tick by tick (Step is
// bit-identical to Run) and records every robot after each tick; the events are recorded
// where they happen (grid_engine.cc, behind trace_).
#include "grid/grid_engine.h"

namespace formica::grid {

namespace {
const char* ModeName(Mode m) {
  switch (m) {
    case Mode::kDeparting: return "travel";
    case Mode::kSearching: return "search";
    case Mode::kReturning: return "return";
    case Mode::kCounting: return "count";
  }
  return "?";
}
}  // namespace

void GridSim::TraceSamples() {
  const double t = Now(tick_);
  for (std::size_t k = 0; k < robots_.size(); ++k) {
    const GridRobot& r = robots_[k];
    TraceSample s;
    s.t_s = t;
    s.robot = static_cast<int>(k);
    s.p_W = s.p_W_est = arena_.CellToWorld(r.pos);
    s.yaw = s.yaw_est = r.theta;
    s.mode = ModeName(r.mode);
    s.carrying = r.carrying;
    s.trip = r.trip;
    s.target_W = arena_.CellToWorld(r.target);
    s.state = team_->TraceState(s.robot);
    trace_->samples.push_back(std::move(s));
  }
  trace_->Marks(t, team_->TraceMarks());
}

void GridSim::RunTraced(TraceLog& trace) {
  trace_ = &trace;
  TraceWorld& w = trace.world;
  w.engine = "grid";
  w.arena_m = arena_.size_m;
  w.cells = arena_.cells;
  w.nest_W = nest_W_;
  w.nest_radius_m = 0.5 * cell_m_;
  w.robots = static_cast<int>(robots_.size());
  w.duration_s = Now(ticks_);
  w.sample_period_s = timing_.tick_s;
  // The resources now (tick 0 unless stepped before), numbered row by row.
  tag_of_.assign(res_.size(), -1);
  trace.tags.clear();
  for (int y = 0; y < arena_.cells; ++y) {
    for (int x = 0; x < arena_.cells; ++x) {
      const Cell c{x, y};
      if (!res_[Index(c)]) continue;
      tag_of_[Index(c)] = static_cast<int>(trace.tags.size());
      trace.tags.push_back(TraceTag{arena_.CellToWorld(c)});
    }
  }
  trace.samples.reserve(trace.samples.size() + robots_.size() * static_cast<std::size_t>(ticks_ - tick_ + 1));
  TraceSamples();
  while (tick_ < ticks_) {
    Step();
    TraceSamples();
  }
  trace_ = nullptr;
}

EvaluationResult GridEngine::EvaluateTraced(const WorldSpec& world, const Genome& genome,
                                            const EvaluationSeeds& seeds, TraceLog& trace) const {
  GridSim sim(world, genome, seeds);
  sim.RunTraced(trace);
  return sim.Result();
}

}  // namespace formica::grid
